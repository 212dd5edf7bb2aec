#include "hypothesis_panel.hpp"

#include <pare/eval/metrics.hpp>
#include <pare/widgets/hypothesis_table_model.hpp>
#include <pare/widgets/session.hpp>

#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QPushButton>
#include <QSortFilterProxyModel>
#include <QStringList>
#include <QTableView>
#include <QVBoxLayout>

#include "../length_text.hpp"

namespace pare::ui::detail {

namespace {

constexpr int kPosesInSummary = 3;

QPushButton* makeButton(const QString& text, const char* name, QWidget* parent) {
  auto* button = new QPushButton(text, parent);
  button->setObjectName(QLatin1String(name));
  // Buttons share a narrow dock rather than setting its minimum width.
  button->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  button->setMinimumWidth(56);
  return button;
}

QLabel* makeLabel(const char* name, QWidget* parent) {
  auto* label = new QLabel(parent);
  label->setObjectName(QLatin1String(name));
  label->setWordWrap(true);
  label->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);  // wraps, never widens
  return label;
}

}  // namespace

HypothesisPanel::HypothesisPanel(Session& session, QWidget* parent)
    : QWidget(parent),
      session_(session),
      model_(new HypothesisTableModel(session, this)),
      proxy_(new HypothesisSortProxy(this)),
      confidence_(makeLabel("confidenceLabel", this)),
      warning_(makeLabel("ambiguityWarning", this)),
      poses_(makeLabel("poseSummary", this)),
      table_(new QTableView(this)),
      runnerUp_(makeButton(QStringLiteral("Show runner-up"), "showRunnerUp", this)),
      accept_(makeButton(QStringLiteral("Accept"), "acceptHypothesis", this)),
      clear_(makeButton(QStringLiteral("Clear preview"), "clearPreview", this)),
      toggle_(makeButton(QStringLiteral("A/B"), "toggleChosenPreview", this)) {
  toggle_->setToolTip(QStringLiteral(
      "Flip between the chosen pose and the previewed one (B); Up / Down step through the "
      "hypotheses with the camera held"));
  proxy_->setSourceModel(model_);
  proxy_->setSortRole(HypothesisTableModel::kSortRole);
  table_->setObjectName(QStringLiteral("hypothesisTable"));
  table_->setModel(proxy_);
  table_->setSortingEnabled(true);
  // By support, the chosen pose pinned on top (the proxy keeps it there); a new run keeps the
  // sort the user picked.
  table_->sortByColumn(HypothesisTableModel::Support, Qt::DescendingOrder);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  // The match ids are the least read column: show them last, after the numbers.
  table_->horizontalHeader()->moveSection(HypothesisTableModel::FromMatches,
                                          HypothesisTableModel::ColumnCount - 1);
  warning_->setStyleSheet(QStringLiteral("color: #e0a000; font-weight: bold;"));
  auto* warningRow = new QHBoxLayout;
  warningRow->addWidget(warning_, 1);
  warningRow->addWidget(runnerUp_);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(accept_);
  buttons->addWidget(clear_);
  buttons->addWidget(toggle_);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(confidence_);
  layout->addLayout(warningRow);
  layout->addWidget(poses_);
  layout->addWidget(table_, 1);
  layout->addLayout(buttons);
  connect(&session, &Session::resultChanged, this, &HypothesisPanel::onResultChanged);
  connect(table_->selectionModel(), &QItemSelectionModel::selectionChanged, this,
          &HypothesisPanel::onSelectionChanged);
  connect(accept_, &QPushButton::clicked, this, &HypothesisPanel::acceptSelected);
  connect(clear_, &QPushButton::clicked, this, [this] { selectHypothesis(-1); });
  connect(runnerUp_, &QPushButton::clicked, this, &HypothesisPanel::showRunnerUp);
  connect(toggle_, &QPushButton::clicked, this, [this] { session_.togglePreview(); });
  connect(&session, &Session::previewChanged, this, &HypothesisPanel::onPreviewChanged);
  connect(&session, &Session::alignmentChanged, this, &HypothesisPanel::refreshSummary);
  connect(&session, &Session::groupsChanged, this, &HypothesisPanel::refreshSummary);
  onResultChanged();
}

void HypothesisPanel::selectHypothesis(int index) {
  if (index < 0 || index >= model_->rowCount()) {
    table_->clearSelection();
    session_.setPreviewHypothesis(-1);
    return;
  }
  const QModelIndex row = proxy_->mapFromSource(model_->index(index, 0));
  table_->selectionModel()->select(row,
                                   QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
  table_->scrollTo(row);
}

int HypothesisPanel::selectedHypothesis() const {
  const QModelIndexList rows = table_->selectionModel()->selectedRows();
  return rows.isEmpty() ? -1 : rows.first().data(HypothesisTableModel::kHypothesisRole).toInt();
}

bool HypothesisPanel::acceptSelected() { return session_.acceptHypothesis(selectedHypothesis()); }

bool HypothesisPanel::showRunnerUp() {
  const int h = session_.runnerUpHypothesis();
  if (h < 0) {
    return false;
  }
  selectHypothesis(h);
  return true;
}

void HypothesisPanel::onPreviewChanged() {
  const int preview = session_.previewHypothesis();
  if (preview < 0 && selectedHypothesis() >= 0) {
    syncing_ = true;  // the session ended the preview (accept, undo, A/B): follow it
    table_->clearSelection();
    syncing_ = false;
    accept_->setEnabled(false);
  } else if (preview >= 0 && selectedHypothesis() != preview) {
    syncing_ = true;  // A/B brought a preview back
    selectHypothesis(preview);
    syncing_ = false;
    accept_->setEnabled(true);
  }
}

void HypothesisPanel::onSelectionChanged() {
  if (syncing_) {
    return;
  }
  const int selected = selectedHypothesis();
  session_.setPreviewHypothesis(selected);
  accept_->setEnabled(selected >= 0);
}

void HypothesisPanel::onResultChanged() {
  table_->resizeColumnsToContents();
  accept_->setEnabled(false);
  refreshSummary();
}

void HypothesisPanel::refreshSummary() {
  const eval::Confidence confidence = session_.confidence();
  confidence_->setText(
      QStringLiteral("Confidence: %1")
          .arg(QString::fromStdString(confidence.summary.empty() ? std::string("no result")
                                                                 : confidence.summary)));
  const auto& ambiguity = session_.ambiguity();
  const RegistrationResult* result = session_.result();
  const QString warning = result != nullptr
                              ? QString::fromStdString(eval::ambiguityWarning(*result, ambiguity))
                              : QString();
  warning_->setText(warning);
  warning_->setVisible(!warning.isEmpty());
  const bool haveRunnerUp = session_.runnerUpHypothesis() >= 0;
  runnerUp_->setVisible(haveRunnerUp);
  runnerUp_->setEnabled(haveRunnerUp);
  QStringList parts;
  const auto& groups = session_.poseGroups();
  // Most of a learned engine's hypotheses come from wrong matches, one group each: count the
  // groups with a real share of the support.
  const double best = groups.empty() ? 0.0 : static_cast<double>(groups.front().inlierSum);
  std::size_t strong = 0;
  for (const eval::PoseCluster& g : groups) {
    if (static_cast<double>(g.inlierSum) >= 0.1 * best) ++strong;
  }
  const Eigen::Isometry3d& chosen = session_.alignment();
  for (std::size_t g = 0; g < groups.size() && g < kPosesInSummary; ++g) {
    const Hypothesis& h =
        session_.result()->hypotheses[static_cast<std::size_t>(groups[g].representative)];
    parts << QStringLiteral("G%1: %2 hyp., %3 inliers, %4\u00b0 / %5 from chosen")
                 .arg(g + 1)
                 .arg(groups[g].members.size())
                 .arg(groups[g].inlierSum)
                 .arg(eval::rotationErrorDeg(chosen.rotation(), h.T_target_source.rotation()), 0,
                      'f', 1)
                 .arg(lengthText(eval::translationError(chosen.translation(),
                                                        h.T_target_source.translation())));
  }
  poses_->setText(parts.isEmpty()
                      ? QStringLiteral("No hypotheses")
                      : QStringLiteral("%1 candidate pose%2 with at least 10 % of the best "
                                       "support (%3 groups in all): %4")
                            .arg(strong)
                            .arg(strong == 1 ? QString() : QStringLiteral("s"))
                            .arg(groups.size())
                            .arg(parts.join(QStringLiteral(" \u00b7 "))));
}

}  // namespace pare::ui::detail
