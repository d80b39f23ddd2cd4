#pragma once
// The text of a canonical scenario with one line added to a block (tests of scenario keys:
// latency, perception, safety). An empty `line` leaves the file as it is.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace socnav::testing_support {

// scenarios/canonical/NAME.yaml with "  LINE" as the first line of its top-level `block:`.
inline std::string canonical_with(const std::string& name, const std::string& block,
                                  const std::string& line) {
  std::ifstream in(std::string(SOCNAV_SOURCE_DIR) + "/scenarios/canonical/" + name + ".yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  if (!line.empty()) {
    const std::string key = "\n" + block + ":";
    size_t at = yaml.find(key);
    EXPECT_NE(at, std::string::npos) << name << " has no " << block << " block";
    if (at != std::string::npos) yaml.insert(at + key.size(), "\n  " + line);
  }
  return yaml;
}

}  // namespace socnav::testing_support
