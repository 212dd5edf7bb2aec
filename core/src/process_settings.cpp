#include "process_settings.hpp"

#include <pcl/console/print.h>

#include <mutex>

namespace pare::detail {

void silencePclConsole() {
  static std::once_flag once;
  std::call_once(once, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
}

}  // namespace pare::detail
