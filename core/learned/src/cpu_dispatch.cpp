#include "cpu_dispatch.hpp"

namespace pare::learned {

bool cpuHasAvx2() {
#ifdef PARE_SIMD_X86
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
#else
  return false;
#endif
}

}  // namespace pare::learned
