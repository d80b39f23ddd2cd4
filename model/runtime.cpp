#include "model/runtime.h"

#include <ATen/Parallel.h>
#include <dlfcn.h>
#include <malloc.h>

namespace socnav::model {

void configure_cpu_runtime(int threads) {
  static const bool tuned = [] {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);  // also disables glibc's dynamic adjustment
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    return true;
  }();
  (void)tuned;
  if (threads <= 0) return;
  if (at::get_num_threads() != threads) at::set_num_threads(threads);
  // OpenBLAS (Debian's libblas.so.3 alternative) keeps its own pool, one thread per core, whose
  // idle workers spin: with the embedded model a decision cost 2x its wall time in CPU. Looked
  // up at run time so another BLAS still links.
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
    set(threads);
}

}  // namespace socnav::model
