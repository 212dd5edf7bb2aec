#include "hypothesis_panel.hpp"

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

namespace pare::ui::detail {

namespace {

constexpr int kPosesInSummary = 3;

QPushButton* makeButton(const QString& text, const char* name, QWidget* parent) {
  auto* button = new QPushButton(text, parent);
  button->setObjectName(QLatin1String(name));
  return button;
}

QLabel* makeLabel(const char* name, QWidget* parent) {
  auto* label = new QLabel(parent);
  label->setObjectName(QLatin1String(name));
  label->setWordWrap(true);
  return label;
}

}  // namespace

HypothesisPanel::HypothesisPanel(Session& session, QWidget* parent)
    : QWidget(parent),
      session_(session),
      model_(new HypothesisTableModel(session, this)),
      proxy_(new QSortFilterProxyModel(this)),
      confidence_(makeLabel("confidenceLabel", this)),
      warning_(makeLabel("ambiguityWarning", this)),
      poses_(makeLabel("poseSummary", this)),
      table_(new QTableView(this)),
      runnerUp_(makeButton(QStringLiteral("Show runner-up"), "showRunnerUp", this)),
      accept_(makeButton(QStringLiteral("Accept"), "acceptHypothesis", this)),
      clear_(makeButton(QStringLiteral("Clear preview"), "clearPreview", this)) {
  proxy_->setSourceModel(model_);
  proxy_->setSortRole(HypothesisTableModel::kSortRole);
  table_->setObjectName(QStringLiteral("hypothesisTable"));
  table_->setModel(proxy_);
  table_->setSortingEnabled(true);
  table_->sortByColumn(HypothesisTableModel::Id, Qt::AscendingOrder);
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
  buttons->addStretch(1);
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
  connect(&session, &Session::previewChanged, this, &HypothesisPanel::onPreviewChanged);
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
  if (session_.previewHypothesis() < 0 && selectedHypothesis() >= 0) {
    syncing_ = true;  // the session ended the preview (accept, undo): follow it
    table_->clearSelection();
    syncing_ = false;
    accept_->setEnabled(false);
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
  const auto& clusters = session_.poseClusters();
  for (std::size_t c = 0; c < clusters.size() && c < kPosesInSummary; ++c) {
    parts << QStringLiteral("P%1: %2 hyp., %3 inliers")
                 .arg(c + 1)
                 .arg(clusters[c].members.size())
                 .arg(clusters[c].inlierSum);
  }
  if (clusters.size() > kPosesInSummary) {
    parts << QStringLiteral("%1 more").arg(clusters.size() - kPosesInSummary);
  }
  poses_->setText(parts.isEmpty() ? QStringLiteral("No hypotheses")
                                  : QStringLiteral("%1 candidate poses: %2")
                                        .arg(clusters.size())
                                        .arg(parts.join(QStringLiteral(" \u00b7 "))));
}

}  // namespace pare::ui::detail
