#include "status_panel.hpp"

#include <QFrame>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QStatusBar>

namespace pare::ui::detail {

StatusPanel::StatusPanel(QStatusBar& bar)
    : QObject(&bar),
      counts_(new QLabel(&bar)),
      result_(new QLabel(&bar)),
      progress_(new QProgressBar(&bar)),
      cancel_(new QPushButton(QStringLiteral("Cancel"), &bar)) {
  counts_->setObjectName(QStringLiteral("pointCounts"));
  result_->setObjectName(QStringLiteral("registrationResult"));
  progress_->setObjectName(QStringLiteral("registrationProgress"));
  cancel_->setObjectName(QStringLiteral("cancelRegistration"));
  progress_->setRange(0, 100);
  progress_->setMinimumWidth(220);
  progress_->setMaximumWidth(320);
  progress_->setTextVisible(true);
  auto* separator = new QFrame(&bar);
  separator->setFrameShape(QFrame::VLine);
  separator->setFrameShadow(QFrame::Sunken);
  bar.addWidget(counts_);
  bar.addWidget(separator);
  bar.addWidget(result_, 1);
  bar.addPermanentWidget(progress_);
  bar.addPermanentWidget(cancel_);
  hideProgress();
  connect(cancel_, &QPushButton::clicked, this, &StatusPanel::cancelClicked);
}

void StatusPanel::setCounts(const QString& text) { counts_->setText(text); }

void StatusPanel::setResult(const QString& text) { result_->setText(text); }

QString StatusPanel::resultText() const { return result_->text(); }

void StatusPanel::showProgress(const QString& engineName) {
  engineName_ = engineName;
  cancelling_ = false;
  progress_->setValue(0);
  progress_->setFormat(QStringLiteral("starting %1").arg(engineName_));
  progress_->show();
  cancel_->setEnabled(true);
  cancel_->show();
}

void StatusPanel::setProgress(int percent, const QString& stage) {
  if (cancelling_) return;
  progress_->setValue(percent);
  // The engine name is already in the result label ("running fpfh..."): stage and percent only.
  progress_->setFormat(QStringLiteral("%1 %p%").arg(stage));
}

void StatusPanel::showCancelling() {
  if (!progress_->isVisible()) return;
  cancelling_ = true;
  progress_->setFormat(QStringLiteral("cancelling\u2026"));
  cancel_->setEnabled(false);
}

void StatusPanel::hideProgress() {
  progress_->hide();
  cancel_->hide();
}

}  // namespace pare::ui::detail
