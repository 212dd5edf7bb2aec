#pragma once
/// @file engine_settings.hpp
/// @brief The engine settings of a workbench session: which engine and its configs.

#include <pare/engines/fpfh_ransac.hpp>
#include <pare/engines/icp.hpp>
#include <pare/registration/engine.hpp>

#include <memory>
#include <string>

namespace pare::ui {

/// @brief One Config for the settings dialog and the workspace file; defaults are the engines'.
struct EngineSettings {
  std::string engine = "fpfh";  ///< engine of Registration > Run ("fpfh" or "icp")
  FpfhRansacConfig fpfh;
  IcpConfig icp;
};

/// @brief An engine configured from @p settings: "fpfh" and "icp" use their config from
///        @p settings, other names go to makeClassicalEngine().
/// @throws pare::InvalidInput for an unknown name or an invalid config.
[[nodiscard]] std::unique_ptr<Engine> makeEngine(const std::string& name,
                                                 const EngineSettings& settings);

}  // namespace pare::ui
