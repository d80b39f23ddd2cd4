#pragma once
// The shell prefix that runs a command in 4 GB of memory, for tests that check that a hostile
// input cannot eat memory (issue 14). `ulimit -v` bounds address space, but ASan reserves
// terabytes of shadow address space at start and cannot run under it (`make sanitize`), so
// there the bound is ASan's own RSS limit instead.
namespace socnav::testing {

inline const char* memory_limit_prefix() {
#if defined(__SANITIZE_ADDRESS__)
  return "ASAN_OPTIONS=$ASAN_OPTIONS:hard_rss_limit_mb=4096 ";
#else
  return "ulimit -v 4194304; ";
#endif
}

}  // namespace socnav::testing
