#include "sim/cli/model_handoff.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "agents/policies/policy.h"

namespace socnav::cli {
namespace {

std::vector<char*>& saved_argv() {
  static std::vector<char*> argv;
  return argv;
}

}  // namespace

const std::vector<std::string>& model_commands() {
  static const std::vector<std::string> kModelCommands = {"ask",    "dataset", "eval-model",
                                                          "render", "serve",   "train"};
  return kModelCommands;
}

bool is_model_command(int argc, char** argv) {
  if (argc < 2) return false;
  const std::string command = argv[1];
  if (command == "bench")
    return argc >= 3 && (std::string(argv[2]) == "model" || std::string(argv[2]) == "render");
  for (const auto& name : model_commands())
    if (name == command) return true;
  return false;
}

void remember_argv(int argc, char** argv) { saved_argv().assign(argv, argv + argc); }

std::string model_executable_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::path("socnav-model") : self.parent_path() / "socnav-model")
      .string();
}

void hand_off_to_model() {
  if (agents::model_policies_linked()) return;
  const std::string path = model_executable_path();
  std::vector<char*> argv = saved_argv();
  if (argv.empty()) throw std::runtime_error("hand_off_to_model: remember_argv() was not called");
  argv[0] = const_cast<char*>(path.c_str());
  argv.push_back(nullptr);
  // libtorch's OpenMP workers spin for a while after each parallel region, and OpenBLAS's own
  // pool then competes with them for the cores: on 2 cores an SFT step spent most of its time
  // spinning (perf: libgomp and sched_yield about 70 % of samples) and took 2.3x as long.
  // libgomp reads the policy only at start-up, so it is set here, for the model process; a
  // value the user set stays. Results are the same bytes either way.
  setenv("OMP_WAIT_POLICY", "PASSIVE", /*overwrite=*/0);
  std::fflush(nullptr);  // nothing buffered may be lost or printed twice
  execv(path.c_str(), argv.data());
  // Only returns on failure.
  throw std::runtime_error("this command needs the model or the renderer, which run in " + path +
                           ": " + std::strerror(errno) +
                           " (build or install the socnav-model target)");
}

void hand_off_if_model_policy(const std::vector<std::string>& policies) {
  for (const auto& p : policies)
    if (agents::is_model_policy(p) || agents::is_camera_policy(p)) return hand_off_to_model();
}

}  // namespace socnav::cli
