#pragma once
// The `socnav` CLI carries no libtorch, so it starts in milliseconds; what needs the model runs
// in socnav-model, the same CLI plus the model commands and the esocialnav policy, installed next
// to it (sim/CMakeLists.txt). socnav replaces itself by socnav-model (execv, same argv, so exit
// codes, stdin/stdout and signals stay the caller's) for:
//   - a model command (kModelCommands, `bench model`), checked in main() before parsing;
//   - run / render / sweep / dataset whose policies include a model-backed one, checked by the
//     command once it knows its policies and before it writes anything.
// In socnav-model (and any program linking agents_model) these are no-ops.
#include <string>
#include <vector>

namespace socnav::cli {

// Top-level commands that exist only in socnav-model.
const std::vector<std::string>& model_commands();
// True when argv names a model command (including `bench model`).
bool is_model_command(int argc, char** argv);

// Remembers argv for hand_off_to_model(); main() calls it first.
void remember_argv(int argc, char** argv);
// Execs socnav-model with the remembered argv when this program lacks the model; returns when
// it has it. Throws std::runtime_error when socnav-model is missing or cannot be executed.
void hand_off_to_model();
// hand_off_to_model() when any of `policies` is model-backed.
void hand_off_if_model_policy(const std::vector<std::string>& policies);

// Where socnav-model is expected: next to the running executable.
std::string model_executable_path();

}  // namespace socnav::cli
