// Process-wide compute setup for LibTorch, in one place.
#include <pare/learned/parenet.hpp>

#include <torch/torch.h>

#include <malloc.h>

#include <algorithm>
#include <mutex>
#include <thread>

namespace pare {

void configureTorchThreads(int numThreads) {
  static std::once_flag once;
  std::call_once(once, [] {
    // Large tensors are freed and reallocated every layer; keep them in the heap instead of
    // returning them to the kernel (mmap/munmap + page faults per layer cost ~10 % here).
    mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  });
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int n = numThreads > 0 ? std::min(numThreads, cores) : cores;
  if (torch::get_num_threads() != n) torch::set_num_threads(n);
}

}  // namespace pare
