#include "metrics_panel.hpp"

#include <pare/widgets/model/alignment_metrics.hpp>
#include <pare/widgets/session.hpp>

#include <QFormLayout>
#include <QLabel>
#include <QStringList>

#include <optional>

#include "../length_text.hpp"

namespace pare::ui::detail {

namespace {

const QString kNoGroundTruth = QStringLiteral("\u2014 (no ground truth)");

QString degrees(const std::optional<double>& value) {
  return value ? QStringLiteral("%1\u00b0").arg(*value, 0, 'f', *value < 0.1 ? 4 : 3)
               : kNoGroundTruth;
}

QString length(const std::optional<double>& value) {
  return value ? lengthText(*value) : kNoGroundTruth;
}

/// The pose shown is the result's own when it is this close (a rounding away).
constexpr double kSamePoseDeg = 0.05;
constexpr double kSamePoseMetres = 1e-4;

QString timingsText(const AlignmentMetrics& m) {
  if (m.timings.empty()) {
    return QStringLiteral("\u2014");
  }
  QStringList lines;
  for (const StageTiming& t : m.timings) {
    lines
        << QStringLiteral("%1 %2 s").arg(QString::fromStdString(t.stage)).arg(t.seconds, 0, 'f', 3);
  }
  lines << QStringLiteral("total %1 s").arg(m.totalSeconds, 0, 'f', 3);
  return lines.join(QLatin1Char('\n'));
}

}  // namespace

MetricsPanel::MetricsPanel(Session& session, QWidget* parent) : QWidget(parent), session_(session) {
  setLayout(new QFormLayout);
  pose_ = addRow(QStringLiteral("Showing"), "pose");
  re_ = addRow(QStringLiteral("RE"), "re");
  te_ = addRow(QStringLiteral("TE"), "te");
  rmse_ = addRow(QStringLiteral("RMSE"), "rmse");
  inlierRatio_ = addRow(QStringLiteral("Inlier ratio"), "inlierRatio");
  within_ = addRow(QStringLiteral("Matches within r"), "within");
  within_->setToolTip(QStringLiteral(
      "The workbench's inlier: a recorded point match whose source point, moved by the pose shown, "
      "lands within the inlier radius r of its target point (r: Layers panel). Recomputed whenever "
      "the pose shown changes."));
  inliers_ = addRow(QStringLiteral("Engine inliers"), "inliers");
  inliers_->setToolTip(QStringLiteral(
      "The engine's own count over its own correspondences (FPFH: RANSAC matches within its "
      "distance; ICP: source points within its correspondence distance; PARE-Net: LGR inliers). "
      "It can exceed the recorded matches, which are a sample kept for display."));
  confidence_ = addRow(QStringLiteral("Confidence"), "confidence");
  timings_ = addRow(QStringLiteral("Timings"), "timings");
  for (auto signal :
       {&Session::cloudsChanged, &Session::resultChanged, &Session::alignmentChanged,
        &Session::previewChanged, &Session::groundTruthChanged, &Session::viewConfigChanged}) {
    connect(&session, signal, this, &MetricsPanel::refresh);
  }
  refresh();
}

QLabel* MetricsPanel::addRow(const QString& title, const char* key) {
  auto* label = new QLabel(this);
  label->setObjectName(QStringLiteral("metric_%1").arg(QLatin1String(key)));
  label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  // Long values wrap instead of widening the dock (the 3D view keeps its size after a run).
  label->setWordWrap(true);
  label->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  static_cast<QFormLayout*>(layout())->addRow(title, label);
  return label;
}

QString MetricsPanel::valueText(const QString& key) const {
  const auto* label = findChild<QLabel*>(QStringLiteral("metric_%1").arg(key));
  return label != nullptr ? label->text() : QString();
}

void MetricsPanel::refresh() {
  MetricsInput input;
  input.result = session_.result();
  input.source = session_.source().get();
  input.T_estimate = session_.displayedPose();
  input.T_groundTruth = session_.groundTruth();
  input.inlierRadius = session_.viewConfig().inlierRadius;
  const AlignmentMetrics m = computeAlignmentMetrics(input);
  const int preview = session_.previewHypothesis();
  if (session_.showsPartialResult()) {
    pose_->setText(QStringLiteral("current alignment; running %1 (%2)")
                       .arg(QString::fromStdString(input.result->engine),
                            QString::fromStdString(input.result->message)));
  } else {
    pose_->setText(preview >= 0
                       ? QStringLiteral("preview of hypothesis #%1").arg(preview)
                       : QStringLiteral("current alignment (%1)").arg(session_.state().label));
  }
  re_->setText(degrees(m.re));
  te_->setText(length(m.te));
  rmse_->setText(length(m.rmse));
  if (m.inlierRatio) {
    inlierRatio_->setText(QStringLiteral("%1 % (r = %2)")
                              .arg(100.0 * *m.inlierRatio, 0, 'f', 1)
                              .arg(lengthText(input.inlierRadius)));
  } else {
    inlierRatio_->setText(!input.T_groundTruth
                              ? kNoGroundTruth
                              : QStringLiteral("\u2014 (no point matches recorded)"));
  }
  const QString dash = QStringLiteral("\u2014");
  within_->setText(input.result != nullptr && m.numMatches > 0
                       ? QStringLiteral("%1 of %2 (r = %3)")
                             .arg(static_cast<qulonglong>(m.matchesWithin))
                             .arg(static_cast<qulonglong>(m.numMatches))
                             .arg(lengthText(input.inlierRadius))
                       : dash);
  inliers_->setText(input.result != nullptr ? QStringLiteral("%1 (%2)")
                                                  .arg(static_cast<qulonglong>(m.numInliers))
                                                  .arg(QString::fromStdString(input.result->engine))
                                            : dash);
  // The result's confidence is about the result's pose: for any other pose shown (a hypothesis
  // accepted or previewed, a manual or loaded pose) it says so instead of carrying it over.
  const std::string confidence = session_.confidence().summary;
  const bool samePose =
      m.reFromResult && *m.reFromResult <= kSamePoseDeg && *m.teFromResult <= kSamePoseMetres;
  if (confidence.empty()) {
    confidence_->setText(dash);
  } else if (samePose) {
    confidence_->setText(QString::fromStdString(confidence));
  } else {
    confidence_->setText(
        QStringLiteral("\u2014 for the pose shown (the %1 result's pose, %2\u00b0 and %3 "
                       "away, is %4)")
            .arg(QString::fromStdString(input.result->engine))
            .arg(*m.reFromResult, 0, 'f', 2)
            .arg(lengthText(*m.teFromResult))
            .arg(QString::fromStdString(confidence.substr(0, confidence.find(':')))));
  }
  timings_->setText(timingsText(m));
}

}  // namespace pare::ui::detail
