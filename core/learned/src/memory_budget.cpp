#include <pare/error.hpp>
#include <pare/learned/auto_engine.hpp>
#include <pare/learned/memory_budget.hpp>
#include <pare/learned/parenet.hpp>
#include <pare/system_memory.hpp>

#include <cstdio>

namespace pare {

void checkParenetMemory(const Engine& engine, const PointCloud& source, const PointCloud& target) {
  const ParenetConfig* config = nullptr;
  if (const auto* parenet = dynamic_cast<const ParenetEngine*>(&engine))
    config = &parenet->networkConfig();
  if (const auto* automatic = dynamic_cast<const AutoEngine*>(&engine)) {
    // Where the auto engine runs FPFH alone there is no network to fit in memory.
    const AutoEngineConfig& a = automatic->config();
    if (parenetScaleProblem(automatic->networkConfig(), source, target, a.fewestSuperpoints,
                            a.mostSuperpoints)
            .empty()) {
      config = &automatic->networkConfig();
    }
  }
  if (!config) return;
  const double need = estimateParenetRun(*config, source, target).peakMemoryBytes;
  const double have = availableMemoryBytes();
  if (have > 0.0 && need > 0.9 * have) {
    char text[400];
    std::snprintf(text, sizeof text,
                  "PARE-Net would need about %.1f GiB for these clouds (predicted peak), more than "
                  "the %.1f GiB this process can use: crop or subsample the scans, or use the "
                  "fpfh engine",
                  need / 1073741824.0, have / 1073741824.0);
    throw InvalidInput(text);
  }
}

}  // namespace pare
