// Statistics, aggregation and the comparison table on hand-made result sets.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/aggregate.h"
#include "eval/compare.h"
#include "eval/stats.h"

namespace socnav::eval {
namespace {

TEST(Stats, WilsonMatchesTheTextbook) {
  Interval w = wilson_interval(8, 10);
  EXPECT_NEAR(w.mean, 0.8, 1e-12);
  EXPECT_NEAR(w.lo, 0.4902, 1e-4);
  EXPECT_NEAR(w.hi, 0.9433, 1e-4);
  Interval all = wilson_interval(10, 10);
  EXPECT_NEAR(all.hi, 1.0, 1e-12);
  EXPECT_NEAR(all.lo, 0.7225, 1e-4);
  EXPECT_TRUE(std::isnan(wilson_interval(0, 0).mean));
}

TEST(Stats, BootstrapIsSeededAndBracketsTheMean) {
  std::vector<double> xs{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, NAN};
  Interval a = bootstrap_mean_ci(xs, 42), b = bootstrap_mean_ci(xs, 42);
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  EXPECT_EQ(a.n, 10);  // NaN skipped
  EXPECT_NEAR(a.mean, 4.5, 1e-12);
  EXPECT_LT(a.lo, 4.5);
  EXPECT_GT(a.hi, 4.5);
  EXPECT_GT(a.hi - a.lo, 2.5);  // standard error 0.91: about +-1.8
  EXPECT_LT(a.hi - a.lo, 4.5);
  Interval c = bootstrap_mean_ci({3, 3, 3}, 1);
  EXPECT_EQ(c.lo, 3);
  EXPECT_EQ(c.hi, 3);
  Interval one = bootstrap_mean_ci({3}, 1);
  EXPECT_EQ(one.mean, 3);
  EXPECT_TRUE(std::isnan(one.lo));  // no interval from one value
  EXPECT_TRUE(std::isnan(bootstrap_mean_ci({}, 1).mean));
}

// Two policies over seeds 0..4 on one scenario; B = A + 2 on "x", A alone on seed 5.
ResultSet paired_set() {
  ResultSet r;
  r.source = "test";
  r.meta["metrics_profile"] = "socnav";
  long index = 0;
  for (const char* policy : {"A", "B"}) {
    for (int seed = 0; seed < (policy[0] == 'A' ? 6 : 5); ++seed) {
      EpisodeRecord e;
      e.index = index++;
      e.scenario = "s";
      e.policy = policy;
      e.seed = static_cast<std::uint64_t>(seed);
      e.key = "s||" + std::to_string(seed) + "|" + policy;
      double x = seed + (policy[0] == 'B' ? 2.0 : 0.0);
      e.metrics = {{"success", policy[0] == 'A' ? 1.0 : 0.0}, {"path_length", x}};
      r.episodes.push_back(e);
    }
  }
  return r;
}

TEST(Aggregate, GroupsRatesAndPairedDifferences) {
  ResultSet r = paired_set();
  auto groups = summarise(r, GroupBy::kScenarioPolicy);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].episodes, 6);
  const MetricSummary* s = groups[0].find("success");
  ASSERT_NE(s, nullptr);
  EXPECT_TRUE(s->is_rate);
  EXPECT_NEAR(s->value.lo, wilson_interval(6, 6).lo, 1e-12);
  EXPECT_NEAR(groups[1].find("path_length")->value.mean, 4.0, 1e-12);  // 2..6
  auto diffs = paired_differences(r, "A", "B", false);
  for (const auto& d : diffs) {
    if (d.metric != "path_length") continue;
    EXPECT_EQ(d.difference.n, 5);  // seed 5 has no partner
    EXPECT_NEAR(d.difference.mean, 2.0, 1e-12);
    EXPECT_NEAR(d.difference.lo, 2.0, 1e-12);
    EXPECT_NEAR(d.difference.hi, 2.0, 1e-12);
  }
}

TEST(Compare, BoldsTheBestByDirection) {
  ResultSet r = paired_set();
  CompareOptions o;
  o.metrics = {"success", "path_length"};
  std::string md = compare_table(r, o);
  // success: A is best (higher); path_length: A is best (lower).
  EXPECT_NE(md.find("| success ↑ | **1.000"), std::string::npos) << md;
  EXPECT_NE(md.find("| path_length ↓ | **2.500"), std::string::npos) << md;
  EXPECT_NE(md.find("B - A"), std::string::npos);
  EXPECT_NE(md.find("2.000 ± 0.000 (5 pairs)"), std::string::npos) << md;
  o.format = TableFormat::kText;
  std::string text = compare_table(r, o);
  EXPECT_EQ(text.find("**"), std::string::npos);
  EXPECT_NE(text.find("*"), std::string::npos);
  o.policies = {"A", "C"};
  EXPECT_THROW(compare_table(r, o), std::invalid_argument);
}

}  // namespace
}  // namespace socnav::eval
