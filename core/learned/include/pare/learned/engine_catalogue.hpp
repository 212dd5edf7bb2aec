#pragma once
/// @file engine_catalogue.hpp
/// @brief The whole engine catalogue: the classical engines (core) plus PARE-Net and auto, the
///        one model lookup and the default-engine rule. Everything that runs an engine by name
///        (the verbs, the workbench) builds it here.

#include <pare/engines/catalogue.hpp>
#include <pare/learned/parenet.hpp>

#include <filesystem>
#include <functional>
#include <memory>

namespace pare {

/// @brief Where PARE-Net models come from.
struct ModelSource {
  /// The resources folder of a build tree, used when neither $PARE_RESOURCES nor an installed
  /// one exists (findResourcesDir()).
  std::filesystem::path sourceResources;
  /// Loads a model file (the workbench keeps the last one loaded).
  std::function<std::shared_ptr<const ParenetModel>(const std::filesystem::path&)> load =
      loadParenetModel;
};

/// @brief auto, parenet, fpfh, icp. Default engine: auto when a PARE-Net model is given (its
///        weights or config set) or bundled (and kBundledModelIsDefault), else fpfh.
[[nodiscard]] Catalogue engineCatalogue(const ModelSource& models);

/// @brief PARE-Net's engine config from its values (unset: defaults).
[[nodiscard]] ParenetEngineConfig parenetEngineConfig(const OptionValues& parenetValues);

/// @brief The model file PARE-Net loads under @p parenetValues: the weights file when set, else
///        the bundled `parenet-<config>.pt`, else (no config set) either bundled indoor model
///        (a model file brings its config). Empty for "random" weights and when nothing fits.
[[nodiscard]] std::filesystem::path parenetModelFile(const OptionValues& parenetValues,
                                                     const std::filesystem::path& sourceResources);

/// @brief The model PARE-Net (and auto) run: loaded from parenetModelFile(), or untrained
///        weights of the config for "random". When the config is set the model must have it.
/// @throws pare::InvalidInput when no model is found (saying where it looked) or the config
///         differs, pare::ModelLoadError naming the file when it cannot be loaded.
[[nodiscard]] std::shared_ptr<const ParenetModel> parenetModel(const OptionValues& parenetValues,
                                                               const ModelSource& models);

}  // namespace pare
