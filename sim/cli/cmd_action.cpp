// socnav action parse "TEXT" | socnav action list: the action language from the command line
// (docs/actions.md). parse prints the parsed Action as JSON (unparseable text is a result with
// "ok": false, exit 0); list prints every action with its canonical sentence.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "agents/action.h"
#include "sim/cli/command.h"
#include "common/input_error.h"
#include "common/utf8.h"

namespace socnav::cli {
namespace {

nlohmann::json parse_json(const std::string& text) {
  agents::ParseResult r = agents::parse_action(text);
  nlohmann::json j;
  j["text"] = text;
  j["ok"] = r.ok;
  j["status"] = agents::to_string(r.code);
  j["message"] = r.status;
  if (r.ok) {
    j["maneuver"] = agents::to_string(r.action.maneuver);
    j["speed"] = agents::to_string(r.action.speed);
    j["target"] = r.action.target.empty() ? nlohmann::json() : nlohmann::json(r.action.target);
    j["canonical"] = agents::format_action(r.action);
  } else {
    j["maneuver"] = nullptr;
    j["speed"] = nullptr;
    j["target"] = nullptr;
    j["canonical"] = nullptr;
  }
  j["confidence"] = r.confidence;
  j["notes"] = r.notes;
  return j;
}

CommandRegistrar reg("action", [](CLI::App& app) -> std::function<int()> {
  auto* cmd = app.add_subcommand("action", "The action language: parse answers, list actions");
  cmd->require_subcommand(1);
  auto texts = std::make_shared<std::vector<std::string>>();
  auto* parse = cmd->add_subcommand("parse", "Parse answer text into an action (JSON)");
  parse->add_option("text", *texts, "Answer text (several: a JSON array)")->required();
  auto* list = cmd->add_subcommand("list", "Every action and its canonical sentence (JSON)");
  return [parse, list, texts] {
    if (parse->parsed()) {
      // Answers are text: refuse bytes that are not UTF-8 (the JSON output could not hold them).
      for (size_t i = 0; i < texts->size(); ++i) {
        const std::string& t = (*texts)[i];
        size_t bad = utf8_invalid_offset(t);
        if (bad != std::string::npos) {
          char byte[8];
          std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(t[bad]));
          throw InputError({"text " + std::to_string(i + 1), 0, 0},
                           std::string("invalid UTF-8 at byte ") + std::to_string(bad + 1) + " (" +
                               byte + "): '" + t + "'");
        }
      }
      if (texts->size() == 1) {
        std::printf("%s\n", parse_json(texts->front()).dump(2).c_str());
      } else {
        nlohmann::json all = nlohmann::json::array();
        for (const auto& t : *texts) all.push_back(parse_json(t));
        std::printf("%s\n", all.dump(2).c_str());
      }
      return 0;
    }
    if (list->parsed()) {
      nlohmann::json all = nlohmann::json::array();
      for (const auto& a : agents::all_actions())
        all.push_back({{"maneuver", agents::to_string(a.maneuver)},
                       {"speed", agents::to_string(a.speed)},
                       {"sentence", agents::format_action(a)}});
      std::printf("%s\n", all.dump(2).c_str());
      return 0;
    }
    return 2;
  };
});

}  // namespace
}  // namespace socnav::cli
