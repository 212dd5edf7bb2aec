#pragma once
/// @file engine_settings.hpp
/// @brief The engines as the workbench runs them: the one engine catalogue (pare_learned's),
///        with the models of the resources folder and the last model loaded kept in memory.

#include <pare/engines/catalogue.hpp>
#include <pare/learned/engine_catalogue.hpp>
#include <pare/registration/engine.hpp>

#include <filesystem>
#include <memory>
#include <string>

namespace pare::ui {

/// @brief Which engine Registration > Run uses and every engine option set (the catalogue's
///        keys); unset options have the catalogue's defaults, the same as the CLI's.
using pare::EngineSettings;

/// @brief The catalogue the settings dialog, the workspace file and makeEngine() use.
[[nodiscard]] const Catalogue& engineCatalogue();

/// @brief The engine @p name (empty: the settings' engine, else the catalogue's default).
/// @throws pare::InvalidInput for an unknown name or invalid settings, pare::ModelLoadError
///         (naming the file) when the PARE-Net model cannot be loaded, and an InvalidInput
///         saying where it looked when no model exists.
[[nodiscard]] std::unique_ptr<Engine> makeEngine(const std::string& name,
                                                 const EngineSettings& settings);

/// @brief The engine makeEngine(name, settings) builds, by name.
[[nodiscard]] std::string engineName(const std::string& name, const EngineSettings& settings);

/// @brief What a stored batch result of engine @p name was made with: every option of the
///        engine and of those it uses, defaults included (a later version's defaults do not reuse
///        older results), and for an engine that runs the model, the model file's path, size and
///        time of change (another model is another setup).
[[nodiscard]] std::string batchSetupFingerprint(const std::string& name,
                                                const EngineSettings& settings);

/// @brief Loads @p file, or returns the model loaded last when the file is unchanged since.
/// @throws pare::ModelLoadError naming the file.
[[nodiscard]] std::shared_ptr<const ParenetModel> loadCachedParenetModel(
    const std::filesystem::path& file);

/// @brief The model file PARE-Net would load under @p settings (empty for "random" and when
///        no bundled model exists).
[[nodiscard]] std::filesystem::path parenetModelFile(const EngineSettings& settings);

/// @brief The configs the settings make, for the views that predict what an engine will do.
[[nodiscard]] FpfhRansacConfig fpfhConfig(const EngineSettings& settings);
[[nodiscard]] IcpConfig icpConfig(const EngineSettings& settings);

}  // namespace pare::ui
