// policy.latency: decisions delayed on the simulation clock, overlapping ones dropped, the
// YAML forms and their errors, and no change at all without it.
#include <gtest/gtest.h>

#include "eval/metrics.h"
#include "scenarios/scenario.h"
#include "sim/episode.h"
#include "sim/episode_output.h"
#include "tests/unit/canonical_text.h"

namespace socnav {
namespace {

// frontal_approach (decisions every 0.5 s, dt 0.05 s) with `latency: VALUE` in its policy block.
std::string frontal_with(const std::string& latency) {
  return testing_support::canonical_with("frontal_approach", "policy",
                                         latency.empty() ? "" : "latency: " + latency);
}

sim::EpisodeResult run(const std::string& latency, const std::string& policy = "oracle") {
  scenarios::Scenario s = scenarios::load_scenario_text(frontal_with(latency), "lat.yaml");
  sim::RunOptions o;
  o.policy = policy;
  o.seed = 1;
  o.max_time = 8;
  return sim::run_episode(s, o);
}

double metric(const sim::EpisodeResult& r, const std::string& name) {
  scenarios::Scenario s = scenarios::load_scenario_text(frontal_with(""), "lat.yaml");
  return eval::metric(eval::compute_metrics(r.log, sim::episode_info(s), "socnav"), name);
}

TEST(Latency, NoneChangesNothing) {
  sim::EpisodeResult plain = run(""), none = run("none"), zero = run("0");
  EXPECT_EQ(sim::trajectory_csv(plain.log), sim::trajectory_csv(none.log));
  EXPECT_EQ(sim::trajectory_csv(plain.log), sim::trajectory_csv(zero.log));
  EXPECT_EQ(metric(plain, "decision_age_max"), 0.0);
  EXPECT_EQ(metric(plain, "dropped_decisions"), 0.0);
}

TEST(Latency, FixedDelayActsLaterOnTheOldFrame) {
  sim::EpisodeResult r = run("0.3");
  ASSERT_GE(r.log.decisions.size(), 10u);
  for (const auto& d : r.log.decisions) {
    EXPECT_NE(d.status, sim::kDroppedDecision);
    if (!d.plan_status.empty()) EXPECT_NEAR(d.age, 0.3, 1e-9);
  }
  EXPECT_NEAR(metric(r, "decision_age_avg"), 0.3, 1e-9);
  // The robot stands still until its first decision reaches it at t = 0.3 s (6 steps of 0.05).
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(r.log.steps[i].robot.v, 0.0) << i;
  EXPECT_GT(r.log.steps[10].robot.v, 0.0);
  EXPECT_NE(sim::trajectory_csv(r.log), sim::trajectory_csv(run("").log));
  EXPECT_EQ(sim::trajectory_csv(r.log), sim::trajectory_csv(run("0.3").log));  // deterministic
}

TEST(Latency, DecisionsDueWhileOneIsPendingAreDropped) {
  // 0.7 s per decision, one due every 0.5 s: 0 runs, 0.5 is dropped, 1.0 runs (0's reached the
  // robot at 0.7), 1.5 is dropped, ...
  sim::EpisodeResult r = run("0.7");
  ASSERT_GE(r.log.decisions.size(), 6u);
  for (size_t i = 0; i < r.log.decisions.size(); ++i)
    EXPECT_EQ(r.log.decisions[i].status == sim::kDroppedDecision, i % 2 == 1) << i;
  EXPECT_EQ(metric(r, "dropped_decisions"), static_cast<double>(r.log.decisions.size() / 2));
  EXPECT_NEAR(metric(r, "decision_age_max"), 0.7, 1e-9);
  // Exactly one decision period: the next decision is not blocked by the one reaching the robot.
  EXPECT_EQ(metric(run("0.5"), "dropped_decisions"), 0.0);
}

TEST(Latency, CostModelAndMeasuredForms) {
  // goal-straight looks at no frame and generates no tokens: the cost model costs nothing.
  EXPECT_EQ(
      sim::trajectory_csv(run("{per_image: 0.2, per_prompt_token: 0.01}", "goal-straight").log),
      sim::trajectory_csv(run("", "goal-straight").log));
  scenarios::Scenario s = scenarios::load_scenario_text(
      frontal_with("{per_image: 0.2, per_generated_token: 0.01}"), "lat.yaml");
  EXPECT_EQ(s.policy.latency.kind, scenarios::LatencySpec::Kind::kCostModel);
  EXPECT_EQ(s.policy.latency.per_image, 0.2);
  // `scenarios show` writes it back and it loads to the same spec.
  scenarios::Scenario again = scenarios::scenario_from_value(scenarios::scenario_to_value(s));
  EXPECT_EQ(again.policy.latency.per_generated_token, 0.01);
  EXPECT_TRUE(again.policy.params.map.empty());  // not handed to the policy as a parameter
  scenarios::Scenario m = scenarios::load_scenario_text(frontal_with("measured"), "lat.yaml");
  sim::RunOptions o;
  o.max_time = 1;
  sim::EpisodeResult r = sim::run_episode(m, o);
  EXPECT_FALSE(sim::episode_summary(m, o, r, {})["deterministic"].get<bool>());
  EXPECT_GT(r.log.decisions[0].age, 0.0);
}

TEST(Latency, BadValuesAreLocatedErrors) {
  auto error_of = [](const std::string& latency) -> std::string {
    try {
      scenarios::load_scenario_text(frontal_with(latency), "lat.yaml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error_of("-1").find("lat.yaml:34:12"), std::string::npos) << error_of("-1");
  EXPECT_NE(error_of("61").find("policy.latency"), std::string::npos) << error_of("61");
  EXPECT_NE(error_of("soon").find("lat.yaml:34:12"), std::string::npos) << error_of("soon");
  EXPECT_NE(error_of("{per_imag: 1}").find("per_imag"), std::string::npos);
  EXPECT_NE(error_of("[1, 2]").find("expected none, measured"), std::string::npos);
}

}  // namespace
}  // namespace socnav
