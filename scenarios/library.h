#pragma once
// The scenario library on disk: finding scenario and suite files and summarising them for
// `socnav scenarios list` and `socnav scenarios validate`.
#include <string>
#include <vector>

#include "scenarios/scenario.h"

namespace socnav::scenarios {

// `path` itself when it is a file, else every *.yaml file under the folder (recursively),
// sorted so the order never depends on the file system. Throws InputError when `path` does not
// exist.
std::vector<std::string> find_yaml_files(const std::string& path);

// True when the file's `format:` is socnav/suite@1 (a suite, not a scenario).
bool is_suite_file(const std::string& path);

// The "Purpose: ..." sentence of a description, else its first sentence.
std::string purpose_of(const std::string& description);

struct PeopleCount {
  long long at_start = 0;      // placed by hand plus region spawns (count, or density x area)
  long long from_sources = 0;  // the most that sources can add over the episode (their `max`)
};
PeopleCount count_people(const Scenario& scenario);

}  // namespace socnav::scenarios
