#include "nudge_panel.hpp"

#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include <cmath>

namespace pare::ui::detail {

namespace {

QDoubleSpinBox* makeSpin(double lo, double hi, double value, int decimals, const char* suffix,
                         const char* name) {
  auto* spin = new QDoubleSpinBox;
  spin->setRange(lo, hi);
  spin->setDecimals(decimals);
  spin->setValue(value);
  spin->setSuffix(QLatin1String(suffix));
  spin->setObjectName(QLatin1String(name));
  return spin;
}

}  // namespace

NudgePanel::NudgePanel(MainWindow& window, QWidget* parent)
    : QWidget(parent),
      window_(window),
      step_(makeSpin(0.0001, 1000.0, window.session().viewConfig().inlierRadius, 4, " m",
                     "nudgeStep")),
      angle_(makeSpin(0.01, 180.0, 2.0, 2, " \u00b0", "nudgeAngle")) {
  auto* form = new QFormLayout;
  form->addRow(QStringLiteral("Step"), step_);
  form->addRow(QStringLiteral("Turn"), angle_);
  auto* grid = new QGridLayout;
  grid->addWidget(new QLabel(QStringLiteral("move")), 0, 1, 1, 2, Qt::AlignCenter);
  grid->addWidget(new QLabel(QStringLiteral("turn")), 0, 3, 1, 2, Qt::AlignCenter);
  const char* axes[] = {"X", "Y", "Z"};
  for (int axis = 0; axis < 3; ++axis) {
    grid->addWidget(new QLabel(QLatin1String(axes[axis])), axis + 1, 0);
    for (const int sign : {-1, 1}) {
      for (const bool rotate : {false, true}) {
        auto* button =
            new QPushButton(sign > 0 ? QStringLiteral("+") : QStringLiteral("\u2212"), this);
        button->setObjectName(
            QStringLiteral("nudge%1%2%3")
                .arg(rotate ? QStringLiteral("Turn") : QStringLiteral("Move"))
                .arg(QLatin1String(axes[axis]))
                .arg(sign > 0 ? QStringLiteral("Plus") : QStringLiteral("Minus")));
        button->setToolTip(QStringLiteral("%1 the source %2 %3")
                               .arg(rotate ? QStringLiteral("Turn") : QStringLiteral("Move"))
                               .arg(rotate ? QStringLiteral("about") : QStringLiteral("along"))
                               .arg(QLatin1String(axes[axis])));
        button->setMinimumWidth(32);
        button->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
        grid->addWidget(button, axis + 1, 1 + (rotate ? 2 : 0) + (sign > 0 ? 1 : 0));
        connect(button, &QPushButton::clicked, this,
                [this, axis, sign, rotate] { nudge(axis, sign, rotate); });
      }
    }
  }
  auto* icp = new QPushButton(QStringLiteral("Refine with ICP"), this);
  icp->setObjectName(QStringLiteral("nudgeIcp"));
  connect(icp, &QPushButton::clicked, this,
          [this] { window_.runRegistration(QStringLiteral("icp")); });
  auto* hint = new QLabel(
      QStringLiteral("Move the source close by hand (axes of the target frame; turns about the "
                     "source's centre), then let ICP finish the job."),
      this);
  hint->setWordWrap(true);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(hint);
  layout->addLayout(form);
  layout->addLayout(grid);
  layout->addWidget(icp);
  layout->addStretch(1);
  connect(step_, &QDoubleSpinBox::editingFinished, this, [this] { stepByUser_ = true; });
  Session& session = window.session();
  connect(&session, &Session::viewConfigChanged, this, [this, &session] {
    if (!stepByUser_) step_->setValue(session.viewConfig().inlierRadius);
  });
  connect(&session, &Session::cloudsChanged, this, [this] { stepByUser_ = false; });
}

void NudgePanel::nudge(int axis, int sign, bool rotate) {
  Session& session = window_.session();
  if (!session.hasPair()) {
    return;
  }
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  direction[axis] = sign;
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  if (rotate) {
    // About the source's centre as drawn, so a turn does not swing it away.
    const Bounds box = computeBounds(session.source()->points);
    const Eigen::Vector3d centre =
        session.displayedPose() * ((box.min + box.max) * 0.5f).cast<double>();
    delta.translate(centre);
    delta.rotate(Eigen::AngleAxisd(angle_->value() * M_PI / 180.0, direction));
    delta.translate(-centre);
  } else {
    delta.translate(step_->value() * direction);
  }
  session.nudgeAlignment(delta);
}

}  // namespace pare::ui::detail
