#include "batch_panel.hpp"

#include <pare/widgets/batch_session.hpp>
#include <pare/widgets/main_window.hpp>

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSplitter>
#include <QStandardItemModel>
#include <QTableView>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "batch_plot.hpp"
#include "batch_table_model.hpp"

namespace pare::ui::detail {

namespace {

QString percent(double fraction) {
  return std::isfinite(fraction) ? QStringLiteral("%1 %").arg(100.0 * fraction, 0, 'f', 1)
                                 : QStringLiteral("\u2014");
}

}  // namespace

BatchPanel::BatchPanel(MainWindow& window, QWidget* parent)
    : QWidget(parent),
      window_(window),
      model_(new BatchTableModel(window.batch(), this)),
      proxy_(new BatchFilterProxy(window.batch(), this)),
      summary_(new QLabel(this)),
      progress_(new QLabel(this)),
      filter_(new QComboBox(this)),
      compare_(new QComboBox(this)),
      table_(new QTableView(this)),
      run_(new QPushButton(QStringLiteral("Run"), this)),
      cancel_(new QPushButton(QStringLiteral("Cancel"), this)) {
  summary_->setObjectName(QStringLiteral("batchSummary"));
  summary_->setWordWrap(true);
  progress_->setObjectName(QStringLiteral("batchProgress"));
  filter_->setObjectName(QStringLiteral("batchFilter"));
  filter_->addItems({QStringLiteral("All pairs"), QStringLiteral("Failures"),
                     QStringLiteral("Not high confidence"),
                     QStringLiteral("Low overlap (3DLoMatch)"), QStringLiteral("Not run yet"),
                     QStringLiteral("Engines disagree")});
  filter_->setToolTip(QStringLiteral(
      "Failures and confidence are the first engine's; engines disagree where one registered and "
      "the other did not (or, without ground truth, their poses are 15\u00b0 / 0.3 m apart)"));
  table_->setObjectName(QStringLiteral("batchTable"));
  proxy_->setSourceModel(model_);
  table_->setModel(proxy_);
  table_->setSortingEnabled(true);
  table_->sortByColumn(BatchTableModel::Pair, Qt::AscendingOrder);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->horizontalHeader()->setSectionResizeMode(BatchTableModel::Pair,
                                                   QHeaderView::ResizeToContents);
  table_->setWordWrap(false);
  run_->setObjectName(QStringLiteral("batchRun"));
  run_->setToolTip(QStringLiteral("Run the engine of the settings on every pair without a result"));
  cancel_->setObjectName(QStringLiteral("batchCancel"));
  cancel_->setEnabled(false);
  compare_->setObjectName(QStringLiteral("batchCompare"));
  compare_->setToolTip(QStringLiteral(
      "A second engine run side by side with the first (the same settings): its columns follow "
      "the first engine's, and Engine vs engine plots one against the other"));
  compare_->addItem(QStringLiteral("No second engine"), QString());
  for (const char* name : {"fpfh", "parenet", "auto", "icp"}) {
    compare_->addItem(QStringLiteral("Compare with %1").arg(QLatin1String(name)),
                      QString::fromLatin1(name));
  }
  connect(compare_, &QComboBox::currentIndexChanged, this, [this](int i) {
    window_.batch().setSecondEngine(compare_->itemData(i).toString().toStdString());
  });
  auto* bar = new QHBoxLayout;
  bar->addWidget(filter_);
  bar->addWidget(compare_);
  bar->addWidget(run_);
  bar->addWidget(cancel_);
  bar->addWidget(progress_, 1);
  plot_ = new BatchPlot(window.batch(), this);
  plot_->setObjectName(QStringLiteral("batchPlot"));
  plot_->setMinimumSize(260, 180);
  auto* plotKind = new QComboBox(this);
  plotKind->setObjectName(QStringLiteral("batchPlotKind"));
  plotKind->addItems({QStringLiteral("Registration rate vs overlap"),
                      QStringLiteral("Cumulative RE"), QStringLiteral("Cumulative TE"),
                      QStringLiteral("Confidence vs success"),
                      QStringLiteral("Engine vs engine (RE per pair)")});
  connect(plot_, &BatchPlot::pairClicked, this, [this](int pair, int engine) {
    // Select the pair's row (whatever the sort and filter) and open it.
    for (int row = 0; row < proxy_->rowCount(); ++row) {
      const QModelIndex index = proxy_->index(row, 0);
      if (index.data(BatchTableModel::kPairRole).toInt() == pair) {
        table_->setCurrentIndex(index);
        table_->selectRow(row);
        break;
      }
    }
    window_.openBatchPair(pair, engine);  // a point of the second engine's series: its result
  });
  connect(plotKind, &QComboBox::currentIndexChanged, this,
          [this](int i) { plot_->setKind(static_cast<BatchPlotKind>(i)); });
  auto* plotSide = new QWidget(this);
  auto* plotLayout = new QVBoxLayout(plotSide);
  plotLayout->setContentsMargins(0, 0, 0, 0);
  plotLayout->addWidget(plotKind);
  plotLayout->addWidget(plot_, 1);
  auto* split = new QSplitter(this);
  split->addWidget(table_);
  split->addWidget(plotSide);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 1);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(summary_);
  layout->addLayout(bar);
  layout->addWidget(split, 1);

  BatchSession& batch = window.batch();
  connect(filter_, &QComboBox::currentIndexChanged, this,
          [this](int i) { proxy_->setFilter(static_cast<BatchFilter>(i)); });
  connect(run_, &QPushButton::clicked, this, [this] { window_.runBatch(); });
  connect(cancel_, &QPushButton::clicked, &batch, &BatchSession::cancel);
  connect(table_, &QTableView::activated, this, &BatchPanel::openRow);  // double click, Enter
  connect(&batch, &BatchSession::opened, this, &BatchPanel::refreshSummary);
  connect(&batch, &BatchSession::opened, this, [this] {
    const QSignalBlocker quiet(compare_);  // follow a second engine set elsewhere (--engine A,B)
    const BatchSession& b = window_.batch();
    // The first engine cannot be its own second: its entry is off, and shown as none.
    auto* items = qobject_cast<QStandardItemModel*>(compare_->model());
    for (int i = 1; i < compare_->count() && items != nullptr; ++i) {
      items->item(i)->setEnabled(b.engines().empty() ||
                                 compare_->itemData(i).toString().toStdString() != b.engines()[0]);
    }
    const int second =
        b.engines().size() > 1 ? compare_->findData(QString::fromStdString(b.secondEngine())) : 0;
    compare_->setCurrentIndex(std::max(0, second));
  });
  connect(&batch, &BatchSession::pairDone, this, &BatchPanel::refreshSummary);
  connect(&batch, &BatchSession::progressed, this, [this](int done, int total, double eta) {
    // With two engines each pair is two runs.
    const QString unit =
        window_.batch().engines().size() > 1 ? QStringLiteral("runs") : QStringLiteral("pairs");
    progress_->setText(eta >= 0.0 ? QStringLiteral("%1 of %2 %3, about %4 s left")
                                        .arg(done)
                                        .arg(total)
                                        .arg(unit)
                                        .arg(eta, 0, 'f', 0)
                                  : QStringLiteral("%1 of %2 %3").arg(done).arg(total).arg(unit));
    run_->setEnabled(false);
    cancel_->setEnabled(true);
  });
  connect(&batch, &BatchSession::finished, this, [this](bool cancelled) {
    progress_->setText(cancelled ? QStringLiteral("cancelled; Run goes on from here")
                                 : QStringLiteral("done"));
    run_->setEnabled(true);
    cancel_->setEnabled(false);
  });
  refreshSummary();
}

void BatchPanel::refreshSummary() {
  BatchSession& batch = window_.batch();
  if (!batch.isOpen()) {
    summary_->setText(QStringLiteral("No set open: File \u2192 Open benchmark\u2026"));
    return;
  }
  QString text = QStringLiteral("<b>%1</b> \u00b7 %2 pairs")
                     .arg(batch.path().toHtmlEscaped())
                     .arg(batch.size());
  for (std::size_t e = 0; e < batch.engines().size(); ++e) {
    std::size_t have = 0;
    for (std::size_t i = 0; i < batch.size(); ++i) have += batch.metrics(i, e) ? 1 : 0;
    const eval::MetricsSummary s = batch.summary(e);
    text += QStringLiteral("<br><b>%1</b>: %2 of %3 have results")
                .arg(QString::fromStdString(batch.engines()[e]))
                .arg(have)
                .arg(batch.size());
    if (s.numPairs > 0) {
      text += QStringLiteral(
                  " \u00b7 TR %1 (%2/%3) \u00b7 RR %4 \u00b7 IR %5 \u00b7 FMR %6 \u00b7 median "
                  "RE %7\u00b0, TE %8 m, %9 s")
                  .arg(percent(s.trPair))
                  .arg(s.numTransformOk)
                  .arg(s.numPairs)
                  .arg(percent(s.rrPair), percent(s.irPair), percent(s.fmrPair))
                  .arg(s.medianRe, 0, 'f', 2)
                  .arg(s.medianTe, 0, 'f', 3)
                  .arg(s.medianSeconds, 0, 'f', 2);
    }
    // Whether its confidence can be trusted: per level, how many of its pairs registered.
    QStringList levels;
    for (const eval::ConfidenceRow& row : eval::confidenceTable(batch.results(), e)) {
      levels << QStringLiteral("%1 %2/%3")
                    .arg(QString::fromStdString(row.level))
                    .arg(row.registered)
                    .arg(row.pairs);
    }
    if (!levels.isEmpty())
      text += QStringLiteral(" \u00b7 registered per confidence: %1")
                  .arg(levels.join(QStringLiteral(", ")));
  }
  if (batch.engines().size() > 1) {
    text += QStringLiteral("<br>the engines disagree on %1 pairs")
                .arg(eval::countDisagreements(batch.results(), eval::MetricsConfig{}));
  }
  summary_->setText(text);
}

void BatchPanel::openRow(const QModelIndex& index) {
  if (!index.isValid()) return;
  // A cell of the second engine's block opens that engine's result (comparing them is why the
  // set has two); any other cell the first engine's.
  window_.openBatchPair(index.data(BatchTableModel::kPairRole).toInt(),
                        index.data(BatchTableModel::kEngineRole).toInt());
}

bool BatchPanel::openNextFailure(int step) {
  const int rows = proxy_->rowCount();
  const QModelIndex current = table_->currentIndex();
  int row = current.isValid() ? current.row() : (step > 0 ? -1 : rows);
  for (row += step; row >= 0 && row < rows; row += step) {
    const QModelIndex index = proxy_->index(row, 0);
    if (index.data(BatchTableModel::kFailedRole).toBool()) {
      table_->setCurrentIndex(index);
      table_->selectRow(row);
      openRow(index);
      return true;
    }
  }
  return false;
}

}  // namespace pare::ui::detail
