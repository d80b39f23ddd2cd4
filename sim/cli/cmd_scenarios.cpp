// socnav scenarios list|validate|show: browse, check and print the scenario library.
//   list [DIR]          one line per scenario: name, people, purpose
//   validate PATH...    files or folders (recursively); scenarios and suites; exit 0 only if all
//                       are valid, else one error per line and exit 2
//   show FILE           the fully resolved scenario (extends: and defaults applied) as YAML
#include <algorithm>
#include <cstdio>
#include <memory>

#include "agents/crowd/crowd.h"
#include "agents/policies/policy.h"
#include "scenarios/library.h"
#include "scenarios/suite.h"
#include "scenarios/vary.h"
#include "sim/cli/command.h"

namespace socnav::cli {
namespace {

// Everything `validate` checks for one scenario beyond loading it: the crowd builds (models,
// behaviours, groups and spawns accept their parameters), the policy exists, and every
// variation of the scenario's own vary: block is valid too.
void check_scenario_deeply(const std::string& file) {
  scenarios::Scenario base = scenarios::load_scenario(file);
  const auto names = agents::policy_names();
  if (std::find(names.begin(), names.end(), base.policy.name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    const scenarios::Value* p = base.resolved.find("policy");
    throw InputError(p ? p->where : base.resolved.where,
                     "policy: unknown policy '" + base.policy.name + "' (known: " + known + ")");
  }
  for (const auto& variation : scenarios::expand_vary(base.vary, scenarios::Value{})) {
    scenarios::Scenario s = variation.overrides.map.empty()
                                ? base
                                : scenarios::scenario_from_value(scenarios::apply_overrides(
                                      base.resolved, variation.overrides));
    agents::Crowd crowd(s, 0);
  }
}

int list(const std::string& dir) {
  std::printf("%-28s %-8s %s\n", "name", "people", "purpose");
  for (const auto& file : scenarios::find_yaml_files(dir)) {
    if (scenarios::is_suite_file(file)) continue;
    scenarios::Scenario s = scenarios::load_scenario(file);
    scenarios::PeopleCount n = scenarios::count_people(s);
    std::string people = std::to_string(n.at_start);
    if (n.from_sources > 0) people += "+" + std::to_string(n.from_sources);
    std::printf("%-28s %-8s %s\n", s.name.c_str(), people.c_str(),
                scenarios::purpose_of(s.description).c_str());
  }
  return 0;
}

int validate(const std::vector<std::string>& paths) {
  long files = 0, bad = 0;
  for (const auto& path : paths) {
    std::vector<std::string> found;
    try {
      found = scenarios::find_yaml_files(path);
    } catch (const InputError& e) {
      std::printf("%s\n", e.what());
      ++bad;
      continue;
    }
    for (const auto& file : found) {
      ++files;
      try {
        if (scenarios::is_suite_file(file)) {
          scenarios::load_suite(file);  // validates every scenario and variation it expands to
        } else {
          check_scenario_deeply(file);
        }
      } catch (const InputError& e) {
        std::printf("%s\n", e.what());
        ++bad;
      }
    }
  }
  std::fprintf(stderr, "%ld file(s) checked, %ld invalid\n", files, bad);
  return bad == 0 ? 0 : 2;
}

int show(const std::string& file) {
  std::fputs(
      scenarios::to_yaml(scenarios::scenario_to_value(scenarios::load_scenario(file))).c_str(),
      stdout);
  return 0;
}

struct Args {
  std::string dir = "scenarios";
  std::vector<std::string> paths;
  std::string file;
};

CommandRegistrar reg("scenarios", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("scenarios", "List, validate and show scenario files");
  cmd->require_subcommand(1);
  auto* list_cmd = cmd->add_subcommand("list", "One line per scenario: name, people, purpose");
  list_cmd->add_option("dir", args->dir, "Folder to list (recursively)")->capture_default_str();
  auto* validate_cmd =
      cmd->add_subcommand("validate", "Check scenario and suite files; exit 0 only if all valid");
  validate_cmd->add_option("paths", args->paths, "Files or folders")->required();
  auto* show_cmd = cmd->add_subcommand("show", "Print the fully resolved scenario as YAML");
  show_cmd->add_option("file", args->file, "Scenario file")->required();
  return [args, list_cmd, validate_cmd, show_cmd] {
    if (list_cmd->parsed()) return list(args->dir);
    if (validate_cmd->parsed()) return validate(args->paths);
    if (show_cmd->parsed()) return show(args->file);
    return 2;
  };
});

}  // namespace
}  // namespace socnav::cli
