#include <pare/error.hpp>
#include <pare/widgets/model/data_check.hpp>

#include <unistd.h>

namespace pare::ui {

namespace {

/// Below this, FPFH + RANSAC has too few points for stable features.
constexpr std::size_t kMinFpfhPoints = 200;

double physicalMemory() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long pageSize = sysconf(_SC_PAGESIZE);
  return pages > 0 && pageSize > 0 ? static_cast<double>(pages) * static_cast<double>(pageSize)
                                   : 0.0;
}

}  // namespace

bool DataCheck::parenetWouldExhaustMemory() const noexcept {
  return parenetPeakMemoryBytes && physicalMemoryBytes > 0.0 &&
         *parenetPeakMemoryBytes > 0.9 * physicalMemoryBytes;
}

ParenetConfig effectiveParenetConfig(const EngineSettings& settings) {
  const std::filesystem::path file = parenetModelFile(settings);
  if (!file.empty()) {
    try {
      return modelConfig(*loadCachedParenetModel(file));
    } catch (const Error&) {
      // Unreadable: the run will report it; predict with the named config meanwhile.
    }
  }
  return parenetConfigByName(optionText(engineCatalogue().value(settings, "parenet", "config")));
}

DataCheck checkData(const PointCloud* source, const PointCloud* target,
                    const EngineSettings& settings, const KnownStats& known) {
  DataCheck check;
  check.physicalMemoryBytes = physicalMemory();
  const ParenetConfig config = effectiveParenetConfig(settings);
  check.parenetConfig = config.name;
  const FpfhRansacConfig fpfh = fpfhConfig(settings);
  check.fpfhVoxel = fpfh.voxelSize;
  if (fpfh.adaptVoxel && source != nullptr && target != nullptr) {
    check.fpfhVoxel = adaptedVoxelSize(*source, *target, fpfh.voxelSize, fpfh.adaptMinPoints,
                                       fpfh.adaptMaxPoints);
  }
  struct Slot {
    const char* role;
    const PointCloud* cloud;
    const CloudStats* stats;
  };
  for (const auto& [role, cloud, stats] :
       {Slot{"source", source, known.source}, Slot{"target", target, known.target}}) {
    if (cloud == nullptr) {
      continue;
    }
    CloudCheck c;
    c.role = role;
    c.stats = stats != nullptr ? *stats : cloudStats(*cloud);
    c.parenet = pyramidCounts(*cloud, config.initVoxelSize, config.voxelRatio, 3);
    c.fpfhPoints = occupiedVoxels(*cloud, check.fpfhVoxel);
    for (std::string& w : inputWarnings(role, c.stats, c.parenet)) {
      check.warnings.push_back(std::move(w));
    }
    if (c.fpfhPoints < kMinFpfhPoints && cloud->size() >= kMinFpfhPoints) {
      check.warnings.push_back(std::string(role) + ": FPFH keeps only " +
                               std::to_string(c.fpfhPoints) + " points at its " +
                               std::to_string(check.fpfhVoxel).substr(0, 5) +
                               " m voxel; lower the voxel in Registration > Engine settings");
    }
    check.clouds.push_back(std::move(c));
  }
  if (source != nullptr && target != nullptr) {
    check.parenetPeakMemoryBytes = estimateParenetRun(config, *source, *target).peakMemoryBytes;
    if (check.parenetWouldExhaustMemory()) {
      check.warnings.push_back("PARE-Net would need about " +
                               std::to_string(static_cast<long long>(*check.parenetPeakMemoryBytes /
                                                                     (1024.0 * 1024.0 * 1024.0))) +
                               " GiB, more than this machine has: crop or subsample the scans");
    }
  }
  return check;
}

}  // namespace pare::ui
