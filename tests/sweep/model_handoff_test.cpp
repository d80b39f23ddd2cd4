// The two executables (docs/startup.md): `socnav` carries no libtorch and only the OpenCV
// modules it uses, and hands what needs the model to socnav-model with the same argv, so a
// sweep of a suite that lists esocialnav gives the same results through either.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "sim/results_db.h"

namespace socnav {
namespace {

namespace fs = std::filesystem;

const std::string kBin = SOCNAV_BINARY_DIR;

// Runs a shell command; returns its exit code and fills `output` (stdout + stderr).
int shell(const std::string& command, std::string* output) {
  const fs::path log =
      fs::temp_directory_path() / ("socnav_handoff_log_" + std::to_string(getpid()));
  const int rc = std::system((command + " > " + log.string() + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  *output = s.str();
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(ModelHandoff, SocnavLinksNoTorchAndOnlyTheOpenCvModulesItUses) {
  std::string libs;
  ASSERT_EQ(shell("ldd " + kBin + "/socnav", &libs), 0) << libs;
  // (libgdal still comes with Debian's opencv_imgcodecs: docs/startup.md.)
  for (const char* unwanted : {"libtorch", "libc10", "opencv_dnn", "opencv_highgui", "libQt5"})
    EXPECT_EQ(libs.find(unwanted), std::string::npos) << unwanted << " in\n" << libs;
  std::string model_libs;
  ASSERT_EQ(shell("ldd " + kBin + "/socnav-model", &model_libs), 0) << model_libs;
  EXPECT_NE(model_libs.find("libtorch"), std::string::npos);
}

TEST(ModelHandoff, ModelCommandsAndModelPoliciesRunInSocnavModel) {
  std::string out;
  EXPECT_EQ(shell(kBin + "/socnav eval-model --help", &out), 0) << out;
  EXPECT_NE(out.find("--model"), std::string::npos) << out;
  EXPECT_EQ(shell(kBin + "/socnav bench model --help", &out), 0) << out;
  EXPECT_EQ(shell(kBin + "/socnav --help", &out), 0) << out;
  EXPECT_NE(out.find("eval-model"), std::string::npos) << "model commands listed:\n" << out;

  const fs::path dir = fs::temp_directory_path() / ("socnav_handoff_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string suite = (dir / "suite.yaml").string();
  std::ofstream(suite) << "format: socnav/suite@1\nname: handoff\nscenarios: [" << SOCNAV_SOURCE_DIR
                       << "/scenarios/canonical/frontal_approach.yaml]\n"
                       << "seeds: 1\npolicies: [esocialnav, goal-straight]\n";
  std::vector<eval::ResultSet> results;
  for (const char* bin : {"socnav", "socnav-model"}) {
    const std::string results_dir = (dir / bin).string();
    ASSERT_EQ(
        shell(kBin + "/" + bin + " sweep " + suite + " --max-time 2 --out " + results_dir, &out), 0)
        << out;
    results.push_back(sim::read_results(results_dir));
    ASSERT_EQ(results.back().episodes.size(), 2u);
    for (const auto& e : results.back().episodes)
      EXPECT_TRUE(e.ok()) << e.policy << ": " << e.error;
  }
  for (size_t i = 0; i < 2; ++i) {  // deterministic columns only (wall times differ)
    const auto& a = results[0].episodes[i];
    const auto& b = results[1].episodes[i];
    EXPECT_EQ(a.key, b.key);
    EXPECT_EQ(a.outcome, b.outcome);
    EXPECT_EQ(a.steps, b.steps);
    ASSERT_EQ(a.metrics.size(), b.metrics.size());
    for (size_t m = 0; m < a.metrics.size(); ++m) {
      EXPECT_EQ(a.metrics[m].first, b.metrics[m].first);
      if (!(std::isnan(a.metrics[m].second) && std::isnan(b.metrics[m].second))) {
        EXPECT_EQ(a.metrics[m].second, b.metrics[m].second) << a.key << " " << a.metrics[m].first;
      }
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace socnav
