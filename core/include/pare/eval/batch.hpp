#pragma once
/// @file batch.hpp
/// @brief Running an engine over a set of pairs, one pair at a time, as `pare eval` does: the one
///        place the per-pair metrics of a benchmark come from (`pare eval`, the workbench's batch
///        report), so they cannot drift apart.

#include <pare/eval/metrics.hpp>
#include <pare/eval/threedmatch.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/registration/engine.hpp>

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pare::eval {

/// @brief The pairs of a pairs file or benchmark folder (readPairList()) with the benchmark's
///        gt.info by (scene, pair ids), and each pair's display name (io::pairNames()).
struct PairSet {
  std::vector<io::PairEntry> pairs;
  std::vector<std::string> names;
  std::map<std::pair<std::string, PairKey>, InfoMatrix> info;
  int missing = 0;  ///< benchmark pairs skipped because a fragment was not found
};

/// @brief readPairList() of @p path, with the info matrices and names. @throws IoError.
[[nodiscard]] PairSet readPairSet(const std::filesystem::path& path,
                                  const std::filesystem::path& fragmentsRoot = {});

/// @brief The rotation pair @p index of a rotated benchmark run turns its source by
///        (`--rotate-source SEED`: seed SEED + index, parenet-spec.md §7.5).
[[nodiscard]] Eigen::Matrix3d benchmarkRotation(std::uint64_t seed, std::size_t index);

/// @brief Clouds read once per file; notes the reader makes are kept for the caller.
class CloudCache {
public:
  /// @throws IoError naming the file.
  [[nodiscard]] std::shared_ptr<const PointCloud> get(const std::filesystem::path& file);
  /// @brief Notes of the files read since the last call ("... stored against an origin").
  [[nodiscard]] std::vector<std::string> takeNotes();

private:
  std::map<std::filesystem::path, std::shared_ptr<const PointCloud>> clouds_;
  std::vector<std::string> notes_;
};

/// @brief What a caller adds around the engine run: a check of the clouds before it (a memory
///        budget) and the run itself (e.g. naming the file a rejection is about). Empty: none /
///        engine.run().
struct PairRunHooks {
  std::function<void(const Engine&, const PointCloud& source, const PointCloud& target)> check;
  std::function<RegistrationResult(const Engine&, const RegistrationInput&, const io::PairEntry&,
                                   const ProgressFn&)>
      run;
};

/// @brief One pair of a set run and evaluated.
struct PairRun {
  PairMetrics metrics;
  /// The result, for the pair's own (unrotated) source; empty when the pair did not run.
  std::optional<RegistrationResult> result;
};

/// @brief Runs @p engine on pair @p index of @p set and evaluates it against its ground truth
///        (gt.info RMSE for benchmark pairs, explicit RMSE otherwise; describeResult() without
///        ground truth). With @p rotation the source is turned first and the result turned back,
///        so every metric uses the pair's own frame. An error of this pair (a file that cannot be
///        read, a cloud the engine rejects) is a result too: metrics.ran false, status the error.
[[nodiscard]] PairRun runSetPair(const Engine& engine, const PairSet& set, std::size_t index,
                                 CloudCache& clouds, const MetricsConfig& config,
                                 const ProgressFn& progress,
                                 const std::optional<Eigen::Matrix3d>& rotation = std::nullopt,
                                 const PairRunHooks& hooks = {});

}  // namespace pare::eval
