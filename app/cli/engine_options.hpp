#pragma once
// Engine selection and engine settings shared by the verbs that run engines.

#include "args.hpp"

#include <pare/registration/engine.hpp>

#include <memory>
#include <string>

namespace pare::cli {

/// Options every engine-running verb accepts (added to its ArgSpec).
void addEngineOptions(ArgSpec& spec);
/// Help text for those options.
[[nodiscard]] std::string engineOptionsHelp();
/// Builds the engine named by --engine (default: parenet when a model is bundled or given with
/// --weights, else fpfh) from its config defaults and the options
/// given. @throws UsageError for unknown names or invalid settings.
[[nodiscard]] std::unique_ptr<Engine> makeEngine(const Args& args);
/// When no engine option is given (no --engine, --weights or --config) and the default is
/// PARE-Net with the bundled model, but @p source or @p target is outside that model's scale
/// (fewer than kFewestSuperpoints or more than 1 000 superpoints at its voxel, e.g. a 15 cm
/// object or a 100 m LiDAR sweep): FPFH, which adapts its voxel, and in @p why the reason.
/// Otherwise nullptr: @p engine stands.
[[nodiscard]] std::unique_ptr<Engine> defaultEngineForScale(const Args& args, const Engine& engine,
                                                            const PointCloud& source, const PointCloud& target,
                                                            std::string& why);
/// The engine makeEngine builds, as a report names it: "fpfh", "parenet (model FILE)".
[[nodiscard]] std::string engineLabel(const Args& args);

}  // namespace pare::cli
