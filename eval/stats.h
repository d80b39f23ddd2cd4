#pragma once
// Statistics for sweeps: seeded percentile-bootstrap confidence intervals of a mean, Wilson score
// intervals for rates, and paired differences over shared seeds. Seeded from the data's labels,
// so the same results give the same intervals on every run and thread count.
#include <cstdint>
#include <string>
#include <vector>

namespace socnav::eval {

struct Interval {
  double mean;  // NaN when n == 0
  double lo;    // NaN when n < 2 (no interval from one value)
  double hi;
  long n = 0;   // defined values used
};

inline constexpr int kBootstrapResamples = 2000;
inline constexpr double kConfidence = 0.95;

// Mean of the finite values of xs with a 95% percentile-bootstrap interval.
Interval bootstrap_mean_ci(const std::vector<double>& xs, std::uint64_t seed,
                           int resamples = kBootstrapResamples);

// Wilson score interval of a rate: `successes` out of n (95%).
Interval wilson_interval(long successes, long n);
// Same for a list of 0/1 values (NaNs skipped).
Interval wilson_interval(const std::vector<double>& zero_one);

// A seed from labels (FNV-1a mixed), e.g. stats_seed("frontal|goal-straight|spl").
std::uint64_t stats_seed(const std::string& label);

}  // namespace socnav::eval
