#pragma once
// Shared helpers of the fuzz targets (tests/fuzz/*.cpp, issue 14). Each target file defines
// LLVMFuzzerTestOneInput: built alone against libFuzzer (`make fuzz`, build-fuzz/), or renamed
// to socnav_fuzz_<target> by tests/fuzz/CMakeLists.txt and linked into test_fuzz_smoke with
// smoke_main.cpp (every `make test`).
//
// Contract checked: bad input ends in socnav::InputError (one line, valid UTF-8: InputError
// escapes its message) or in the documented status value; any other exception escaping the
// target, a crash, a sanitizer report, a timeout or an allocation over the limits is a finding.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "common/input_error.h"
#include "common/utf8.h"

#ifndef SOCNAV_SOURCE_DIR
#error "SOCNAV_SOURCE_DIR must name the repository root"
#endif

namespace socnav::fuzz {

inline std::string as_text(const std::uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The message of an expected error must stay one printable line.
inline void check_message(const std::string& what) {
  if (what.find('\n') != std::string::npos || what.find('\r') != std::string::npos)
    throw std::logic_error("error message spans lines: " + what);
  if (!is_valid_utf8(what)) throw std::logic_error("error message is not valid UTF-8");
}

// Runs fn: an InputError is the expected end of bad input; anything else escapes (a finding).
template <class F>
void expect_input_error(F&& fn) {
  try {
    fn();
  } catch (const socnav::InputError& e) {
    check_message(e.what());
  }
}

// The input as a file without touching the disk: a memfd (a regular file, as the loaders
// require), named by /proc/self/fd/N.
class MemFile {
 public:
  MemFile(const std::uint8_t* data, size_t size) {
    fd_ = memfd_create("socnav-fuzz", MFD_CLOEXEC);
    if (fd_ < 0) throw std::logic_error("memfd_create failed");
    size_t done = 0;
    while (done < size) {
      ssize_t n = ::write(fd_, data + done, size - done);
      if (n <= 0) throw std::logic_error("memfd write failed");
      done += static_cast<size_t>(n);
    }
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  ~MemFile() { ::close(fd_); }
  MemFile(const MemFile&) = delete;
  MemFile& operator=(const MemFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace socnav::fuzz
