#pragma once
/// @file engine_settings.hpp
/// @brief The engine settings of a workbench session: which engine and its configs.

#include <pare/engines/fpfh_ransac.hpp>
#include <pare/engines/icp.hpp>
#include <pare/learned/parenet.hpp>
#include <pare/registration/engine.hpp>

#include <filesystem>
#include <memory>
#include <string>

namespace pare::ui {

/// @brief Which PARE-Net model runs, and the engine settings around it.
struct ParenetSettings {
  /// Model file; empty = the bundled `resources/models/parenet-<config>.pt` (for an indoor
  /// config, the other indoor model when only that one is bundled); "random" = untrained
  /// seeded weights of @ref config (speed tests only).
  std::string weights;
  /// Config of the bundled model and of random weights; a model file brings its own.
  std::string config = ParenetConfig{}.name;
  ParenetEngineConfig engine;
};

/// @brief The engines' defaults as the workbench uses them: voxel sizes adapt to the clouds'
///        scale (FpfhRansacConfig::adaptVoxel), as in the CLI without --voxel.
[[nodiscard]] FpfhRansacConfig defaultWorkbenchFpfh();
[[nodiscard]] IcpConfig defaultWorkbenchIcp();

/// @brief One Config for the settings dialog and the workspace file; defaults are the engines'
///        (with adaptive voxels, above).
struct EngineSettings {
  std::string engine = "fpfh";  ///< engine of Registration > Run ("parenet", "fpfh" or "icp")
  FpfhRansacConfig fpfh = defaultWorkbenchFpfh();
  IcpConfig icp = defaultWorkbenchIcp();
  ParenetSettings parenet;
};

/// @brief The engines makeEngine() knows, in menu order.
[[nodiscard]] const std::vector<std::string>& engineNames();

/// @brief An engine configured from @p settings.
/// @throws pare::InvalidInput for an unknown name or an invalid config, pare::ModelLoadError
///         (naming the file) when the PARE-Net model cannot be loaded, and an InvalidInput
///         saying where it was looked for when no bundled model exists.
[[nodiscard]] std::unique_ptr<Engine> makeEngine(const std::string& name,
                                                 const EngineSettings& settings);

/// @brief Loads @p file, or returns the model loaded last when the file is unchanged since.
/// @throws pare::ModelLoadError naming the file.
[[nodiscard]] std::shared_ptr<const ParenetModel> loadCachedParenetModel(
    const std::filesystem::path& file);

/// @brief The model file PARE-Net would load under @p settings (empty for "random" and when
///        no bundled model exists).
[[nodiscard]] std::filesystem::path parenetModelFile(const ParenetSettings& settings);

}  // namespace pare::ui
