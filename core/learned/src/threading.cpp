// Process-wide compute setup for LibTorch, in one place.
#include <pare/learned/parenet.hpp>

#include <torch/torch.h>

#include <algorithm>
#include <cstdlib>
#include <dlfcn.h>
#include <malloc.h>
#include <mutex>
#include <thread>

namespace pare {

namespace {

/// Torch's own intra-op threads already cover the cores, and torch calls the BLAS from inside
/// them. A threaded BLAS (Debian's libopenblas0-pthread, which the machine setup installs for its
/// kernels) then starts its own pool on top: twice as many threads as cores, busy-waiting on
/// each other. With one BLAS thread the losses also stop depending on the BLAS thread count.
/// Looked up at run time so that any BLAS links; an explicit OPENBLAS_NUM_THREADS is respected.
/// Tensors are freed and reallocated every layer (and every training step). With glibc's
/// defaults each block above the adaptive mmap threshold is a fresh mmap that the kernel zeroes
/// page by page, and the heap top is handed back after every step. Serve blocks up to glibc's
/// largest fixed threshold from the heap and keep freed memory there; larger tensors still come
/// from mmap, and the peak stays what it was. The values are this process's only ones.
void keepFreedTensorMemory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // the largest glibc accepts; it also stops the adaptation
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
#endif
}

void useSingleThreadedBlas() {
  if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr) return;
  using SetThreads = void (*)(int);
  if (void* f = dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) reinterpret_cast<SetThreads>(f)(1);
}

}  // namespace

int configureTorchThreads(int numThreads) {
  static std::once_flag once;
  std::call_once(once, [] {
    keepFreedTensorMemory();
    useSingleThreadedBlas();
  });
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int n = numThreads > 0 ? std::min(numThreads, cores) : cores;
  if (torch::get_num_threads() != n) torch::set_num_threads(n);
  return n;
}

}  // namespace pare
