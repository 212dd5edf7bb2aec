#pragma once
/// @file resources.hpp
/// @brief Locating the run-time resources (sample pair, model weights).

#include <filesystem>
#include <string>

namespace pare {

/// @brief The resources folder: `$PARE_RESOURCES` when set, else
///        `<dir of the running executable>/../share/pare-workbench/resources` when it exists
///        (installed), else @p sourceFallback when it exists (a build tree). Empty path if none.
[[nodiscard]] std::filesystem::path findResourcesDir(
    const std::filesystem::path& sourceFallback = {});

/// @brief `<resources>/models/parenet-<configName>.pt`, or an empty path when absent.
[[nodiscard]] std::filesystem::path defaultModelFile(
    const std::string& configName, const std::filesystem::path& sourceFallback = {});

/// @brief The bundled indoor model used when no configuration is named: parenet-3dmatch.pt (the
///        paper's configuration), else parenet-3dmatch-5cm.pt; empty when neither is bundled.
///        The model file records its configuration, so the caller needs no config name.
[[nodiscard]] std::filesystem::path defaultIndoorModelFile(
    const std::filesystem::path& sourceFallback = {});

/// @brief Whether a bundled indoor model makes the auto engine (PARE-Net and FPFH, their candidates
///        judged together) what `pare` and the workbench use when no engine is named. True since
///        auto with the bundled 5 cm model registers at least as many of the real validation pairs
///        as FPFH over the rotations tried (README); with false they would run FPFH.
///        `--engine parenet` finds a bundled model without `--weights` either way, and --weights
///        or --config select auto either way.
inline constexpr bool kBundledModelIsDefault = true;

}  // namespace pare
