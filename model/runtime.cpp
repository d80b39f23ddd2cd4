#include "model/runtime.h"

#include <ATen/Parallel.h>
#include <malloc.h>

namespace socnav::model {

void configure_cpu_runtime(int threads) {
  static const bool tuned = [] {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);  // also disables glibc's dynamic adjustment
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    return true;
  }();
  (void)tuned;
  if (threads > 0 && at::get_num_threads() != threads) at::set_num_threads(threads);
}

}  // namespace socnav::model
