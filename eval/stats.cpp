#include "eval/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/rng.h"

namespace socnav::eval {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kZ95 = 1.959963984540054;  // two-sided 95% normal quantile

// Linear-interpolated quantile of sorted values (numpy's default "linear" method).
double quantile(const std::vector<double>& sorted, double q) {
  double pos = q * static_cast<double>(sorted.size() - 1);
  size_t i = static_cast<size_t>(std::floor(pos));
  if (i + 1 >= sorted.size()) return sorted.back();
  double f = pos - static_cast<double>(i);
  return sorted[i] + f * (sorted[i + 1] - sorted[i]);
}

}  // namespace

std::uint64_t stats_seed(const std::string& label) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : label) h = (h ^ c) * 1099511628211ULL;
  return mix64(h);
}

Interval bootstrap_mean_ci(const std::vector<double>& xs, std::uint64_t seed, int resamples) {
  std::vector<double> v;
  for (double x : xs)
    if (std::isfinite(x)) v.push_back(x);
  Interval out{kNan, kNan, kNan, static_cast<long>(v.size())};
  if (v.empty()) return out;
  double sum = 0;
  for (double x : v) sum += x;
  out.mean = sum / static_cast<double>(v.size());
  if (v.size() < 2) return out;
  Rng rng(seed);
  std::vector<double> means(static_cast<size_t>(resamples));
  for (auto& m : means) {
    double s = 0;
    for (size_t i = 0; i < v.size(); ++i) s += v[rng.below(v.size())];
    m = s / static_cast<double>(v.size());
  }
  std::sort(means.begin(), means.end());
  out.lo = std::min(out.mean, quantile(means, (1 - kConfidence) / 2));
  out.hi = std::max(out.mean, quantile(means, 1 - (1 - kConfidence) / 2));
  return out;
}

Interval wilson_interval(long successes, long n) {
  Interval out{kNan, kNan, kNan, n};
  if (n <= 0) return out;
  double p = static_cast<double>(successes) / static_cast<double>(n);
  double nn = static_cast<double>(n), z2 = kZ95 * kZ95;
  double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  double half = kZ95 * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  out.mean = p;
  // The ends are exact at 0 and n successes (the formula leaves rounding dust there).
  out.lo = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  out.hi = successes == n ? 1.0 : std::min(1.0, centre + half);
  return out;
}

Interval wilson_interval(const std::vector<double>& zero_one) {
  long n = 0, k = 0;
  for (double x : zero_one) {
    if (!std::isfinite(x)) continue;
    ++n;
    if (x > 0.5) ++k;
  }
  return wilson_interval(k, n);
}

}  // namespace socnav::eval
