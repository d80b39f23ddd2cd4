// socnav eval-model --model DIR --data DIR: scores a model's answers on a dataset's held-out
// test split the way the paper's Table 1 does — text similarity to the annotated answers
// (BLEU-4, ROUGE-L, BERTScore P/R/F1, SBERT cosine, Sentence Mover's Similarity), AA (action
// accuracy through the action language's parser), answers per second on the action question —
// plus a confusion matrix of actions and the majority-action baseline. Writes results.json,
// results.md and answers.jsonl (LLaVA's answer-file format) to --out.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <limits>
#include <optional>
#include <set>
#include <unordered_map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "agents/action.h"
#include "eval/text_metrics.h"
#include "model/esocialnav.h"
#include "model/text_encoder.h"
#include "model/train/examples.h"
#include "model/train/png_image.h"
#include "sim/cli/command.h"
#include "sim/cli/option_ranges.h"
#include "common/input_error.h"
#include "sim/episode_output.h"

namespace socnav::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct EvalArgs {
  std::string model;
  std::string data;
  std::string train_data;  // where the majority baseline's train split is; empty: data
  std::string split = "test";  // test: test.json; train: sft.json (does the model fit its data?)
  std::string out = "out/eval-model";
  std::string bert, sbert, glove, bert_baseline;
  int bert_layer = -1;
  bool idf = false;
  long glove_max_words = 0;
  long limit = 0;
  std::string questions = "all";
  int max_new_tokens = 128;
  int threads = 2;
  bool task_prompt = false;
};

const char* kCategories[5] = {"perception", "prediction", "reasoning", "action", "explanation"};
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Item {
  std::string question_id, image, question, reference, answer, category;
  std::string observation;  // the sample's observation sentences (asked before the question)
  double ms = 0;
};

double mean_of(const std::vector<double>& v) {
  double s = 0;
  long n = 0;
  for (double x : v)
    if (!std::isnan(x)) s += x, ++n;
  return n > 0 ? s / static_cast<double>(n) : kNaN;
}

Json num(double v) { return std::isnan(v) ? Json(nullptr) : Json(v); }

std::string cell(double v) {
  if (std::isnan(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

std::string action_key(const std::string& text) {
  agents::ParseResult r = agents::parse_action(text);
  return r.ok ? agents::format_action(r.action) : "(unparseable)";
}

// bert_score's baseline file: a header "LAYER,P,R,F" then one row per layer.
eval::PrecisionRecallF read_baseline(const std::string& path, int layer) {
  std::ifstream in(path);
  if (!in) throw InputError({path, 0, 0}, "cannot open BERTScore baseline file");
  std::string line;
  int line_no = 0;
  std::vector<std::pair<int, eval::PrecisionRecallF>> rows;
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1 || line.find_first_not_of(" \r\t") == std::string::npos) continue;
    std::stringstream ss(line);
    std::string f[4];
    for (auto& x : f)
      if (!std::getline(ss, x, ',')) throw InputError({path, line_no, 1}, "expected LAYER,P,R,F");
    try {
      rows.push_back({std::stoi(f[0]), {std::stod(f[1]), std::stod(f[2]), std::stod(f[3])}});
    } catch (const std::exception&) {
      throw InputError({path, line_no, 1}, "expected numbers LAYER,P,R,F");
    }
  }
  for (const auto& [l, b] : rows)
    if (l == layer) return b;
  throw InputError({path, 0, 0}, "no baseline row for layer " + std::to_string(layer));
}

int run(const EvalArgs& a) {
  if (a.questions != "all" && a.questions != "action") throw UsageError("--questions must be all or action");
  const fs::path data(a.data);
  if (a.split != "test" && a.split != "train") throw UsageError("--split must be test or train");
  const fs::path scored = data / (a.split == "train" ? "sft.json" : "test.json");
  const auto test = model::train::read_conversations(scored.string());
  if (test.empty()) throw InputError({scored.string(), 0, 0}, "no samples to score");
  // The majority action of the train split (what "always answer the most common action" scores).
  std::map<std::string, long> train_actions;
  const fs::path train_data = a.train_data.empty() ? data : fs::path(a.train_data);
  if (fs::exists(train_data / "sft.json"))
    for (const auto& d : model::train::read_conversations((train_data / "sft.json").string()))
      for (const auto& t : d.turns)
        if (t.question.find("What should the robot do?") != std::string::npos) train_actions[action_key(t.answer)] += 1;
  std::string majority;
  long majority_n = -1;
  for (const auto& [k, n] : train_actions)
    if (n > majority_n) majority = k, majority_n = n;

  std::vector<Item> items;
  for (const auto& d : test) {
    if (a.limit > 0 && static_cast<long>(items.size()) >= a.limit * (a.questions == "all" ? 5 : 1)) break;
    for (size_t q = 0; q < d.turns.size() && q < 5; ++q) {
      Item it;
      it.category = kCategories[q];
      if (a.questions == "action" && it.category != std::string("action")) continue;
      it.question_id = d.id + "_q" + std::to_string(q + 1);
      it.image = d.image;
      std::string qtext = d.turns[q].question;
      const std::string tag = "<image>\n";
      if (qtext.rfind(tag, 0) == 0) qtext = qtext.substr(tag.size());
      // The first question carries the observation in test.json; each question here is asked
      // alone, so the observation is added below for a model that reads it.
      if (!d.observation.empty() && qtext.rfind(d.observation + "\n", 0) == 0)
        qtext = qtext.substr(d.observation.size() + 1);
      it.question = qtext;
      it.observation = d.observation;
      it.reference = d.turns[q].answer;
      items.push_back(std::move(it));
    }
  }

  const std::string model_dir = a.model.empty() ? model::default_model_dir() : a.model;
  model::EsocialnavLoadOptions lo;
  lo.threads = a.threads;
  lo.task_system_prompt = a.task_prompt;
  auto m = model::EsocialnavModel::load(model_dir, lo);
  if (!m->prompt_observation().empty())
    for (Item& it : items) {
      if (it.observation.empty())
        throw InputError({scored.string(), 0, 0},
                         "sample " + it.question_id + " has no 'observation', but the model reads one "
                         "(export the test data with socnav dataset --observation)");
      it.question = it.observation + "\n" + it.question;
    }
  model::GenerationOptions go;
  go.max_new_tokens = a.max_new_tokens;
  Progress progress("eval-model", static_cast<long>(items.size()));
  std::map<std::string, Image> images;
  double action_seconds = 0;
  long action_answers = 0;
  for (size_t i = 0; i < items.size(); ++i) {
    Item& it = items[i];
    auto found = images.find(it.image);
    if (found == images.end())
      found = images.emplace(it.image, model::train::read_png((data / it.image).string())).first;
    const auto t0 = std::chrono::steady_clock::now();
    it.answer = m->ask(found->second, {it.question}, go);
    it.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (it.category == std::string("action")) action_seconds += it.ms / 1000.0, ++action_answers;
    progress.update(static_cast<long>(i + 1));
  }
  progress.finish();

  // Encoders for the embedding metrics (optional).
  std::unique_ptr<model::TextEncoder> bert, sbert;
  std::optional<eval::WordVectors> glove;
  if (!a.bert.empty()) bert = model::TextEncoder::load(a.bert, a.threads);
  if (!a.sbert.empty()) sbert = model::TextEncoder::load(a.sbert, a.threads);
  if (!a.glove.empty()) glove = eval::WordVectors::load(a.glove, a.glove_max_words);
  std::unordered_map<int, double> idf;
  if (bert && a.idf) {
    std::vector<std::vector<int>> refs;
    for (const auto& it : items) refs.push_back(bert->tokenize(it.reference));
    idf = eval::idf_weights(refs);
  }
  std::optional<eval::PrecisionRecallF> baseline;
  const int layer_index = bert ? (a.bert_layer < 0 ? bert->num_layers() + 1 + a.bert_layer : a.bert_layer) : 0;
  if (bert && !a.bert_baseline.empty()) baseline = read_baseline(a.bert_baseline, layer_index);

  struct Scores {
    std::vector<std::string> cand, ref;
    std::vector<double> rouge, bleu_s, bp, br, bf, sb, sms;
  };
  std::map<std::string, Scores> by_cat;
  auto weights = [&](const model::TokenEmbeddings& e) {
    std::vector<double> w;
    for (size_t k = 0; k < e.ids.size(); ++k) {
      if (e.special[k]) w.push_back(0);
      else if (a.idf) {
        auto f = idf.find(e.ids[k]);
        // Tokens unseen in the references get the largest idf, as bert_score's defaultdict does.
        w.push_back(f != idf.end() ? f->second : std::log(static_cast<double>(items.size() + 1)));
      } else w.push_back(1);
    }
    return w;
  };
  for (const auto& it : items) {
    for (const std::string& cat : {it.category, std::string("all")}) {
      Scores& s = by_cat[cat];
      s.cand.push_back(it.answer);
      s.ref.push_back(it.reference);
      s.rouge.push_back(eval::rouge_l(it.answer, it.reference).f);
      s.bleu_s.push_back(eval::sentence_bleu4(it.answer, it.reference));
      if (bert) {
        auto c = bert->encode(it.answer, a.bert_layer), r = bert->encode(it.reference, a.bert_layer);
        eval::PrecisionRecallF b = eval::bertscore(c.embeddings, weights(c), r.embeddings, weights(r));
        if (baseline) b = eval::rescale_with_baseline(b, *baseline);
        s.bp.push_back(b.precision);
        s.br.push_back(b.recall);
        s.bf.push_back(b.f);
      }
      if (sbert) s.sb.push_back(eval::cosine(sbert->sentence_embedding(it.answer), sbert->sentence_embedding(it.reference)));
      if (glove) s.sms.push_back(eval::sentence_movers_similarity(it.answer, it.reference, *glove));
    }
  }

  // Action accuracy and the confusion matrix.
  long correct = 0, total = 0, majority_correct = 0, unparseable = 0;
  long maneuver_correct = 0;  // the maneuver right, whatever the speed
  std::map<std::string, std::map<std::string, long>> confusion;
  for (const auto& it : items) {
    if (it.category != std::string("action")) continue;
    agents::ParseResult truth = agents::parse_action(it.reference), pred = agents::parse_action(it.answer);
    const std::string t = truth.ok ? agents::format_action(truth.action) : "(unparseable)";
    const std::string p = pred.ok ? agents::format_action(pred.action) : "(unparseable)";
    confusion[t][p] += 1;
    ++total;
    if (!pred.ok) ++unparseable;
    if (truth.ok && pred.ok && truth.action == pred.action) ++correct;
    if (truth.ok && pred.ok && truth.action.maneuver == pred.action.maneuver) ++maneuver_correct;
    if (truth.ok && t == majority) ++majority_correct;
  }
  const double aa = total > 0 ? static_cast<double>(correct) / static_cast<double>(total) : kNaN;
  const double aa_maneuver = total > 0 ? static_cast<double>(maneuver_correct) / static_cast<double>(total) : kNaN;
  const double majority_aa = total > 0 && majority_n > 0 ? static_cast<double>(majority_correct) / static_cast<double>(total) : kNaN;
  const double fps = action_seconds > 0 ? static_cast<double>(action_answers) / action_seconds : kNaN;

  Json metrics = Json::object();
  for (const char* cat : {"all", "perception", "prediction", "reasoning", "action", "explanation"}) {
    auto f = by_cat.find(cat);
    if (f == by_cat.end()) continue;
    const Scores& s = f->second;
    metrics[cat] = {{"n", s.cand.size()},
                    {"bleu4_corpus", num(eval::corpus_bleu4(s.cand, s.ref))},
                    {"bleu4_sentence_mean", num(mean_of(s.bleu_s))},
                    {"rouge_l_f", num(mean_of(s.rouge))},
                    {"bertscore_p", bert ? num(mean_of(s.bp)) : Json(nullptr)},
                    {"bertscore_r", bert ? num(mean_of(s.br)) : Json(nullptr)},
                    {"bertscore_f1", bert ? num(mean_of(s.bf)) : Json(nullptr)},
                    {"sbert_cosine", sbert ? num(mean_of(s.sb)) : Json(nullptr)},
                    {"sms", glove ? num(mean_of(s.sms)) : Json(nullptr)}};
  }
  Json conf = Json::object();
  for (const auto& [t, row] : confusion) {
    Json r = Json::object();
    for (const auto& [p, n] : row) r[p] = n;
    conf[t] = r;
  }
  Json result = {{"model", model_dir},
                 {"model_description", m->describe()},
                 {"data", a.data},
                 {"split", a.split},
                 {"test_samples", test.size()},
                 {"questions", a.questions},
                 {"answers", items.size()},
                 {"aa", num(aa)},
                 {"aa_correct", correct},
                 {"aa_total", total},
                 {"aa_maneuver", num(aa_maneuver)},
                 {"unparseable_actions", unparseable},
                 {"majority_action", majority},
                 {"majority_aa", num(majority_aa)},
                 {"answers_per_second", num(fps)},
                 {"bert", a.bert.empty() ? Json(nullptr) : Json(a.bert)},
                 {"bert_layer", bert ? Json(layer_index) : Json(nullptr)},
                 {"bert_idf", a.idf},
                 {"bert_baseline", a.bert_baseline.empty() ? Json(nullptr) : Json(a.bert_baseline)},
                 {"sbert", a.sbert.empty() ? Json(nullptr) : Json(a.sbert)},
                 {"glove", a.glove.empty() ? Json(nullptr) : Json(a.glove)},
                 {"metrics", metrics},
                 {"confusion", conf}};

  std::ostringstream md;
  md << "# eval-model: `" << model_dir << "` on `" << a.data << "`\n\n"
     << m->describe() << "\n\n"
     << "| AA | maneuver-only AA | majority-action AA | answers/s (action) | unparseable |\n|---|---|---|---|---|\n"
     << "| " << cell(aa) << " (" << correct << "/" << total << ") | " << cell(aa_maneuver) << " | "
     << cell(majority_aa) << " (`" << majority << "`) | " << cell(fps) << " | " << unparseable << " |\n\n"
     << "| questions | n | BLEU-4 | ROUGE-L | BERTScore P | R | F1 | SBERT cos | SMS |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [cat, v] : metrics.items()) {
    auto g = [&](const char* k) { return v[k].is_null() ? std::string("n/a") : cell(v[k].get<double>()); };
    md << "| " << cat << " | " << v["n"].get<long>() << " | " << g("bleu4_corpus") << " | " << g("rouge_l_f") << " | "
       << g("bertscore_p") << " | " << g("bertscore_r") << " | " << g("bertscore_f1") << " | " << g("sbert_cosine")
       << " | " << g("sms") << " |\n";
  }
  md << "\nConfusion of actions (rows: annotated, columns: answered)\n\n";
  std::set<std::string> cols;
  for (const auto& [t, row] : confusion)
    for (const auto& [p, n] : row) cols.insert(p);
  md << "| annotated \\ answered |";
  for (const auto& c : cols) md << " " << c << " |";
  md << "\n|---|";
  for (size_t i = 0; i < cols.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [t, row] : confusion) {
    md << "| " << t << " |";
    for (const auto& c : cols) md << " " << (row.count(c) ? std::to_string(row.at(c)) : "") << " |";
    md << "\n";
  }

  fs::create_directories(a.out);
  sim::write_file_atomic((fs::path(a.out) / "results.json").string(), result.dump(2) + "\n");
  sim::write_file_atomic((fs::path(a.out) / "results.md").string(), md.str());
  std::string answers;
  for (const auto& it : items) {
    Json line = {{"question_id", it.question_id}, {"prompt", it.question}, {"text", it.answer},
                 {"answer_id", it.question_id}, {"model_id", fs::path(model_dir).filename().string()},
                 {"metadata", {{"category", it.category}, {"reference", it.reference}}}};
    answers += line.dump() + "\n";
  }
  sim::write_file_atomic((fs::path(a.out) / "answers.jsonl").string(), answers);
  std::printf("%s", md.str().c_str());
  std::printf("-> %s/results.json\n", a.out.c_str());
  return 0;
}

CommandRegistrar reg("eval-model", [](CLI::App& app) -> std::function<int()> {
  auto a = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand("eval-model", "Score a model's answers on a dataset's test split (AA, BLEU, ROUGE, BERTScore, SBERT, SMS)");
  cmd->add_option("--model", a->model, "Checkpoint folder (default: the embedded model)");
  cmd->add_option("--data", a->data, "Dataset folder (from socnav dataset)")->required();
  cmd->add_option("--split", a->split, "Score the test split (test.json) or the train split (sft.json)")
      ->capture_default_str();
  cmd->add_option("--train-data", a->train_data,
                  "Dataset whose train split gives the majority-action baseline (default: --data; "
                  "set it when --data is a separate held-out export)");
  cmd->add_option("--out", a->out, "Output folder")->capture_default_str();
  cmd->add_option("--bert", a->bert, "BERTScore encoder folder (BERT / RoBERTa, safetensors)");
  cmd->add_option("--bert-layer", a->bert_layer, "Encoder layer for BERTScore (negative: from the end)")
      ->transform(IntRange(-1000, 1000))
      ->capture_default_str();
  cmd->add_flag("--idf", a->idf, "BERTScore with idf weights from the references");
  cmd->add_option("--bert-baseline", a->bert_baseline, "Baseline file (LAYER,P,R,F rows) for rescaling");
  cmd->add_option("--sbert", a->sbert, "Sentence encoder folder (e.g. MiniLM) for SBERT cosine");
  cmd->add_option("--glove", a->glove, "GloVe text vectors for Sentence Mover's Similarity");
  cmd->add_option("--glove-max-words", a->glove_max_words, "Read only the first N vectors")
      ->transform(IntRange(0, 1000000000));
  cmd->add_option("--limit", a->limit, "Evaluate only the first N test samples")
      ->transform(IntRange(0, 1000000000));
  cmd->add_option("--questions", a->questions, "all or action")->capture_default_str();
  cmd->add_option("--max-new-tokens", a->max_new_tokens, "Generation budget per answer")
      ->transform(IntRange(1, 4096))
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Torch threads")
      ->transform(IntRange(1, 256))
      ->capture_default_str();
  cmd->add_flag("--task-prompt", a->task_prompt, "Prepend the paper's task system prompt");
  return [a] { return run(*a); };
});

}  // namespace
}  // namespace socnav::cli
