#pragma once
/// @file pairs_file.hpp
/// @brief Pairs files: `SRC TGT [LABEL ...] T00 ... T33` per line, `#` comments, paths relative to
///        the file, the last 16 numbers are T_tgt_src row-major (p_tgt = T * p_src).
///
/// Fields are separated by spaces/tabs; a field holding spaces or `#` is written `"..."`; a `#` at
/// the start of a field starts a comment. Labels with a meaning:
/// - a number in [0, 1] directly after a non-numeric first label is the overlap
///   (`3DMatch 0.786` → labels {"3DMatch"}, overlap 0.786);
/// - `overlap=<v>` sets the overlap (written when it cannot go after a benchmark label);
/// - `scene=<name>` sets the scene.
/// These are taken out of `labels`. A quoted field is always text (never a number, an overlap or a
/// `key=` label); the writer quotes labels that would read otherwise, so read → write → read gives
/// back the same entries.
/// Fragment ids come from `cloud_bin_<n>` file stems.

#include <Eigen/Geometry>

#include <filesystem>
#include <string>
#include <vector>

namespace pare::io {

struct PairEntry {
  std::filesystem::path source;     ///< resolved against the pairs file's folder
  std::filesystem::path target;     ///< resolved against the pairs file's folder
  std::vector<std::string> labels;  ///< fields between the paths and the matrix, minus the
                                    ///< overlap number and `scene=`/`overlap=` (see above)
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  bool hasGroundTruth = true;  ///< false when the line had no 16 trailing numbers
  int line = 0;                ///< 1-based line number in the file (0: not from a file)
  std::string scene;           ///< scene name when known (3DMatch folders), else ""
  int sourceId = -1;           ///< fragment ids when known (`cloud_bin_<n>`), else -1
  int targetId = -1;
  double overlap = -1.0;  ///< measured/nominal overlap when known, else -1

  /// @brief "src_stem->tgt_stem" for tables.
  [[nodiscard]] std::string name() const;
};

/// @brief Reads a pairs file. A line with no numeric field after the two paths (`SRC TGT` or
///        `SRC TGT LABEL ...`) is a pair without ground truth. A numeric label that looks like an
///        overlap in [0,1] after a benchmark label is stored in `overlap`.
/// @throws pare::IoError "<file>: line N: <problem>": missing/empty file, one field, fewer than 16
///         matrix values, bad number, non-rigid matrix, unterminated quote.
[[nodiscard]] std::vector<PairEntry> readPairsFile(const std::filesystem::path& file);

/// @brief Writes a pairs file atomically. Paths inside the file's folder (or below it) are written
///        relative to it, others absolute (`/`-separated).
///        Matrix values are written `%.17g` (exact round trip), the overlap in its shortest exact
///        form. Entries without ground truth are written without a matrix.
/// @throws pare::InvalidInput on an empty path or a field containing `"`; pare::IoError on write.
void writePairsFile(const std::filesystem::path& file, const std::vector<PairEntry>& pairs);

/// @brief One table name per pair, all distinct: PairEntry::name(), except where two pairs of the
///        list share it (e.g. `v1/pair_0000_source.ply` and `v2/pair_0000_source.ply`); those get
///        their files' folder names too ("v1/pair_0000_source->v1/pair_0000_target"), and a pair
///        listed twice gets " (line N)" as well (" (#k)", its place in the list, when not read
///        from a file).
[[nodiscard]] std::vector<std::string> pairNames(const std::vector<PairEntry>& pairs);

}  // namespace pare::io
