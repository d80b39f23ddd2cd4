// The two executables (docs/startup.md): `socnav` carries neither libtorch nor the renderer
// (OSMesa, OpenCV), and hands what needs them to socnav-model with the same argv, so a sweep of
// a suite that lists esocialnav gives the same results through either, and a render through
// socnav writes the frame socnav-model writes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <vector>

#include "agents/policies/policy.h"
#include "scenarios/scenario.h"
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

TEST(ModelHandoff, SocnavLinksNeitherTorchNorTheRenderer) {
  std::string libs;
  ASSERT_EQ(shell("ldd " + kBin + "/socnav", &libs), 0) << libs;
  for (const char* unwanted :
       {"libtorch", "libc10", "libopencv", "libOSMesa", "libLLVM", "libgdal"})
    EXPECT_EQ(libs.find(unwanted), std::string::npos) << unwanted << " in\n" << libs;
  std::string model_libs;
  ASSERT_EQ(shell("ldd " + kBin + "/socnav-model", &model_libs), 0) << model_libs;
  for (const char* wanted : {"libtorch", "libOSMesa", "libopencv_videoio"})
    EXPECT_NE(model_libs.find(wanted), std::string::npos) << wanted;
}

// The hand-off decides by name (agents::is_camera_policy) before any policy exists; the
// policies themselves say needs_image(). The two must agree for every built-in policy.
TEST(ModelHandoff, CameraPoliciesByNameAreThoseThatNeedImages) {
  const scenarios::Scenario scenario = scenarios::load_scenario(
      std::string(SOCNAV_SOURCE_DIR) + "/scenarios/canonical/frontal_approach.yaml");
  agents::PolicyOptions options;
  options.model.endpoint = "http://127.0.0.1:9/v1/chat/completions";  // never contacted here
  for (const auto& name : agents::policy_names()) {
    std::unique_ptr<agents::Policy> policy;
    ASSERT_NO_THROW(policy = agents::make_policy(name, scenarios::PolicySpec{}, scenario, options))
        << name;
    EXPECT_EQ(policy->needs_image(), agents::is_camera_policy(name)) << name;
  }
}

TEST(ModelHandoff, CommandsThatDrawRunInSocnavModel) {
  const fs::path dir =
      fs::temp_directory_path() / ("socnav_handoff_draw_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string scenario =
      std::string(SOCNAV_SOURCE_DIR) + "/scenarios/canonical/frontal_approach.yaml";
  std::string out;
  std::vector<std::string> frames;
  for (const char* bin : {"socnav", "socnav-model"}) {
    const std::string png = (dir / (std::string(bin) + ".png")).string();
    ASSERT_EQ(shell(kBin + "/" + bin + " render " + scenario + " --t 0.5 --out " + png, &out), 0)
        << out;
    std::ifstream in(png, std::ios::binary);
    frames.push_back(std::string(std::istreambuf_iterator<char>(in), {}));
    EXPECT_GT(frames.back().size(), 1000u) << bin;
  }
  EXPECT_EQ(frames[0], frames[1]);
  // A run that records frames, with a policy that needs none, is handed off too.
  ASSERT_EQ(shell(kBin + "/socnav run " + scenario +
                      " --policy goal-straight --max-time 0.5 --frames"
                      " --out " +
                      (dir / "run").string(),
                  &out),
            0)
      << out;
  EXPECT_FALSE(fs::is_empty(dir / "run" / "frames"));
  fs::remove_all(dir);
}

TEST(ModelHandoff, ModelCommandsAndModelPoliciesRunInSocnavModel) {
  std::string out;
  EXPECT_EQ(shell(kBin + "/socnav eval-model --help", &out), 0) << out;
  EXPECT_NE(out.find("--model"), std::string::npos) << out;
  EXPECT_EQ(shell(kBin + "/socnav bench model --help", &out), 0) << out;
  EXPECT_EQ(shell(kBin + "/socnav --help", &out), 0) << out;
  EXPECT_NE(out.find("eval-model"), std::string::npos) << "model commands listed:\n" << out;
  EXPECT_EQ(shell(kBin + "/socnav bench --help", &out), 0) << out;
  EXPECT_NE(out.find("render"), std::string::npos) << "bench render listed:\n" << out;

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
