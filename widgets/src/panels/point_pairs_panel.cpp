#include "point_pairs_panel.hpp"

#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>

#include <QCheckBox>
#include <QGridLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

namespace pare::ui::detail {

namespace {

QString xyz(const Eigen::Vector3f& p) {
  return QStringLiteral("%1, %2, %3")
      .arg(p.x(), 0, 'f', 3)
      .arg(p.y(), 0, 'f', 3)
      .arg(p.z(), 0, 'f', 3);
}

QPushButton* button(const QString& text, const char* name, QWidget* parent) {
  auto* b = new QPushButton(text, parent);
  b->setObjectName(QLatin1String(name));
  return b;
}

}  // namespace

PointPairsPanel::PointPairsPanel(MainWindow& window, QWidget* parent)
    : QWidget(parent),
      window_(window),
      session_(window.session()),
      view_(window.cloudView()),
      picking_(new QCheckBox(QStringLiteral("Pick point pairs"), this)),
      table_(new QTableWidget(0, 4, this)),
      status_(new QLabel(this)),
      align_(button(QStringLiteral("Align"), "alignFromPairs", this)),
      alignIcp_(button(QStringLiteral("Align + ICP"), "alignFromPairsIcp", this)) {
  picking_->setObjectName(QStringLiteral("pickPairs"));
  table_->setObjectName(QStringLiteral("pairTable"));
  table_->setHorizontalHeaderLabels({QStringLiteral("#"), QStringLiteral("Source [m]"),
                                     QStringLiteral("Target [m]"), QStringLiteral("Residual")});
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setMinimumWidth(0);
  table_->setSizeAdjustPolicy(QAbstractScrollArea::AdjustIgnored);
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  status_->setObjectName(QStringLiteral("pairStatus"));
  status_->setWordWrap(true);
  auto* removeLast = button(QStringLiteral("Remove last"), "removeLastPick", this);
  auto* clear = button(QStringLiteral("Clear"), "clearPicks", this);
  // Two rows of two buttons: the dock stays as narrow as the Layers dock it shares.
  auto* buttons = new QGridLayout;
  buttons->addWidget(removeLast, 0, 0);
  buttons->addWidget(clear, 0, 1);
  buttons->addWidget(align_, 1, 0);
  buttons->addWidget(alignIcp_, 1, 1);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(picking_);
  layout->addWidget(table_, 1);
  layout->addWidget(status_);
  layout->addLayout(buttons);

  connect(picking_, &QCheckBox::toggled, this, &PointPairsPanel::setPicking);
  connect(&view_, &CloudView::clicked, this, &PointPairsPanel::onClicked);
  connect(removeLast, &QPushButton::clicked, this, [this] {
    pairs_.removeLast();
    refresh();
  });
  connect(clear, &QPushButton::clicked, this, [this] {
    pairs_.clear();
    refresh();
  });
  connect(align_, &QPushButton::clicked, this, [this] { align(false); });
  connect(alignIcp_, &QPushButton::clicked, this, [this] { align(true); });
  connect(&session_, &Session::cloudsChanged, this, [this] {
    pairs_.clear();  // picks index the clouds they were made on
    refresh();
  });
  connect(&window_, &MainWindow::busyChanged, this, [this](bool) { refresh(); });
  refresh();
}

void PointPairsPanel::setPicking(bool on) {
  if (picking_->isChecked() != on) {
    picking_->setChecked(on);  // re-enters through toggled
    return;
  }
  if (on && session_.viewConfig().mode == ViewMode::Overlay) {
    ViewConfig config = session_.viewConfig();  // picking is easier with the clouds apart
    config.mode = ViewMode::SideBySide;
    session_.setViewConfig(config);
  }
  view_.setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor);
  refresh();
}

bool PointPairsPanel::isPicking() const { return picking_->isChecked(); }

void PointPairsPanel::onClicked(const QPoint& position) {
  if (!picking_->isChecked()) {
    return;
  }
  if (const auto pick = view_.pick(position)) {
    addPick(*pick);
  } else {
    status_->setText(QStringLiteral("No point under the cursor: click on a drawn point."));
  }
}

void PointPairsPanel::addPick(const PickedPoint& pick) {
  pairs_.add(pick);
  refresh();
}

bool PointPairsPanel::align(bool refine) {
  const PairAlignment a = pairs_.solve();
  if (!a.T_target_source) {
    status_->setText(QString::fromStdString(a.problem));
    return false;
  }
  session_.setManualAlignment(*a.T_target_source,
                              QStringLiteral("manual: %1 point pairs (RMSE %2 m)")
                                  .arg(pairs_.pairs().size())
                                  .arg(a.rmse, 0, 'f', 3));
  if (refine) {
    window_.runRegistration(QStringLiteral("icp"));  // starts from the alignment just pushed
  }
  return true;
}

void PointPairsPanel::refresh() {
  const auto& pairs = pairs_.pairs();
  const PairAlignment a = pairs_.solve();
  table_->setRowCount(static_cast<int>(pairs.size()));
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const int row = static_cast<int>(i);
    table_->setItem(row, 0, new QTableWidgetItem(QString::number(row + 1)));
    table_->setItem(row, 1, new QTableWidgetItem(xyz(pairs[i].source.position)));
    table_->setItem(row, 2, new QTableWidgetItem(xyz(pairs[i].target.position)));
    table_->setItem(row, 3,
                    new QTableWidgetItem(a.T_target_source
                                             ? QStringLiteral("%1 m").arg(a.residuals[i], 0, 'f', 4)
                                             : QStringLiteral("\u2014")));
  }
  QString text;
  if (const auto& p = pairs_.pending()) {
    text = QStringLiteral("Picked %1 point #%2: now click its partner on the %3.")
               .arg(p->cloud == PickedCloud::Source ? QStringLiteral("source")
                                                    : QStringLiteral("target"))
               .arg(p->index)
               .arg(p->cloud == PickedCloud::Source ? QStringLiteral("target")
                                                    : QStringLiteral("source"));
  } else if (a.T_target_source) {
    text = QStringLiteral("%1 pairs, RMSE %2 m: Align applies it.")
               .arg(pairs.size())
               .arg(a.rmse, 0, 'f', 4);
  } else if (picking_->isChecked() || !pairs.empty()) {
    text = QString::fromStdString(a.problem);
  } else {
    text = QStringLiteral(
        "Turn on picking, then click a point on one cloud and its partner on "
        "the other.");
  }
  status_->setText(text);
  const bool can = a.T_target_source.has_value() && !window_.isRegistrationRunning();
  align_->setEnabled(can);
  alignIcp_->setEnabled(can);
  view_.setPickMarkers(pairs, pairs_.pending());
}

}  // namespace pare::ui::detail
