#pragma once
/// @file exports.hpp
/// @brief Exporting the aligned pair through the core writers (all of them atomic).

#include <pare/point_cloud.hpp>

#include <QString>

#include <Eigen/Geometry>

#include <filesystem>
#include <string>

namespace pare::ui {

class Session;

/// @brief How a merged PLY colours its points.
enum class MergeColors {
  Display,  ///< source orange, target blue (the view's cloud colours)
  Own,      ///< each cloud's own RGB; a cloud without RGB gets its display colour
};

/// @brief One 3DMatch .log record: "id0 id1 numFragments" then the 4 rows of T (p_id0 = T p_id1,
///        so id0 is the target fragment and id1 the source).
struct LogEntryConfig {
  int id0 = 0;           ///< target fragment id
  int id1 = 1;           ///< source fragment id
  int numFragments = 2;  ///< fragments in the scene
};

/// @brief Ids from file names ending in a number ("cloud_bin_6.ply" -> 6); defaults otherwise.
///        numFragments = max(id0, id1) + 1.
[[nodiscard]] LogEntryConfig guessLogEntry(const QString& sourcePath, const QString& targetPath);

/// @brief "id0\tid1\tn\n" then formatTransform(T) (full precision) with tabs between numbers.
[[nodiscard]] std::string formatLogEntry(const LogEntryConfig& config, const Eigen::Isometry3d& T);

/// @brief The source mapped by @p T_target_source, as binary PLY (normals rotated).
/// @throws pare::IoError when the file cannot be written (nothing is left behind).
void writeAlignedSource(const std::filesystem::path& file, const PointCloud& source,
                        const Eigen::Isometry3d& T_target_source);

/// @brief Source (mapped by @p T_target_source) then target in one cloud, with colours; normals
///        and intensity are kept when both clouds have them.
[[nodiscard]] PointCloud mergedCloud(const PointCloud& source, const PointCloud& target,
                                     const Eigen::Isometry3d& T_target_source, MergeColors colors);

/// @brief writePly(file, mergedCloud(...)). @throws pare::IoError.
void writeMergedPly(const std::filesystem::path& file, const PointCloud& source,
                    const PointCloud& target, const Eigen::Isometry3d& T_target_source,
                    MergeColors colors);

/// @brief formatLogEntry() written atomically. @throws pare::IoError.
void writeLogEntry(const std::filesystem::path& file, const LogEntryConfig& config,
                   const Eigen::Isometry3d& T_target_source);

/// @brief What File > Export writes.
enum class ExportKind {
  AlignedSourcePly,        ///< writeAlignedSource()
  MergedPlyDisplayColors,  ///< writeMergedPly(..., MergeColors::Display)
  MergedPlyOwnColors,      ///< writeMergedPly(..., MergeColors::Own)
  TransformText,           ///< io::writeTransformText (4×4, %.17g)
  TransformJson,           ///< io::writeTransformJson
  ResultJson,              ///< io::writeResultJson of the engine result (with hypotheses, and
                           ///< errors when ground truth is loaded)
  LogEntry,                ///< writeLogEntry()
};

/// @brief What a file of @p kind is called in a file dialog ("PLY") and its extension (".ply").
struct ExportFormat {
  QString label;
  QString extension;
};
[[nodiscard]] ExportFormat exportFormat(ExportKind kind);
/// @brief The extension @p kind is written with (".ply", ".txt", ".json", ".log").
[[nodiscard]] QString exportExtension(ExportKind kind);
/// @brief The file name the export dialog suggests: from the clouds' names, e.g.
///        "cloud_bin_6_aligned.ply", "cloud_bin_6_to_cloud_bin_0_T.txt", "..._result.json".
[[nodiscard]] QString suggestedExportName(ExportKind kind, const QString& sourcePath,
                                          const QString& targetPath);
/// @brief @p path with the extension of @p kind appended when it has another one (or none).
[[nodiscard]] QString withExportExtension(const QString& path, ExportKind kind);

/// @brief Writes @p kind for the session's current alignment (not the preview).
/// @throws pare::InvalidInput when the session lacks what @p kind needs (a cloud, a result);
///         pare::IoError when the file cannot be written (nothing is left behind).
void exportSession(const Session& session, ExportKind kind, const std::filesystem::path& file,
                   const LogEntryConfig& logEntry = {});

/// @brief Puts io::formatTransform(T) on the clipboard (needs a QGuiApplication).
void copyMatrixToClipboard(const Eigen::Isometry3d& T_target_source);

}  // namespace pare::ui
