// Foundation tests: scenario loading, the closed loop, determinism and the CLI contract.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "eval/metrics.h"
#include "scenarios/scenario.h"
#include "sim/episode.h"
#include "sim/episode_output.h"

namespace socnav {
namespace {

const std::string kFrontal = std::string(SOCNAV_SOURCE_DIR) + "/scenarios/canonical/frontal_approach.yaml";

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

std::string run_csv(const std::string& policy, std::uint64_t seed) {
  auto scenario = scenarios::load_scenario(kFrontal);
  sim::RunOptions options;
  options.policy = policy;
  options.seed = seed;
  return sim::trajectory_csv(sim::run_episode(scenario, options).log);
}

TEST(Foundation, FrontalApproachRunsToTermination) {
  auto scenario = scenarios::load_scenario(kFrontal);
  sim::RunOptions options;
  auto result = sim::run_episode(scenario, options);
  EXPECT_NE(result.log.outcome, sim::Outcome::kRunning);
  ASSERT_FALSE(result.log.steps.empty());
  auto metrics = eval::compute_basic_metrics(result.log, sim::episode_info(scenario));
  EXPECT_GT(eval::metric(metrics, "path_length"), 1.0);
  EXPECT_FALSE(std::isnan(eval::metric(metrics, "min_distance_to_people")));
  // The decision period is 0.5 s: one decision every 10 physics steps.
  EXPECT_EQ(result.log.decisions.size(), (result.log.steps.size() + 9) / 10);
}

TEST(Foundation, StopPolicyNeverMoves) {
  auto scenario = scenarios::load_scenario(kFrontal);
  sim::RunOptions options;
  options.policy = "stop";
  options.max_time = 3;
  auto result = sim::run_episode(scenario, options);
  auto metrics = eval::compute_basic_metrics(result.log, sim::episode_info(scenario));
  EXPECT_LT(eval::metric(metrics, "path_length"), 0.05);
}

TEST(Foundation, SameSeedSameBytes) {
  EXPECT_EQ(run_csv("goal-straight", 7), run_csv("goal-straight", 7));
}

// Golden hash of the frontal-approach trajectory. If a deliberate change to the physics, crowd
// or controller alters it, update the constant in the same commit and say why.
TEST(Foundation, GoldenTrajectoryHash) {
  std::string csv = run_csv("goal-straight", 0);
  std::printf("frontal_approach goal-straight seed 0: %zu bytes, hash %016llx\n", csv.size(),
              static_cast<unsigned long long>(fnv1a(csv)));
  EXPECT_EQ(fnv1a(csv), 0x449516b9d69408cbULL) << "update the golden hash if the change is intended";
}

TEST(Scenario, MalformedYamlNamesFileLineColumn) {
  try {
    scenarios::load_scenario_text("format: socnav/scenario@1\nname: [unclosed\n", "bad.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "bad.yaml");
    EXPECT_GT(e.where().line, 0);
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos);
  }
}

TEST(Scenario, WrongTypeIsRejectedWithKeyPath) {
  std::string yaml =
      "format: socnav/scenario@1\nname: x\nrobot:\n  start: [0, 0, 0]\n  goal: [1, 1]\n"
      "  max_speed: fast\n";
  try {
    scenarios::load_scenario_text(yaml, "t.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 6);
    EXPECT_EQ(e.where().column, 14);
    EXPECT_NE(std::string(e.what()).find("robot.max_speed"), std::string::npos) << e.what();
  }
}

TEST(Scenario, UnknownKeyListsKnownOnes) {
  std::string yaml = "format: socnav/scenario@1\nname: x\nrobot: {start: [0,0,0], goal: [1,1]}\nspeed: 3\n";
  try {
    scenarios::load_scenario_text(yaml, "t.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 4);
    EXPECT_NE(std::string(e.what()).find("unknown key 'speed'"), std::string::npos) << e.what();
  }
}

TEST(Scenario, MissingFileIsAnInputError) {
  EXPECT_THROW(scenarios::load_scenario("/nonexistent/x.yaml"), InputError);
}

}  // namespace
}  // namespace socnav
