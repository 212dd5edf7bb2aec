#include "data_panel.hpp"

#include <pare/widgets/session.hpp>

#include <QLabel>
#include <QLocale>
#include <QStringList>
#include <QVBoxLayout>

#include <exception>

#include "../length_text.hpp"

namespace pare::ui::detail {

namespace {

QString count(std::size_t n) { return QLocale(QLocale::English).toString(qulonglong(n)); }

QString metres(double v) { return lengthText(v); }

QString cloudText(const CloudCheck& c, const QString& config, double fpfhVoxel) {
  const auto& e = c.stats.extent;
  return QStringLiteral(
             "<b>%1</b>: %2 points, extent %3 \u00d7 %4 \u00d7 %5 m, spacing %6<br>"
             "&nbsp;&nbsp;PARE-Net (%7): %8 points at %9, \u2248%10 superpoints at %11"
             "<br>&nbsp;&nbsp;FPFH: %12 points at %13")
      .arg(QString::fromStdString(c.role), count(c.stats.points))
      .arg(e.x(), 0, 'f', 2)
      .arg(e.y(), 0, 'f', 2)
      .arg(e.z(), 0, 'f', 2)
      .arg(metres(c.stats.medianSpacing), config, count(c.parenet.inputPoints),
           metres(c.parenet.inputVoxel), count(c.parenet.superpoints),
           metres(c.parenet.superpointVoxel), count(c.fpfhPoints), metres(fpfhVoxel));
}

}  // namespace

DataPanel::DataPanel(Session& session, QWidget* parent)
    : QWidget(parent), session_(session), summary_(new QLabel(this)), warnings_(new QLabel(this)) {
  summary_->setObjectName(QStringLiteral("dataSummary"));
  warnings_->setObjectName(QStringLiteral("dataWarnings"));
  for (QLabel* label : {summary_, warnings_}) {
    label->setWordWrap(true);
    label->setTextInteractionFlags(Qt::TextSelectableByMouse);
    label->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  }
  warnings_->setStyleSheet(QStringLiteral("color: #e0a000;"));
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(summary_);
  layout->addWidget(warnings_);
  layout->addStretch(1);
  connect(&session, &Session::cloudsChanged, this, &DataPanel::refresh);
  connect(&session, &Session::engineSettingsChanged, this, &DataPanel::refresh);
  refresh();
}

void DataPanel::refresh() {
  QStringList warnings;
  try {
    const std::shared_ptr<const PointCloud> clouds[2] = {session_.source(), session_.target()};
    for (int i = 0; i < 2; ++i) {
      if (clouds[i] && clouds[i] != statsCloud_[i]) {
        stats_[i] = cloudStats(*clouds[i]);
        statsCloud_[i] = clouds[i];
      }
    }
    KnownStats known;
    known.source = clouds[0] ? &stats_[0] : nullptr;
    known.target = clouds[1] ? &stats_[1] : nullptr;
    check_ = checkData(clouds[0].get(), clouds[1].get(), session_.engineSettings(), known);
    for (const std::string& w : check_.warnings) {
      warnings << QString::fromStdString(w);
    }
  } catch (const std::exception& error) {
    check_ = DataCheck{};
    warnings << QStringLiteral("cannot check the data: %1").arg(QString::fromUtf8(error.what()));
  }
  QStringList parts;
  for (const CloudCheck& c : check_.clouds) {
    parts << cloudText(c, QString::fromStdString(check_.parenetConfig), check_.fpfhVoxel);
  }
  if (check_.parenetPeakMemoryBytes) {
    parts << QStringLiteral("PARE-Net predicted peak memory: <b>%1 GiB</b> of %2 GiB")
                 .arg(*check_.parenetPeakMemoryBytes / (1024.0 * 1024.0 * 1024.0), 0, 'f', 2)
                 .arg(check_.physicalMemoryBytes / (1024.0 * 1024.0 * 1024.0), 0, 'f', 1);
  }
  summary_->setText(parts.isEmpty() ? QStringLiteral("No cloud loaded.")
                                    : parts.join(QStringLiteral("<br><br>")));
  warnings_->setText(warnings.isEmpty()
                         ? QString()
                         : QStringLiteral("\u26a0 ") + warnings.join(QStringLiteral("\n\u26a0 ")));
  Q_EMIT checked(warnings);
}

}  // namespace pare::ui::detail
