#pragma once
// Process-wide CPU settings for running the model fast (torch-free header).
//
// glibc serves allocations above its mmap threshold (128 KiB, adapting up to 32 MiB) with fresh
// mmap()s and returns them with munmap() on free, so every activation tensor of a few hundred
// KiB costs page faults and zeroing: measured here, a 90-token prefill of the embedded model took
// 11 ms instead of 3 ms. configure_cpu_runtime() raises the mmap and trim thresholds so freed
// tensors are reused from the heap (memory freed by the model stays with the process), and sets
// torch's intra-op threads and OpenBLAS's threads to `threads` (OpenBLAS's idle workers spin:
// with 2 of them a decision of the embedded model cost twice its wall time in CPU). Weights
// loaded from safetensors are file mappings and unaffected.
namespace socnav::model {

// threads <= 0 leaves the thread counts alone. Idempotent; call before heavy work.
void configure_cpu_runtime(int threads);

}  // namespace socnav::model
