#pragma once
// Reading files the user names (scenario extras, recorded tracks, trajectories to rescore):
// regular files only, so a FIFO, a device such as /dev/zero or a folder is one clear InputError
// instead of a hang or a misleading parse, and a size cap so a wrong path cannot eat memory.
#include <cstdint>
#include <string>

namespace socnav {

inline constexpr std::uintmax_t kMaxOutsideFileBytes = std::uintmax_t{1} << 30;  // 1 GiB

// The whole file as bytes; throws InputError naming `path` when it is missing, not a regular
// file, larger than max_bytes or unreadable.
std::string read_outside_file(const std::string& path,
                              std::uintmax_t max_bytes = kMaxOutsideFileBytes);

}  // namespace socnav
