#pragma once
// `socnav bench <what>` subcommands register themselves the same way top-level commands do:
// each sim/cli/cmd_bench_*.cpp defines one static BenchRegistrar. Benchmarks print JSON on stdout.
#include <algorithm>
#include <vector>

#include "sim/cli/command.h"

namespace socnav::cli {

std::vector<CommandEntry>& bench_registry();

// The median every benchmark reports (0 for no samples).
inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct BenchRegistrar {
  BenchRegistrar(std::string name, CommandSetup setup) {
    bench_registry().push_back({std::move(name), std::move(setup)});
  }
};

}  // namespace socnav::cli
