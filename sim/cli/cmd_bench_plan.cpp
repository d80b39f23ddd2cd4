// socnav bench plan: planning time per decision with N people (agents/planning/bench_scene.h),
// for the default planner at its deterministic iteration cap and hard wall-clock budget, and
// (--compare) OMPL's RRT*, BIT* and PRM* side by side at equal anytime budgets: exact-solution
// rate, path cost on the problems every algorithm solved, time, and whether two runs with the
// same seed give the same trajectory. Prints JSON.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "agents/planning/bench_scene.h"
#include "agents/planning/ompl_planner.h"
#include "sim/cli/bench.h"
#include "sim/cli/option_ranges.h"

namespace socnav::cli {
namespace {

using agents::Action;
using agents::Maneuver;
using agents::Speed;

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

nlohmann::json stats(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  auto q = [&](double f) { return v[std::min(v.size() - 1, static_cast<size_t>(f * v.size()))]; };
  return {{"median", q(0.5)}, {"p90", q(0.9)}, {"max", v.back()}};
}

// The drive actions the trials cycle through (hold actions need no search).
const std::vector<Action>& trial_actions() {
  static const std::vector<Action> kActions = {
      {Maneuver::kContinueForward, Speed::kModerate, ""}, {Maneuver::kVeerLeft, Speed::kModerate, ""},
      {Maneuver::kVeerRight, Speed::kSlow, ""},           {Maneuver::kTurnLeft, Speed::kSlow, ""},
      {Maneuver::kContinueForward, Speed::kFast, ""},     {Maneuver::kTurnRight, Speed::kModerate, ""}};
  return kActions;
}

std::string trajectory_bytes(const agents::Trajectory& t) {
  std::ostringstream out;
  out.precision(17);
  for (const auto& p : t.points) out << p.t << ' ' << p.pose.x << ' ' << p.pose.y << ' ' << p.pose.theta << ' ' << p.v << '\n';
  return out.str();
}

struct Trial {
  agents::Plan plan;
  double cpu_ms = 0;
};

Trial run_trial(agents::Planner& planner, int people, std::uint64_t seed, double budget_ms) {
  agents::BenchScene scene;
  agents::make_bench_scene(scene, people, seed, trial_actions()[seed % trial_actions().size()]);
  scene.request.budget_ms = budget_ms;
  Trial t;
  double c0 = thread_cpu_ms();
  t.plan = planner.plan(scene.request);
  t.cpu_ms = thread_cpu_ms() - c0;
  return t;
}

struct PlanArgs {
  int people = 20;
  int trials = 60;
  double budget_ms = 20;
  bool compare = false;
};

int run(const PlanArgs& a) {
  nlohmann::json out;
  out["people"] = a.people;
  out["trials"] = a.trials;
  out["note"] = "wall times depend on machine load; cpu_ms is this thread's CPU time";

  // The default planner as episodes use it: iteration cap plus hard wall-clock budget.
  {
    agents::OmplPlannerConfig config;
    auto planner = agents::make_ompl_planner(config);
    std::vector<double> wall, cpu;
    std::map<std::string, int> status;
    for (int i = 0; i < a.trials; ++i) {
      Trial t = run_trial(*planner, a.people, static_cast<std::uint64_t>(i), a.budget_ms);
      wall.push_back(t.plan.planning_ms);
      cpu.push_back(t.cpu_ms);
      status[agents::to_string(t.plan.status)] += 1;
    }
    out["default"] = {{"planner", agents::kDefaultPlanner},
                      {"algorithm", config.algorithm},
                      {"max_iterations", config.max_iterations},
                      {"budget_ms", a.budget_ms},
                      {"wall_ms", stats(wall)},
                      {"cpu_ms", stats(cpu)},
                      {"status", status}};
  }

  if (a.compare) {
    nlohmann::json rows = nlohmann::json::array();
    for (double budget : {5.0, 10.0, 20.0}) {
      std::map<std::string, std::vector<Trial>> results;
      const std::vector<std::string> algorithms = {"rrtstar", "bitstar", "prmstar"};
      for (const auto& alg : algorithms) {
        agents::OmplPlannerConfig config;
        config.algorithm = alg;
        config.anytime = true;
        config.max_iterations = 1 << 30;  // time alone ends the search
        auto planner = agents::make_ompl_planner(config);
        for (int i = 0; i < a.trials; ++i)
          results[alg].push_back(run_trial(*planner, a.people, static_cast<std::uint64_t>(i), budget));
      }
      for (const auto& alg : algorithms) {
        int exact = 0;
        double cost = 0;
        int common = 0;
        std::vector<double> wall;
        for (int i = 0; i < a.trials; ++i) {
          const auto& t = results[alg][i];
          wall.push_back(t.plan.planning_ms);
          if (t.plan.status == agents::PlanStatus::kExact) ++exact;
          bool all = true;
          for (const auto& other : algorithms)
            all = all && results[other][i].plan.status == agents::PlanStatus::kExact;
          if (all) {
            cost += t.plan.cost;
            ++common;
          }
        }
        rows.push_back({{"algorithm", alg},
                        {"budget_ms", budget},
                        {"exact_rate", static_cast<double>(exact) / a.trials},
                        {"mean_cost_common", common ? nlohmann::json(cost / common) : nlohmann::json()},
                        {"common_problems", common},
                        {"wall_ms", stats(wall)}});
      }
    }
    out["compare"] = rows;

    // Determinism at the iteration cap: the same problem twice, on fresh planners.
    nlohmann::json det;
    for (const std::string alg : {"rrtstar", "bitstar", "prmstar"}) {
      agents::OmplPlannerConfig config;
      config.algorithm = alg;
      int same = 0, n = std::min(a.trials, 10);
      for (int i = 0; i < n; ++i) {
        auto p1 = agents::make_ompl_planner(config), p2 = agents::make_ompl_planner(config);
        auto t1 = run_trial(*p1, a.people, static_cast<std::uint64_t>(i), 1000.0);
        auto t2 = run_trial(*p2, a.people, static_cast<std::uint64_t>(i), 1000.0);
        if (trajectory_bytes(t1.plan.trajectory) == trajectory_bytes(t2.plan.trajectory)) ++same;
      }
      det[alg] = {{"identical", same}, {"of", n}};
    }
    out["determinism"] = det;
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

BenchRegistrar reg("plan", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<PlanArgs>();
  auto* cmd = app.add_subcommand("plan", "Planning time per decision with N people (JSON)");
  cmd->add_option("--people", args->people, "People in the scene")->capture_default_str()->transform(IntRange(0, 500));
  cmd->add_option("--trials", args->trials, "Planning problems")->capture_default_str()->transform(IntRange(1, 100000));
  cmd->add_option("--budget-ms", args->budget_ms, "Hard wall-clock budget per plan (ms)")
      ->capture_default_str()->check(RealRange(0.1, 60000.0));
  cmd->add_flag("--compare", args->compare,
                "Also compare RRT*, BIT* and PRM* at equal anytime budgets (5, 10, 20 ms)");
  return [args] { return run(*args); };
});

}  // namespace
}  // namespace socnav::cli
