// Which folder may include which (docs/startup.md, issue 16): common/ includes nothing of
// socnav's other folders, and model/ only common/ and itself, so the model libraries link
// without the simulator and the simulator without libtorch.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace socnav {
namespace {

namespace fs = std::filesystem;

// Every `#include "FOLDER/..."` of a .h/.cpp under `dir` whose FOLDER is not in `allowed`.
std::vector<std::string> foreign_includes(const std::string& dir,
                                          const std::vector<std::string>& allowed) {
  static const std::regex include(R"(^\s*#\s*include\s*"([a-z_]+)/)");
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(SOCNAV_SOURCE_DIR) / dir)) {
    const std::string ext = entry.path().extension().string();
    if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
    std::ifstream in(entry.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      bool ok = false;
      for (const auto& a : allowed) ok = ok || m[1] == a;
      if (!ok) found.push_back(entry.path().string() + ":" + std::to_string(n) + ": " + line);
    }
  }
  return found;
}

TEST(Layering, CommonIncludesOnlyItself) {
  for (const auto& line : foreign_includes("common", {"common"})) ADD_FAILURE() << line;
}

TEST(Layering, ModelIncludesOnlyCommonAndItself) {
  for (const auto& line : foreign_includes("model", {"common", "model"})) ADD_FAILURE() << line;
}

}  // namespace
}  // namespace socnav
