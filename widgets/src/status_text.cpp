#include "status_text.hpp"

#include <pare/eval/metrics.hpp>

#include <QStringList>

#include "length_text.hpp"

namespace pare::ui::detail {

namespace {

const QString kSeparator = QStringLiteral("  \u00b7  ");

QString cloudText(const char* role, std::size_t count, const QString& name) {
  if (name.isEmpty()) {
    return QStringLiteral("%1: none").arg(QLatin1String(role));
  }
  return QStringLiteral("%1: %2 pts (%3)")
      .arg(QLatin1String(role))
      .arg(static_cast<qulonglong>(count))
      .arg(name);
}

}  // namespace

QString pointCountText(std::size_t sourceCount, const QString& sourceName, std::size_t targetCount,
                       const QString& targetName, bool hasGroundTruth) {
  QStringList parts;
  parts << cloudText("source", sourceCount, sourceName)
        << cloudText("target", targetCount, targetName);
  if (hasGroundTruth) {
    parts << QStringLiteral("ground truth loaded");
  }
  return parts.join(kSeparator);
}

QString resultText(const RegistrationResult& result, double wallSeconds,
                   const std::optional<Eigen::Isometry3d>& T_gt) {
  QStringList parts;
  parts << QStringLiteral("%1: %2").arg(QString::fromStdString(result.engine),
                                        QLatin1String(toString(result.status)));
  parts << QStringLiteral("%1 inliers").arg(static_cast<qulonglong>(result.numInliers));
  parts << QStringLiteral("%1 s").arg(wallSeconds, 0, 'f', 2);
  if (T_gt && result.status != RegistrationStatus::Cancelled) {
    const double re = eval::rotationErrorDeg(T_gt->rotation(), result.T_target_source.rotation());
    const double te =
        eval::translationError(T_gt->translation(), result.T_target_source.translation());
    parts << QStringLiteral("RE %1\u00b0 TE %2").arg(re, 0, 'f', 2).arg(lengthText(te));
  }
  if (!result.message.empty()) {
    parts << QString::fromStdString(result.message);
  }
  for (const std::string& note : result.notes) {
    parts << QString::fromStdString(note);
  }
  return parts.join(kSeparator);
}

}  // namespace pare::ui::detail
