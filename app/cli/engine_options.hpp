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
/// The engine --engine names; without it auto when a PARE-Net model is bundled or given with
/// --weights or --config, else fpfh.
[[nodiscard]] std::string engineName(const Args& args);
/// Builds the engine engineName() names from its config defaults and the options given.
/// @throws UsageError for unknown names or invalid settings.
[[nodiscard]] std::unique_ptr<Engine> makeEngine(const Args& args);
/// The engine makeEngine builds, as a report names it: "fpfh", "parenet (model FILE)".
[[nodiscard]] std::string engineLabel(const Args& args);

}  // namespace pare::cli
