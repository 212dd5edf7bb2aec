#pragma once
/// @file data_check.hpp
/// @brief The Data panel's content: what was loaded (points, extent, spacing), how each engine
///        will see it, warnings (units, voxel fit) and PARE-Net's predicted memory.
/// @note Plain C++ (no Qt).

#include <pare/point_cloud.hpp>
#include <pare/registration/input_check.hpp>
#include <pare/widgets/engine_settings.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace pare::ui {

struct CloudCheck {
  std::string role;  ///< "source" or "target"
  CloudStats stats;
  PyramidCounts parenet;       ///< at the PARE-Net config's voxels
  std::size_t fpfhPoints = 0;  ///< points FPFH keeps at its voxel (DataCheck::fpfhVoxel)
};

struct DataCheck {
  std::vector<CloudCheck> clouds;  ///< the clouds loaded so far
  std::string parenetConfig;       ///< the config the PARE-Net figures are for
  double fpfhVoxel = 0.0;          ///< [m] FPFH's voxel for these clouds (adapted if enabled)
  std::optional<double> parenetPeakMemoryBytes;  ///< with both clouds
  double physicalMemoryBytes = 0.0;              ///< of this machine (0 when unknown)
  std::vector<std::string> warnings;             ///< one sentence each
  /// True when the predicted PARE-Net peak exceeds 90 % of the physical memory.
  [[nodiscard]] bool parenetWouldExhaustMemory() const noexcept;
};

/// @brief Stats already computed for the clouds (the k-d tree spacing is the slow part of a
///        check); null = compute them.
struct KnownStats {
  const CloudStats* source = nullptr;
  const CloudStats* target = nullptr;
};

/// @brief Checks the loaded clouds (either may be null) under @p settings.
/// @throws pare::InvalidInput when a cloud cannot be voxelised (e.g. a grid too fine).
[[nodiscard]] DataCheck checkData(const PointCloud* source, const PointCloud* target,
                                  const EngineSettings& settings, const KnownStats& known = {});

/// @brief The config PARE-Net runs with under @p settings: the model file's own when one is
///        given and readable, else the named config.
[[nodiscard]] ParenetConfig effectiveParenetConfig(const EngineSettings& settings);

}  // namespace pare::ui
