#include <pare/system_memory.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <sys/resource.h>

namespace pare {

double availableMemoryBytes() {
  double limit = 0.0;
  if (std::FILE* f = std::fopen("/proc/meminfo", "r")) {
    char key[64];
    double kib = 0.0;
    while (std::fscanf(f, "%63s %lf kB", key, &kib) == 2) {
      if (std::strcmp(key, "MemAvailable:") == 0) {
        limit = kib * 1024.0;
        break;
      }
    }
    std::fclose(f);
  }
  for (const int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    rlimit rl{};
    if (getrlimit(resource, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
      const auto cap = static_cast<double>(rl.rlim_cur);
      limit = limit > 0.0 ? std::min(limit, cap) : cap;
    }
  }
  return limit;
}

}  // namespace pare
