#include <pare/error.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/result_json.hpp>
#include <pare/io/transform_io.hpp>
#include <pare/widgets/exports.hpp>
#include <pare/widgets/palette.hpp>
#include <pare/widgets/session.hpp>

#include <QClipboard>
#include <QFileInfo>
#include <QGuiApplication>
#include <QRegularExpression>

#include <algorithm>
#include <ostream>

namespace pare::ui {

namespace {

int trailingNumber(const QString& path, int fallback) {
  static const QRegularExpression kDigits(QStringLiteral("(\\d+)$"));
  const auto match = kDigits.match(QFileInfo(path).completeBaseName());
  bool ok = false;
  const int value = match.hasMatch() ? match.captured(1).toInt(&ok) : fallback;
  return ok ? value : fallback;
}

void appendColors(PointCloud& out, const PointCloud& cloud, MergeColors mode, const Rgb& display) {
  if (mode == MergeColors::Own && cloud.hasColors()) {
    out.colors.insert(out.colors.end(), cloud.colors.begin(), cloud.colors.end());
  } else {
    out.colors.insert(out.colors.end(), cloud.size(), display);
  }
}

template <typename T>
void appendBoth(std::vector<T>& out, const std::vector<T>& a, const std::vector<T>& b) {
  if (a.empty() || b.empty()) {
    return;  // kept only when both clouds have the attribute
  }
  out = a;
  out.insert(out.end(), b.begin(), b.end());
}

}  // namespace

LogEntryConfig guessLogEntry(const QString& sourcePath, const QString& targetPath) {
  LogEntryConfig config;
  config.id0 = trailingNumber(targetPath, 0);
  config.id1 = trailingNumber(sourcePath, config.id0 + 1);
  config.numFragments = std::max(config.id0, config.id1) + 1;
  return config;
}

std::string formatLogEntry(const LogEntryConfig& config, const Eigen::Isometry3d& T) {
  std::string rows = io::formatTransform(T);
  std::replace(rows.begin(), rows.end(), ' ', '\t');
  return std::to_string(config.id0) + "\t" + std::to_string(config.id1) + "\t" +
         std::to_string(config.numFragments) + "\n" + rows;
}

void writeAlignedSource(const std::filesystem::path& file, const PointCloud& source,
                        const Eigen::Isometry3d& T_target_source) {
  io::writePly(file, transformed(source, T_target_source));
}

PointCloud mergedCloud(const PointCloud& source, const PointCloud& target,
                       const Eigen::Isometry3d& T_target_source, MergeColors colors) {
  const PointCloud moved = transformed(source, T_target_source);
  PointCloud out;
  out.points = moved.points;
  out.points.insert(out.points.end(), target.points.begin(), target.points.end());
  appendBoth(out.normals, moved.normals, target.normals);
  appendBoth(out.intensity, moved.intensity, target.intensity);
  out.colors.reserve(out.points.size());
  appendColors(out, moved, colors, palette::kSource);
  appendColors(out, target, colors, palette::kTarget);
  return out;
}

void writeMergedPly(const std::filesystem::path& file, const PointCloud& source,
                    const PointCloud& target, const Eigen::Isometry3d& T_target_source,
                    MergeColors colors) {
  io::writePly(file, mergedCloud(source, target, T_target_source, colors));
}

void writeLogEntry(const std::filesystem::path& file, const LogEntryConfig& config,
                   const Eigen::Isometry3d& T_target_source) {
  const std::string text = formatLogEntry(config, T_target_source);
  io::writeFileAtomically(file, [&text](std::ostream& out) { out << text; });
}

void exportSession(const Session& session, ExportKind kind, const std::filesystem::path& file,
                   const LogEntryConfig& logEntry) {
  const Eigen::Isometry3d& T = session.alignment();
  const bool needsPair = kind == ExportKind::AlignedSourcePly ||
                         kind == ExportKind::MergedPlyDisplayColors ||
                         kind == ExportKind::MergedPlyOwnColors;
  if (needsPair && !session.hasPair()) {
    throw InvalidInput("load a source and a target cloud first");
  }
  switch (kind) {
    case ExportKind::AlignedSourcePly:
      return writeAlignedSource(file, *session.source(), T);
    case ExportKind::MergedPlyDisplayColors:
      return writeMergedPly(file, *session.source(), *session.target(), T, MergeColors::Display);
    case ExportKind::MergedPlyOwnColors:
      return writeMergedPly(file, *session.source(), *session.target(), T, MergeColors::Own);
    case ExportKind::TransformText:
      return io::writeTransformText(file, T);
    case ExportKind::TransformJson:
      return io::writeTransformJson(file, T);
    case ExportKind::ResultJson: {
      if (session.result() == nullptr) {
        throw InvalidInput("run a registration first: there is no result to export");
      }
      io::ResultJsonOptions options;
      options.T_groundTruth = session.groundTruth();
      return io::writeResultJson(file, *session.result(), options);
    }
    case ExportKind::LogEntry:
      return writeLogEntry(file, logEntry, T);
  }
}

void copyMatrixToClipboard(const Eigen::Isometry3d& T_target_source) {
  QGuiApplication::clipboard()->setText(
      QString::fromStdString(io::formatTransform(T_target_source)));
}

ExportFormat exportFormat(ExportKind kind) {
  switch (kind) {
    case ExportKind::TransformText:
      return {QStringLiteral("4x4 text"), QStringLiteral(".txt")};
    case ExportKind::TransformJson:
    case ExportKind::ResultJson:
      return {QStringLiteral("JSON"), QStringLiteral(".json")};
    case ExportKind::LogEntry:
      return {QStringLiteral("3DMatch log"), QStringLiteral(".log")};
    default:
      return {QStringLiteral("PLY"), QStringLiteral(".ply")};
  }
}

QString exportExtension(ExportKind kind) { return exportFormat(kind).extension; }

QString suggestedExportName(ExportKind kind, const QString& sourcePath, const QString& targetPath) {
  const QString source =
      sourcePath.isEmpty() ? QStringLiteral("source") : QFileInfo(sourcePath).completeBaseName();
  const QString target =
      targetPath.isEmpty() ? QStringLiteral("target") : QFileInfo(targetPath).completeBaseName();
  const QString pair = QStringLiteral("%1_to_%2").arg(source, target);
  QString stem;
  switch (kind) {
    case ExportKind::AlignedSourcePly:
      stem = source + QStringLiteral("_aligned");
      break;
    case ExportKind::MergedPlyDisplayColors:
      stem = pair + QStringLiteral("_merged_display");
      break;
    case ExportKind::MergedPlyOwnColors:
      stem = pair + QStringLiteral("_merged");
      break;
    case ExportKind::TransformText:
    case ExportKind::TransformJson:
      stem = pair + QStringLiteral("_T");
      break;
    case ExportKind::ResultJson:
      stem = pair + QStringLiteral("_result");
      break;
    case ExportKind::LogEntry:
      stem = pair;
      break;
  }
  return stem + exportExtension(kind);
}

QString withExportExtension(const QString& path, ExportKind kind) {
  const QString extension = exportExtension(kind);
  return path.endsWith(extension, Qt::CaseInsensitive) ? path : path + extension;
}

}  // namespace pare::ui
