// Fuzz target: a suite file (scenarios::load_suite: scenario files and folders, seeds, policies,
// vary axes, episode-key uniqueness). The input is written to TMP/suites/fuzz.yaml, where
// TMP/{canonical,classic,sidewalk} link to the repository's scenario folders, so the repo's own
// suites (../canonical, ...) load as they do from scenarios/suites/.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "scenarios/suite.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

namespace fs = std::filesystem;

struct SuiteDir {
  fs::path root, file;
  SuiteDir() {
    std::string tmpl = (fs::temp_directory_path() / "socnav-fuzz-suite-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::logic_error("mkdtemp failed");
    root = tmpl;
    fs::create_directory(root / "suites");
    for (const char* d : {"canonical", "classic", "sidewalk"})
      fs::create_directory_symlink(fs::path(SOCNAV_SOURCE_DIR) / "scenarios" / d, root / d);
    file = root / "suites" / "fuzz.yaml";
  }
  ~SuiteDir() {
    std::error_code ec;
    fs::remove_all(root, ec);  // removes the links, never what they point to
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  static SuiteDir dir;
  {
    std::ofstream out(dir.file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) throw std::logic_error("cannot write " + dir.file.string());
  }
  socnav::fuzz::expect_input_error([&] {
    socnav::scenarios::Suite suite = socnav::scenarios::load_suite(dir.file.string());
    if (!socnav::scenarios::first_duplicate_key(suite).empty())
      throw std::logic_error("load_suite returned a suite whose episode keys collide");
  });
  return 0;
}
