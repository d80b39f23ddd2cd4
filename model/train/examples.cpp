#include "model/train/examples.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "model/chat_template.h"
#include "common/input_error.h"

namespace socnav::model::train {
namespace {

using nlohmann::json;

json parse_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, "cannot open dataset file");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw InputError(json_error_location(path, ss.str(), e.byte), std::string("broken JSON: ") + e.what());
  }
}

const std::string& string_field(const json& e, const char* key, const std::string& path, size_t index) {
  auto it = e.find(key);
  if (it == e.end() || !it->is_string())
    throw InputError({path, 0, 0}, "entry " + std::to_string(index) + ": expected a string field '" + key + "'");
  return it->get_ref<const std::string&>();
}

std::vector<ChatTurn> chat_turns(const std::vector<QaTurn>& turns) {
  std::vector<ChatTurn> out;
  for (const auto& t : turns) out.push_back({t.question, t.answer, true});
  return out;
}

PromptOptions prompt_options(bool task_prompt) {
  PromptOptions o;
  o.task_system_prompt = task_prompt;
  return o;
}

}  // namespace

std::vector<DialogSample> read_conversations(const std::string& path) {
  json doc = parse_file(path);
  if (!doc.is_array()) throw InputError({path, 1, 1}, "expected a JSON array of samples");
  std::vector<DialogSample> out;
  for (size_t i = 0; i < doc.size(); ++i) {
    const json& e = doc[i];
    if (!e.is_object()) throw InputError({path, 0, 0}, "entry " + std::to_string(i) + ": expected an object");
    DialogSample s;
    s.id = string_field(e, "id", path, i);
    s.image = string_field(e, "image", path, i);
    if (e.contains("observation")) s.observation = string_field(e, "observation", path, i);
    auto conv = e.find("conversations");
    if (conv == e.end() || !conv->is_array() || conv->empty() || conv->size() % 2 != 0)
      throw InputError({path, 0, 0}, "entry " + std::to_string(i) + " (" + s.id +
                                         "): expected 'conversations', an even-length list of human/gpt turns");
    for (size_t k = 0; k < conv->size(); k += 2) {
      const json& h = (*conv)[k];
      const json& g = (*conv)[k + 1];
      if (!h.is_object() || !g.is_object() || h.value("from", "") != "human" || g.value("from", "") != "gpt" ||
          !h.contains("value") || !g.contains("value") || !h["value"].is_string() || !g["value"].is_string())
        throw InputError({path, 0, 0}, "entry " + std::to_string(i) + " (" + s.id + "), turn " +
                                           std::to_string(k / 2 + 1) + ": expected {from: human, value} then {from: gpt, value}");
      s.turns.push_back({h["value"].get<std::string>(), g["value"].get<std::string>()});
      if (k > 0 && s.turns.back().question.find(kImageTag) != std::string::npos)
        throw InputError({path, 0, 0}, "entry " + std::to_string(i) + " (" + s.id + "): <image> only in the first turn");
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<PreferenceSample> read_preferences(const std::string& path) {
  json doc = parse_file(path);
  if (!doc.is_array()) throw InputError({path, 1, 1}, "expected a JSON array of samples");
  std::vector<PreferenceSample> out;
  for (size_t i = 0; i < doc.size(); ++i) {
    const json& e = doc[i];
    if (!e.is_object()) throw InputError({path, 0, 0}, "entry " + std::to_string(i) + ": expected an object");
    const std::string id = string_field(e, "id", path, i);
    const std::string image = string_field(e, "image", path, i);
    auto turns = e.find("turns");
    if (turns == e.end() || !turns->is_array() || turns->empty())
      throw InputError({path, 0, 0}, "entry " + std::to_string(i) + " (" + id + "): expected a non-empty 'turns' list");
    for (const json& t : *turns) {
      if (!t.is_object()) throw InputError({path, 0, 0}, "entry " + std::to_string(i) + ": a turn is not an object");
      PreferenceSample p;
      p.id = id;
      p.image = image;
      p.question = string_field(t, "human", path, i);
      p.chosen = string_field(t, "chosen", path, i);
      p.rejected = string_field(t, "rejected", path, i);
      // Each pair is trained as a single question with the image (the action question of the
      // released data); a question without the tag still sees the image.
      if (p.question.find(kImageTag) == std::string::npos) p.question = std::string(kImageTag) + "\n" + p.question;
      out.push_back(std::move(p));
    }
  }
  return out;
}

EncodedText encode_dialog(const Tokenizer& tok, const std::vector<QaTurn>& turns, int image_token_id,
                          bool task_prompt) {
  TokenizedPrompt p = tokenize_segments(
      tok, render_segments(chat_template("phi"), chat_turns(turns), prompt_options(task_prompt)), image_token_id);
  return {std::move(p.ids), std::move(p.labels), {}};
}

bool is_action_question(const std::string& question) {
  return question.find("What should the robot do?") != std::string::npos;
}

std::vector<float> action_answer_weights(const Tokenizer& tok, const std::vector<QaTurn>& turns,
                                         const EncodedText& encoded, int image_token_id, bool task_prompt,
                                         double weight) {
  std::vector<float> w(encoded.ids.size(), 1.0f);
  size_t before = 0;
  for (size_t q = 0; q < turns.size(); ++q) {
    const std::vector<QaTurn> prefix(turns.begin(), turns.begin() + static_cast<long>(q) + 1);
    const size_t upto = q + 1 == turns.size() ? encoded.ids.size()
                                              : encode_dialog(tok, prefix, image_token_id, task_prompt).ids.size();
    if (upto > encoded.ids.size()) throw std::logic_error("action_answer_weights: a prefix is longer than the dialog");
    if (is_action_question(turns[q].question))
      for (size_t i = before; i < upto; ++i)
        if (encoded.labels[i] != -100) w[i] = static_cast<float>(weight);
    before = upto;
  }
  return w;
}

std::map<std::string, int> rare_action_repeats(const std::vector<DialogSample>& dialogs, double power) {
  std::map<std::string, int> counts, repeats;
  if (power <= 0) return repeats;
  for (const auto& d : dialogs)
    for (const auto& t : d.turns)
      if (is_action_question(t.question)) ++counts[t.answer];
  int most = 0;
  for (const auto& [answer, n] : counts) most = std::max(most, n);
  for (const auto& [answer, n] : counts)
    repeats[answer] = std::clamp(static_cast<int>(std::lround(std::pow(static_cast<double>(most) / n, power))), 1, 8);
  return repeats;
}

std::vector<int> encode_prompt(const Tokenizer& tok, const std::string& question, int image_token_id,
                               bool task_prompt) {
  const bool image = question.find(kImageTag) != std::string::npos;
  return tokenize_prompt(tok, render_question(chat_template("phi"), question, image, prompt_options(task_prompt)),
                         image_token_id)
      .ids;
}

std::vector<std::string> corpus_lines(const std::vector<DialogSample>& dialogs,
                                      const std::vector<PreferenceSample>& preferences, bool task_prompt) {
  auto strip = [](std::string q) {
    const std::string tag = std::string(kImageTag) + "\n";
    if (q.rfind(tag, 0) == 0) q = q.substr(tag.size());
    return q;
  };
  std::vector<std::string> out;
  for (const auto& d : dialogs) {
    std::vector<QaTurn> turns = d.turns;
    for (auto& t : turns) t.question = strip(t.question);
    out.push_back(render_prompt(chat_template("phi"), chat_turns(turns), prompt_options(task_prompt)));
  }
  // Rejected answers are text the model must be able to write (and score) too.
  for (const auto& p : preferences) out.push_back(p.rejected);
  return out;
}

}  // namespace socnav::model::train
