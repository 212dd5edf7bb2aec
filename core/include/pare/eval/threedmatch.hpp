#pragma once
/// @file threedmatch.hpp
/// @brief 3DMatch / 3DLoMatch benchmark files: gt.log, gt.info, gt_overlap.log per scene.

#include <pare/io/pairs_file.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace pare::eval {

/// @brief One gt.log record: "id0 id1 numFragments" then 4 rows. T maps fragment id1 (source)
///        into fragment id0 (target): p_id0 = T * p_id1.
struct GtLogEntry {
  int id0 = 0;
  int id1 = 0;
  int numFragments = 0;
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
};

using InfoMatrix = Eigen::Matrix<double, 6, 6>;
using PairKey = std::pair<int, int>;  ///< (id0, id1)

/// @brief One scene of a 3DMatch-style benchmark.
struct BenchmarkScene {
  std::string name;
  std::filesystem::path folder;
  std::vector<GtLogEntry> gtLog;
  std::map<PairKey, InfoMatrix> gtInfo;  ///< empty when gt.info is absent
  std::map<PairKey, double> gtOverlap;   ///< empty when gt_overlap.log is absent
};

/// @brief gt.log. Records are read as fields separated by spaces, tabs or commas; blank and `#`
///        lines are skipped (true for the three readers).
/// @throws pare::IoError "<file>: line N: <problem>" on a missing/empty file or any malformed
///         record (wrong field count, bad number or id, truncated record, non-rigid matrix).
[[nodiscard]] std::vector<GtLogEntry> readGtLog(const std::filesystem::path& file);
/// @brief gt.info: "id0 id1 n" then 6 rows of 6. @throws pare::IoError also on a duplicate pair.
[[nodiscard]] std::map<PairKey, InfoMatrix> readGtInfo(const std::filesystem::path& file);
/// @brief gt_overlap.log: "id0 id1 overlap" per line (the real files use commas).
/// @throws pare::IoError also on a duplicate pair or an overlap outside [0, 1].
[[nodiscard]] std::map<PairKey, double> readGtOverlap(const std::filesystem::path& file);

/// @brief Loads one scene folder (must contain gt.log; gt.info and gt_overlap.log optional).
///        The scene name is the folder's name.
[[nodiscard]] BenchmarkScene readBenchmarkScene(const std::filesystem::path& folder);

/// @brief Loads every scene of a benchmark root: @p root itself if it holds gt.log, else each
///        sub-folder that holds one (sorted by name).
/// @throws pare::IoError when no gt.log is found.
[[nodiscard]] std::vector<BenchmarkScene> readBenchmark(const std::filesystem::path& root);

/// @brief Finds the fragment file `cloud_bin_<id>.{ply,pcd,npy,bin,xyz}` of a scene: first in
///        the scene folder itself, then in `<fragmentsRoot>/<scene>/` when fragmentsRoot is set.
/// @return empty path when not found.
[[nodiscard]] std::filesystem::path findFragment(const BenchmarkScene& scene, int id,
                                                 const std::filesystem::path& fragmentsRoot = {});

/// @brief Turns scenes into pair entries (scene, ids, overlap filled). Pairs whose fragments
///        cannot be found are skipped and counted in @p missing (when not null; set, not added).
///        For each gt.log record: source = fragment id1, target = fragment id0, T_target_source =
///        the gt.log T, sourceId = id1, targetId = id0, overlap from gt_overlap.log (else -1),
///        labels = {the folder above the scene when its name contains "match" (e.g. "3DMatch",
///        "3DLoMatch"), else the scene name}, line = 0. The 3DMatch registration-recall filter
///        (id1 > id0 + 1) is the caller's to apply (PairMetrics::countsForRecall).
[[nodiscard]] std::vector<io::PairEntry> benchmarkPairs(const std::vector<BenchmarkScene>& scenes,
                                                        const std::filesystem::path& fragmentsRoot,
                                                        int* missing = nullptr);

}  // namespace pare::eval
