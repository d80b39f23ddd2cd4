// socnav tokenize --tokenizer FILE "text": token ids as JSON (a tokenizer.json, a SentencePiece
// .model, or a model folder holding one). --tokens adds the token strings; --decode turns ids
// back into text.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "model/tokenizer.h"
#include "sim/cli/command.h"

namespace socnav::cli {
namespace {

struct TokenizeArgs {
  std::string tokenizer;
  std::string text;
  bool tokens = false;
  bool decode = false;
  bool skip_special = false;
};

std::vector<int> parse_ids(const std::string& text) {
  std::string s = text;
  for (char& c : s)
    if (c == ',' || c == '[' || c == ']') c = ' ';
  std::istringstream in(s);
  std::vector<int> ids;
  std::string word;
  while (in >> word) {
    size_t used = 0;
    int id = 0;
    try {
      id = std::stoi(word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != word.size()) throw UsageError("--decode: '" + word + "' is not a token id");
    ids.push_back(id);
  }
  return ids;
}

int run(const TokenizeArgs& a) {
  auto tok = model::load_tokenizer(a.tokenizer);
  if (a.decode) {
    std::vector<int> ids = parse_ids(a.text);
    // decode() skips unknown ids (as Hugging Face does); typed on the command line, one is a typo.
    for (int id : ids) {
      try {
        tok->id_to_token(id);
      } catch (const std::out_of_range& e) {
        throw UsageError(e.what());
      }
    }
    std::string text = tok->decode(ids, a.skip_special);
    std::printf("%s\n", nlohmann::json(text).dump().c_str());
    return 0;
  }
  std::vector<int> ids = tok->encode(a.text);
  if (!a.tokens) {
    std::printf("%s\n", nlohmann::json(ids).dump().c_str());
    return 0;
  }
  nlohmann::json out = {{"ids", ids}, {"tokens", nlohmann::json::array()}};
  for (int id : ids) out["tokens"].push_back(model::utf8_lossy(tok->id_to_token(id)));
  out["count"] = ids.size();
  std::printf("%s\n", out.dump().c_str());
  return 0;
}

CommandRegistrar reg("tokenize", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<TokenizeArgs>();
  auto* cmd = app.add_subcommand("tokenize", "Print the token ids of a text (JSON)");
  cmd->add_option("--tokenizer", args->tokenizer,
                  "tokenizer.json, SentencePiece .model, or a model folder")->required();
  cmd->add_option("text", args->text, "Text to encode (with --decode: ids, e.g. \"464,3290\")")
      ->required();
  cmd->add_flag("--tokens", args->tokens, "Also print the token strings");
  cmd->add_flag("--decode", args->decode, "Decode ids into text instead");
  cmd->add_flag("--skip-special", args->skip_special, "With --decode: drop special tokens");
  return [args] { return run(*args); };
});

}  // namespace
}  // namespace socnav::cli
