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
    // Tensors are freed and reallocated every layer; serve those up to glibc's largest mmap
    // threshold (32 MiB) from the heap and keep freed memory there, instead of a fresh mmap (and
    // its page faults) each time. Larger tensors still come from mmap.
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  });
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int n = numThreads > 0 ? std::min(numThreads, cores) : cores;
  if (torch::get_num_threads() != n) torch::set_num_threads(n);
}

}  // namespace pare
