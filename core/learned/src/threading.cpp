// Process-wide compute setup for LibTorch, in one place.
#include <pare/learned/parenet.hpp>

#include <torch/torch.h>

#include <dlfcn.h>
#include <malloc.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <thread>

namespace pare {

namespace {

/// Torch's own intra-op threads already cover the cores, and torch calls the BLAS from inside
/// them. A threaded BLAS (Debian's libopenblas0-pthread, which the machine setup installs for its
/// kernels) then starts its own pool on top: 4 threads on 2 cores, busy-waiting on each other.
/// Measured on this machine (25 training steps at 3dmatch-5cm): 43.5 s with the OpenBLAS pool,
/// 21.5 s with one BLAS thread, and the losses no longer depend on the BLAS thread count.
/// Looked up at run time so that any BLAS links; an explicit OPENBLAS_NUM_THREADS is respected.
void useSingleThreadedBlas() {
  if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr) return;
  using SetThreads = void (*)(int);
  if (void* f = dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) reinterpret_cast<SetThreads>(f)(1);
}

}  // namespace

int configureTorchThreads(int numThreads) {
  static std::once_flag once;
  std::call_once(once, [] {
    // Tensors are freed and reallocated every layer; serve those up to glibc's largest mmap
    // threshold (32 MiB) from the heap and keep freed memory there, instead of a fresh mmap (and
    // its page faults) each time. Larger tensors still come from mmap.
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
    useSingleThreadedBlas();
  });
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int n = numThreads > 0 ? std::min(numThreads, cores) : cores;
  if (torch::get_num_threads() != n) torch::set_num_threads(n);
  return n;
}

}  // namespace pare
