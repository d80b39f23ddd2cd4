#pragma once
// `socnav bench <what>` subcommands register themselves the same way top-level commands do:
// each sim/cli/cmd_bench_*.cpp defines one static BenchRegistrar. Benchmarks print JSON on stdout.
#include "sim/cli/command.h"

namespace socnav::cli {

std::vector<CommandEntry>& bench_registry();

struct BenchRegistrar {
  BenchRegistrar(std::string name, CommandSetup setup) {
    bench_registry().push_back({std::move(name), std::move(setup)});
  }
};

}  // namespace socnav::cli
