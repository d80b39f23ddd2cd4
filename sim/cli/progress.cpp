#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "sim/cli/command.h"

namespace socnav::cli {
namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

Progress::Progress(std::string label, long total)
    : label_(std::move(label)), total_(total), tty_(isatty(STDERR_FILENO)), start_s_(now_s()) {}

void Progress::update(long done) {
  double elapsed = now_s() - start_s_;
  double eta = done > 0 ? elapsed / done * (total_ - done) : 0;
  if (tty_) {
    int width = 30;
    int filled = total_ > 0 ? static_cast<int>(width * done / total_) : width;
    std::fprintf(stderr, "\r%s [%.*s%*s] %ld/%ld  %.0fs elapsed, ETA %.0fs ", label_.c_str(),
                 filled, "##############################", width - filled, "", done, total_,
                 elapsed, eta);
    std::fflush(stderr);
  } else {
    // Plain lines, about every 10% so logs stay short.
    long step = total_ >= 10 ? total_ / 10 : 1;
    if (done == total_ || done / step != last_printed_ / step) {
      std::fprintf(stderr, "%s: %ld/%ld (%.0fs elapsed, ETA %.0fs)\n", label_.c_str(), done,
                   total_, elapsed, eta);
    }
  }
  last_printed_ = done;
}

void Progress::finish() {
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace socnav::cli
