#pragma once
// The `socnav` CLI carries neither libtorch nor the renderer (OSMesa, OpenCV), so it starts in
// milliseconds; what needs either runs in socnav-model, the same CLI plus the model and render
// commands, the esocialnav policy and the renderer, installed next to it (sim/CMakeLists.txt).
// socnav replaces itself by socnav-model (execv, same argv, so exit codes, stdin/stdout and
// signals stay the caller's) for:
//   - a command of model_commands() or `bench model` / `bench render`, checked in main() before
//     parsing;
//   - run / sweep whose policies include one that needs the model or camera frames, or a run
//     that records video or frames: checked by the command once it knows its policies and
//     before it writes anything.
// In socnav-model (and any program linking agents_model) these are no-ops.
#include <string>
#include <vector>

namespace socnav::cli {

// Top-level commands that exist only in socnav-model: those of the model and those that draw.
const std::vector<std::string>& model_commands();
// True when argv names one of those, or `bench model` / `bench render`.
bool is_model_command(int argc, char** argv);

// Remembers argv for hand_off_to_model(); main() calls it first.
void remember_argv(int argc, char** argv);
// Execs socnav-model with the remembered argv when this program lacks the model; returns when
// it has it. Throws std::runtime_error when socnav-model is missing or cannot be executed.
void hand_off_to_model();
// hand_off_to_model() when any of `policies` needs the model or camera frames.
void hand_off_if_model_policy(const std::vector<std::string>& policies);

// Where socnav-model is expected: next to the running executable.
std::string model_executable_path();

}  // namespace socnav::cli
