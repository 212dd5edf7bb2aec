#include "metrics_panel.hpp"

#include <pare/widgets/model/alignment_metrics.hpp>
#include <pare/widgets/session.hpp>

#include <QFormLayout>
#include <QLabel>
#include <QStringList>

#include <optional>

namespace pare::ui::detail {

namespace {

QString orDash(const std::optional<double>& value, int decimals, const QString& unit) {
  return value ? QStringLiteral("%1%2").arg(*value, 0, 'f', decimals).arg(unit)
               : QStringLiteral("\u2014 (no ground truth)");
}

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
  inliers_ = addRow(QStringLiteral("Engine inliers"), "inliers");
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
  re_->setText(orDash(m.re, 3, QStringLiteral("\u00b0")));
  te_->setText(orDash(m.te, 4, QStringLiteral(" m")));
  rmse_->setText(orDash(m.rmse, 4, QStringLiteral(" m")));
  inlierRatio_->setText(m.inlierRatio ? QStringLiteral("%1 % (r = %2 m)")
                                            .arg(100.0 * *m.inlierRatio, 0, 'f', 1)
                                            .arg(input.inlierRadius, 0, 'f', 3)
                                      : orDash(std::nullopt, 0, {}));
  inliers_->setText(input.result != nullptr ? QStringLiteral("%1 of %2 matches")
                                                  .arg(static_cast<qulonglong>(m.numInliers))
                                                  .arg(static_cast<qulonglong>(m.numMatches))
                                            : QStringLiteral("\u2014"));
  const std::string confidence = session_.confidence().summary;
  confidence_->setText(confidence.empty() ? QStringLiteral("\u2014")
                                          : QString::fromStdString(confidence));
  timings_->setText(timingsText(m));
}

}  // namespace pare::ui::detail
