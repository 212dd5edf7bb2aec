#pragma once
/// @file engine_factory.hpp
/// @brief Classical engines by name, with their default configs.

#include <pare/registration/engine.hpp>

#include <memory>
#include <string>
#include <vector>

namespace pare {

/// @brief {"fpfh", "icp"}.
[[nodiscard]] std::vector<std::string> classicalEngineNames();
/// @brief A classical engine with its default config.
/// @throws pare::InvalidInput for an unknown name (the message lists the known ones).
[[nodiscard]] std::unique_ptr<Engine> makeClassicalEngine(const std::string& name);

}  // namespace pare
