#pragma once
// Small file helpers for model/ loaders and writers (tokenizer files, configs, checkpoints).
#include <string>

namespace socnav::model {

// Whole file as bytes; a missing or unreadable file throws InputError naming it.
std::string read_text_file(const std::string& path);
// Writes PATH atomically (temporary file in the same folder, then rename); throws
// std::runtime_error on I/O failure.
void write_text_file_atomic(const std::string& path, const std::string& content);

}  // namespace socnav::model
