#pragma once
// Engine selection and engine settings for the verbs that run engines: the engine catalogue's
// options as command-line flags.

#include <pare/engines/catalogue.hpp>
#include <pare/registration/engine.hpp>

#include <memory>
#include <string>

#include "args.hpp"

namespace pare::cli {

/// The engines this pare knows (PARE-Net and auto only in a LibTorch build).
[[nodiscard]] const Catalogue& engineCatalogue();
/// --engine and every catalogue option's flag, added to a verb's ArgSpec.
void addEngineOptions(ArgSpec& spec);
/// Help text for those options.
[[nodiscard]] std::string engineOptionsHelp();
/// The options given on the command line (only those: the rest keep their defaults).
/// @throws UsageError for an unknown engine or a malformed or out-of-range value, naming the flag.
[[nodiscard]] EngineSettings engineSettings(const Args& args);
/// The engine --engine names, else the catalogue's default for the options given.
[[nodiscard]] std::string engineName(const Args& args);
/// Builds that engine. @throws UsageError for unknown names or invalid settings.
[[nodiscard]] std::unique_ptr<Engine> makeEngine(const Args& args);
/// The engine makeEngine builds, as a report names it: "fpfh", "parenet (model FILE)".
[[nodiscard]] std::string engineLabel(const Args& args);

}  // namespace pare::cli
