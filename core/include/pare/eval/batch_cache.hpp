#pragma once
/// @file batch_cache.hpp
/// @brief The results of a set's pairs on disk, one file per pair and engine setup, so a stopped
///        run resumes where it stopped and a reopened set shows its results without running again.
///        Only results are kept, never clouds: the cache of 1 000 pairs costs files, not memory.

#include <pare/engines/catalogue.hpp>
#include <pare/eval/batch.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace pare::eval {

/// @brief A stable text of the engine and every option set ("fpfh|fpfh.voxel_size=0.05|..."):
///        results are reused only under the same setup.
[[nodiscard]] std::string settingsFingerprint(const std::string& engine,
                                              const EngineSettings& settings);

class BatchCache {
public:
  /// @brief The cache folder of a set: "<file>.pare-results" beside a pairs file,
  ///        "<folder>/pare-results" inside a benchmark folder.
  [[nodiscard]] static std::filesystem::path folderFor(const std::filesystem::path& set);

  /// @brief The results of @p engine under @p settings in @p folder (made on the first store).
  BatchCache(std::filesystem::path folder, const std::string& engine,
             const EngineSettings& settings);
  /// @brief The results of the setup @p fingerprint describes (e.g. every option's value and
  ///        the model file's identity: ui::batchSetupFingerprint()).
  BatchCache(std::filesystem::path folder, std::string fingerprint);

  /// @brief The stored run of pair @p index of @p set, when there is one for these files and this
  ///        setup (a file for other clouds or another setup is not used).
  /// @throws IoError naming the file when a stored file is damaged.
  [[nodiscard]] std::optional<PairRun> load(const PairSet& set, std::size_t index) const;
  /// @brief Stores @p run of pair @p index (written whole or not at all). @throws IoError.
  void store(const PairSet& set, std::size_t index, const PairRun& run) const;
  /// @brief Where pair @p index is stored.
  [[nodiscard]] std::filesystem::path fileOf(const PairSet& set, std::size_t index) const;

private:
  std::filesystem::path folder_;
  std::string fingerprint_;
};

}  // namespace pare::eval
