// The Batch dock (issue 28): a set opens with the results stored beside it, runs in the
// background with progress and Cancel, its table filters, a pair opens from the table with its
// stored result and without running, and F8 finds the next failure.

#include <pare/error.hpp>
#include <pare/eval/batch_results.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/io/transform_io.hpp>
#include <pare/widgets/batch_session.hpp>
#include <pare/widgets/engine_settings.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QFile>
#include <QImage>
#include <QLabel>
#include <QSignalSpy>
#include <QStandardItemModel>
#include <QTableView>
#include <QTemporaryDir>
#include <QUndoStack>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>

#include "batch/batch_plot.hpp"
#include "batch/batch_table_model.hpp"
#include "test_support.hpp"

namespace {

/// The bundled pair @p copies times, then a pair whose source file is absent.
QString writeSet(const QTemporaryDir& dir, const char* name, int copies) {
  const std::filesystem::path sample = pare::test::resourcesDir() / "sample";
  const Eigen::Isometry3d gt = pare::io::readTransform(sample / "gt.npy");
  std::string values;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) values += " " + std::to_string(gt.matrix()(r, c));
  const QString path = dir.filePath(QLatin1String(name));
  std::ofstream out(path.toStdString());
  for (int i = 0; i < copies; ++i)
    out << (sample / "src.npy").string() << ' ' << (sample / "ref.npy").string() << " 3DMatch"
        << values << '\n';
  out << (sample / "absent.ply").string() << ' ' << (sample / "ref.npy").string() << values << '\n';
  return path;
}

std::unique_ptr<pare::ui::MainWindow> fpfhWindow() {
  auto window = std::make_unique<pare::ui::MainWindow>();
  window->setErrorDialogsEnabled(false);
  pare::ui::EngineSettings settings = window->session().engineSettings();
  settings.engine = "fpfh";
  window->session().setEngineSettings(settings);
  window->show();
  return window;
}

}  // namespace

class TestBatchView : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void initTestCase();
  void runFillsTheTableAndTheCache();
  void reopenedSetShowsStoredResults();
  void pairOpensWithItsStoredResult();
  void filtersAndNextFailure();
  void cancelStopsTheRun();
  void correctedPosesAreKeptAndExported();
  void plotsDrawTheResults();
  void twoEnginesSideBySide();
  void reportFromTheWindow();
  void setupCoversDefaultsAndTheModel();

private:
  QTemporaryDir dir_;
  QString set_;
};

void TestBatchView::initTestCase() {
  QVERIFY(dir_.isValid());
  set_ = writeSet(dir_, "set.txt", 1);
}

void TestBatchView::runFillsTheTableAndTheCache() {
  auto window = fpfhWindow();
  QVERIFY(window->openBatch(set_));
  pare::ui::BatchSession& batch = window->batch();
  QCOMPARE(batch.size(), std::size_t{2});
  QVERIFY(!batch.metrics(0) && !batch.metrics(1));
  QSignalSpy finished(&batch, &pare::ui::BatchSession::finished);
  QVERIFY(window->runBatch());
  QVERIFY(!window->runBatch());  // one run at a time
  QVERIFY(finished.wait(120000));
  QCOMPARE(finished.at(0).at(0).toBool(), false);
  QVERIFY(batch.metrics(0) && batch.metrics(0)->transformOk);
  QVERIFY(batch.metrics(1) && !batch.metrics(1)->ran);
  QVERIFY2(QString::fromStdString(batch.metrics(1)->status).contains(QStringLiteral("absent.ply")),
           batch.metrics(1)->status.c_str());
  auto* summary = window->findChild<QLabel*>(QStringLiteral("batchSummary"));
  QVERIFY2(summary->text().contains(QStringLiteral("TR 50.0 % (1/2)")),
           qPrintable(summary->text()));
  // The confidence against success: the one graded pair that ran registered, at its level.
  QVERIFY2(summary->text().contains(QStringLiteral("registered per confidence: %1 1/1")
                                        .arg(QString::fromStdString(batch.metrics(0)->confidence))),
           qPrintable(summary->text()));
  QVERIFY(QDir(set_ + QStringLiteral(".pare-results")).exists());
}

void TestBatchView::reopenedSetShowsStoredResults() {
  auto window = fpfhWindow();
  QVERIFY(window->openBatch(set_));
  // Without running: the pair that ran before has its result; the error pair does not.
  QVERIFY(window->batch().metrics(0).has_value());
  QVERIFY(!window->batch().metrics(1).has_value());
  QVERIFY(!window->batch().isRunning());
  // Another setup has none.
  pare::ui::EngineSettings settings = window->session().engineSettings();
  pare::ui::engineCatalogue().set(settings, "fpfh", "seed", std::int64_t{99});
  window->session().setEngineSettings(settings);
  QVERIFY(!window->batch().metrics(0).has_value());
}

void TestBatchView::pairOpensWithItsStoredResult() {
  auto window = fpfhWindow();
  QVERIFY(window->openBatch(set_));
  QSignalSpy ended(window.get(), &pare::ui::MainWindow::registrationEnded);
  QVERIFY(window->openBatchPair(0));
  QVERIFY(!window->isRegistrationRunning());
  QCOMPARE(ended.count(), 0);  // nothing ran
  const pare::RegistrationResult* result = window->session().result();
  QVERIFY(result != nullptr);
  QCOMPARE(result->engine, std::string("fpfh"));
  QVERIFY(!result->pointMatches.empty() && !result->hypotheses.empty());
  QVERIFY(window->session().groundTruth().has_value());
  PARE_EXPECT_POSE_NEAR(*window->session().groundTruth(), window->session().alignment(), 5.0, 0.2);
  QVERIFY(window->session().undoStack().count() == 1);
}

void TestBatchView::filtersAndNextFailure() {
  auto window = fpfhWindow();
  QVERIFY(window->openBatch(set_));
  auto* table = window->findChild<QTableView*>(QStringLiteral("batchTable"));
  auto* filter = window->findChild<QComboBox*>(QStringLiteral("batchFilter"));
  QCOMPARE(table->model()->rowCount(), 2);
  filter->setCurrentIndex(static_cast<int>(pare::ui::detail::BatchFilter::NotRun));
  int notRun = 0;  // the error pair is never stored; the other one is after an earlier run
  for (std::size_t i = 0; i < window->batch().size(); ++i)
    notRun += window->batch().metrics(i) ? 0 : 1;
  QVERIFY(notRun >= 1);
  QCOMPARE(table->model()->rowCount(), notRun);
  filter->setCurrentIndex(static_cast<int>(pare::ui::detail::BatchFilter::LowOverlap));
  QCOMPARE(table->model()->rowCount(), 0);  // 3DMatch, no overlap given
  filter->setCurrentIndex(static_cast<int>(pare::ui::detail::BatchFilter::All));
  // Run, then F8 goes to the failure (the absent file) and tries to open it.
  QSignalSpy finished(&window->batch(), &pare::ui::BatchSession::finished);
  QVERIFY(window->runBatch());
  QVERIFY(finished.wait(120000));
  // On screen: the failing row is red, the registered one is not.
  QTest::qWait(50);
  const QImage shot = table->viewport()->grab().toImage().convertToFormat(QImage::Format_RGB32);
  const auto redRows = [&shot, table] {
    int rows = 0;
    for (int row = 0; row < table->model()->rowCount(); ++row) {
      const int y = table->rowViewportPosition(row) + table->rowHeight(row) / 2;
      int red = 0;
      for (int x = 0; x < shot.width(); ++x) {
        const QRgb p = shot.pixel(x, y);
        red += std::abs(qRed(p) - 255) < 6 && std::abs(qGreen(p) - 215) < 6 &&
                       std::abs(qBlue(p) - 215) < 6
                   ? 1
                   : 0;
      }
      rows += red > shot.width() / 4 ? 1 : 0;
    }
    return rows;
  };
  QCOMPARE(redRows(), 1);
  filter->setCurrentIndex(static_cast<int>(pare::ui::detail::BatchFilter::Failures));
  QCOMPARE(table->model()->rowCount(), 1);
  filter->setCurrentIndex(static_cast<int>(pare::ui::detail::BatchFilter::All));
  window->findChild<QAction*>(QStringLiteral("actionNextFailure"))->trigger();
  const QModelIndex current = table->currentIndex();
  QVERIFY(current.isValid());
  QCOMPARE(current.data(pare::ui::detail::BatchTableModel::kPairRole).toInt(), 1);
  QVERIFY2(window->resultStatusText().contains(QStringLiteral("absent.ply")),
           qPrintable(window->resultStatusText()));
}

void TestBatchView::cancelStopsTheRun() {
  const QString longer = writeSet(dir_, "longer.txt", 6);
  auto window = fpfhWindow();
  QVERIFY(window->openBatch(longer));
  QSignalSpy finished(&window->batch(), &pare::ui::BatchSession::finished);
  QVERIFY(window->runBatch());
  window->batch().cancel();
  QVERIFY(finished.wait(60000));
  QCOMPARE(finished.at(0).at(0).toBool(), true);
  int done = 0;
  for (std::size_t i = 0; i < window->batch().size(); ++i)
    done += window->batch().metrics(i) ? 1 : 0;
  qInfo("cancelled at once: %d of %zu pairs done", done, window->batch().size());
  QVERIFY(done < static_cast<int>(window->batch().size()));
  // Run goes on from there.
  QVERIFY(window->runBatch());
  QVERIFY(finished.wait(300000));
  for (std::size_t i = 0; i < window->batch().size(); ++i) QVERIFY(window->batch().metrics(i));
}

void TestBatchView::correctedPosesAreKeptAndExported() {
  auto window = fpfhWindow();
  QVERIFY(window->openBatch(set_));
  pare::ui::BatchSession& batch = window->batch();
  QVERIFY(window->openBatchPair(0));
  const Eigen::Isometry3d stored = window->session().alignment();
  QVERIFY(!batch.corrected(0));
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation().x() = 0.05;
  window->session().nudgeAlignment(shift);  // fixed by hand in the pair view
  QVERIFY(batch.corrected(0).has_value());
  QVERIFY(batch.corrected(0)->isApprox(window->session().alignment()));
  auto* table = window->findChild<QTableView*>(QStringLiteral("batchTable"));
  bool marked = false;
  for (int row = 0; row < table->model()->rowCount(); ++row) {
    const QModelIndex index =
        table->model()->index(row, pare::ui::detail::BatchTableModel::Corrected);
    marked |= index.data().toString() == QStringLiteral("corrected");
  }
  QVERIFY(marked);
  // Kept beside the set: a new window has it.
  {
    auto again = fpfhWindow();
    QVERIFY(again->openBatch(set_));
    QVERIFY(again->batch().corrected(0).has_value());
  }
  // Exports: the corrected pose for pair 0; a .log needs fragment ids, which this set lacks.
  const QString csv = dir_.filePath(QStringLiteral("poses.csv"));
  batch.exportPoses(csv.toStdString(), pare::ui::BatchSession::PoseFormat::Csv);
  QFile file(csv);
  QVERIFY(file.open(QIODevice::ReadOnly));
  const QStringList lines = QString::fromUtf8(file.readAll()).split(QLatin1Char('\n'));
  const QStringList row0 = lines[1].split(QLatin1Char(','));
  QCOMPARE(row0[3], QStringLiteral("1"));
  QCOMPARE(row0[4 + 3].toDouble(), batch.corrected(0)->translation().x());
  try {
    batch.exportPoses(dir_.filePath(QStringLiteral("poses.log")).toStdString(),
                      pare::ui::BatchSession::PoseFormat::Log);
    QFAIL("a .log without fragment ids was written");
  } catch (const pare::InvalidInput& error) {
    QVERIFY2(QString::fromUtf8(error.what()).contains(QStringLiteral("fragment ids")),
             error.what());
  }
  QVERIFY(!QFile::exists(dir_.filePath(QStringLiteral("poses.log"))));
  const QString pairs = dir_.filePath(QStringLiteral("poses.txt"));
  batch.exportPoses(pairs.toStdString(), pare::ui::BatchSession::PoseFormat::PairsFile);
  const auto entries = pare::io::readPairsFile(pairs.toStdString());
  QCOMPARE(entries.size(), std::size_t{1});  // the error pair has no pose
  QVERIFY(entries[0].T_target_source.isApprox(*batch.corrected(0), 1e-12));
  // Undo to the stored pose: no correction.
  window->session().undoStack().undo();
  QVERIFY(window->session().alignment().isApprox(stored));
  QVERIFY(!batch.corrected(0));
}

void TestBatchView::plotsDrawTheResults() {
  // vtkChartXY in the Batch dock: bars of the registration rate, then the cumulative RE line.
  const QString fresh = writeSet(dir_, "plots.txt", 2);
  auto window = fpfhWindow();
  QVERIFY(window->openBatch(fresh));
  auto* plot = window->findChild<pare::ui::detail::BatchPlot*>(QStringLiteral("batchPlot"));
  QVERIFY(plot != nullptr);
  QTRY_VERIFY(plot->isVisible());
  const auto count = [plot](int r, int g, int b) {
    const QImage image = plot->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    int n = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) {
        const QRgb p = image.pixel(x, y);
        n += std::abs(qRed(p) - r) < 12 && std::abs(qGreen(p) - g) < 12 &&
                     std::abs(qBlue(p) - b) < 12
                 ? 1
                 : 0;
      }
    return n;
  };
  plot->setKind(pare::ui::detail::BatchPlotKind::CumulativeRe);
  QCOMPARE(plot->pointCount(), 0);  // nothing run yet
  const int before = count(40, 90, 200);
  QSignalSpy finished(&window->batch(), &pare::ui::BatchSession::finished);
  QVERIFY(window->runBatch());
  QVERIFY(finished.wait(120000));
  QCOMPARE(plot->pointCount(), 2);  // two pairs ran (the absent file has no RE)
  const int line = count(40, 90, 200);
  plot->setKind(pare::ui::detail::BatchPlotKind::ConfidenceVsSuccess);
  const int bars = count(40, 90, 200);  // the first engine's colour
  qInfo("cumulative RE line: %d px (before the run %d); confidence bars: %d px", line, before,
        bars);
  QVERIFY(line > 30 && before == 0);
  QVERIFY(bars > 200);
  // Clicking a point of the cumulative RE plot opens its pair.
  plot->setKind(pare::ui::detail::BatchPlotKind::CumulativeRe);
  QTest::qWait(50);
  const auto at = plot->pointPosition(1);
  QVERIFY(at.has_value());
  // The point is where the line is drawn: a line pixel within 4 px of it.
  const QImage shot = plot->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  const double ratio = plot->devicePixelRatioF();
  bool onLine = false;
  for (int dy = -4; dy <= 4; ++dy)
    for (int dx = -4; dx <= 4; ++dx) {
      const int px = static_cast<int>(at->x() * ratio) + dx;
      const int py = static_cast<int>(at->y() * ratio) + dy;
      if (px < 0 || py < 0 || px >= shot.width() || py >= shot.height()) continue;
      const QRgb p = shot.pixel(px, py);
      onLine |= std::abs(qRed(p) - 40) < 12 && std::abs(qGreen(p) - 90) < 12 &&
                std::abs(qBlue(p) - 200) < 12;
    }
  QVERIFY2(onLine, qPrintable(QStringLiteral("no line at %1, %2").arg(at->x()).arg(at->y())));
  QSignalSpy clicked(plot, &pare::ui::detail::BatchPlot::pairClicked);
  QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, at->toPoint());
  QCOMPARE(clicked.count(), 1);
  const int pair = clicked.at(0).at(0).toInt();
  QVERIFY(pair == 0 || pair == 1);
  QVERIFY(window->session().result() != nullptr);  // opened with its stored result
  QVERIFY2(window->resultStatusText().contains(QStringLiteral("pair %1 of the set").arg(pair + 1)),
           qPrintable(window->resultStatusText()));
  QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, QPoint(2, 2));  // no point there
  QCOMPARE(clicked.count(), 1);
}

void TestBatchView::twoEnginesSideBySide() {
  // fpfh and ICP (from the identity: 18 deg and 0.5 m off on the sample pair) side by side.
  const QString two = writeSet(dir_, "two.txt", 1);
  auto window = fpfhWindow();
  QVERIFY(window->openBatch(two));
  auto* compare = window->findChild<QComboBox*>(QStringLiteral("batchCompare"));
  QVERIFY(compare != nullptr);
  // The first engine cannot be its own second.
  const auto* items = qobject_cast<const QStandardItemModel*>(compare->model());
  QVERIFY(!items->item(compare->findData(QStringLiteral("fpfh")))->isEnabled());
  QVERIFY(items->item(compare->findData(QStringLiteral("icp")))->isEnabled());
  compare->setCurrentIndex(compare->findData(QStringLiteral("icp")));
  pare::ui::BatchSession& batch = window->batch();
  QCOMPARE(batch.engines(), (std::vector<std::string>{"fpfh", "icp"}));
  auto* table = window->findChild<QTableView*>(QStringLiteral("batchTable"));
  auto* model = table->model();
  QCOMPARE(model->columnCount(), 2 + 2 * pare::ui::detail::BatchTableModel::kPerEngine + 1);
  const int icpRe = 2 + pare::ui::detail::BatchTableModel::kPerEngine;
  QCOMPARE(model->headerData(icpRe, Qt::Horizontal).toString(), QStringLiteral("icp RE [\u00b0]"));
  QCOMPARE(model->headerData(2, Qt::Horizontal).toString(), QStringLiteral("fpfh RE [\u00b0]"));
  QCOMPARE(model->headerData(model->columnCount() - 1, Qt::Horizontal).toString(),
           QStringLiteral("Corrected"));
  QSignalSpy finished(&batch, &pare::ui::BatchSession::finished);
  QVERIFY(window->runBatch());
  QVERIFY(finished.wait(240000));
  QVERIFY(batch.metrics(0, 0) && batch.metrics(0, 1));
  QVERIFY(batch.metrics(0, 0)->transformOk);
  QCOMPARE(batch.metrics(0, 1)->name, batch.metrics(0, 0)->name);
  // The table shows each engine's numbers in its own block (the sample pair's row).
  int row = 0;
  while (model->index(row, 0).data(pare::ui::detail::BatchTableModel::kPairRole).toInt() != 0)
    ++row;
  QCOMPARE(model->index(row, icpRe).data().toString(),
           QString::number(batch.metrics(0, 1)->re, 'f', 2));
  QCOMPARE(model->index(row, 2).data().toString(),
           QString::number(batch.metrics(0, 0)->re, 'f', 2));
  // Opening the row from a cell of an engine's block shows that engine's stored result.
  Q_EMIT table->activated(model->index(row, icpRe));
  QVERIFY(window->session().result() != nullptr);
  QCOMPARE(window->session().result()->engine, std::string("icp"));
  QVERIFY(batch.results().poses[1][0].has_value());
  QVERIFY(window->session().alignment().isApprox(*batch.results().poses[1][0], 1e-9));
  Q_EMIT table->activated(model->index(row, 0));  // the pair's name: the first engine
  QCOMPARE(window->session().result()->engine, std::string("fpfh"));
  QVERIFY(window->session().alignment().isApprox(*batch.results().poses[0][0], 1e-9));
  QVERIFY(!window->openBatchPair(0, 2));  // no third engine
  // "Engines disagree": the pairs where exactly one of them failed.
  int disagree = 0;
  for (std::size_t i = 0; i < batch.size(); ++i)
    disagree += pare::eval::failed(batch.metrics(i, 0)) != pare::eval::failed(batch.metrics(i, 1));
  auto* filter = window->findChild<QComboBox*>(QStringLiteral("batchFilter"));
  filter->setCurrentIndex(static_cast<int>(pare::ui::detail::BatchFilter::Disagreeing));
  QCOMPARE(model->rowCount(), disagree);
  filter->setCurrentIndex(static_cast<int>(pare::ui::detail::BatchFilter::All));
  auto* summary = window->findChild<QLabel*>(QStringLiteral("batchSummary"));
  QVERIFY2(summary->text().contains(QStringLiteral("<b>icp</b>: 2 of 2 have results")),
           qPrintable(summary->text()));
  QVERIFY2(
      summary->text().contains(QStringLiteral("the engines disagree on %1 pairs").arg(disagree)),
      qPrintable(summary->text()));
  // Engine against engine: one point per pair graded by both, drawn where its REs are.
  auto* plot = window->findChild<pare::ui::detail::BatchPlot*>(QStringLiteral("batchPlot"));
  plot->setKind(pare::ui::detail::BatchPlotKind::EngineVsEngine);
  QCOMPARE(plot->pointCount(), 2);  // the absent file is an error of both: drawn at 45, 45
  QTest::qWait(50);
  const auto at = plot->pointPosition(0);
  QVERIFY(at.has_value());
  QSignalSpy clicked(plot, &pare::ui::detail::BatchPlot::pairClicked);
  QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, at->toPoint());
  QCOMPARE(clicked.count(), 1);
  QCOMPARE(clicked.at(0).at(0).toInt(), plot->pairOf(0));
  QCOMPARE(clicked.at(0).at(1).toInt(), 0);  // engine against engine opens the first's result
  QCOMPARE(window->session().result()->engine, std::string("fpfh"));
  // ... and with Shift, or with the right button, the second's (as the plot's tooltip says).
  QVERIFY2(plot->toolTip().contains(QStringLiteral("Shift+click")), qPrintable(plot->toolTip()));
  QTest::mouseClick(plot, Qt::LeftButton, Qt::ShiftModifier, at->toPoint());
  QCOMPARE(clicked.count(), 2);
  QCOMPARE(clicked.at(1).at(1).toInt(), 1);
  QCOMPARE(window->session().result()->engine, std::string("icp"));
  QTest::mouseClick(plot, Qt::RightButton, Qt::NoModifier, at->toPoint());
  QCOMPARE(clicked.count(), 3);
  QCOMPARE(clicked.at(2).at(1).toInt(), 1);
  QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, at->toPoint());
  QCOMPARE(window->session().result()->engine, std::string("fpfh"));
  clicked.clear();
  // A point of the second engine's series (cumulative RE) opens that engine's result.
  plot->setKind(pare::ui::detail::BatchPlotKind::CumulativeRe);
  QTest::qWait(50);
  int icpPoint = -1;
  for (int k = 0; k < plot->pointCount(); ++k) {
    if (plot->engineOf(k) == 1 && plot->pairOf(k) == 0) icpPoint = k;
  }
  QVERIFY(icpPoint >= 0);
  const auto icpAt = plot->pointPosition(icpPoint);
  QVERIFY(icpAt.has_value());
  QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, icpAt->toPoint());
  QCOMPARE(clicked.count(), 1);
  QCOMPARE(clicked.at(0).at(1).toInt(), 1);
  QVERIFY(window->session().result() != nullptr);
  QCOMPARE(window->session().result()->engine, std::string("icp"));
  // Both engines' results are stored: a reopened window shows them without running.
  auto again = fpfhWindow();
  again->batch().setSecondEngine("icp");
  QVERIFY(again->openBatch(two));
  QVERIFY(again->batch().metrics(0, 1).has_value());
  QCOMPARE(again->batch().metrics(0, 1)->re, batch.metrics(0, 1)->re);
  QCOMPARE(again->findChild<QComboBox*>(QStringLiteral("batchCompare"))->currentData().toString(),
           QStringLiteral("icp"));
}

void TestBatchView::reportFromTheWindow() {
  // The two-engine set of the test before, from its stored results.
  auto window = fpfhWindow();
  window->batch().setSecondEngine("icp");
  QVERIFY(window->openBatch(dir_.filePath(QStringLiteral("two.txt"))));
  QVERIFY(window->batch().metrics(0, 0) && window->batch().metrics(0, 1));
  const QString dir = dir_.filePath(QStringLiteral("window-report"));
  QVERIFY(window->writeBatchReport(dir));
  QFile csv(dir + QStringLiteral("/report.csv"));
  QVERIFY(csv.open(QIODevice::ReadOnly));
  const QStringList lines = QString::fromUtf8(csv.readAll()).trimmed().split(QLatin1Char('\n'));
  // The header, then each pair under each engine that has a result (errors are not stored, so
  // the absent file's pair has none here).
  int rows = 0;
  for (std::size_t i = 0; i < window->batch().size(); ++i)
    for (std::size_t e = 0; e < 2; ++e) rows += window->batch().metrics(i, e) ? 1 : 0;
  QCOMPARE(rows, 2);
  QCOMPARE(lines.size(), 1 + rows);
  QVERIFY2(
      lines[1].contains(QStringLiteral(",fpfh,")) && lines[2].contains(QStringLiteral(",icp,")),
      qPrintable(lines.join(QLatin1Char('\n'))));
  QFile html(dir + QStringLiteral("/report.html"));
  QVERIFY(html.open(QIODevice::ReadOnly));
  const QString page = QString::fromUtf8(html.readAll());
  for (const char* plot : {"rate-vs-overlap", "cumulative-re", "cumulative-te",
                           "confidence-vs-success", "engine-vs-engine"}) {
    const QString png = QStringLiteral("%1.png").arg(QLatin1String(plot));
    QVERIFY2(page.contains(QStringLiteral("<img src=\"%1\"").arg(png)), plot);
    const QImage image(dir + QLatin1Char('/') + png);
    QVERIFY2(!image.isNull() && image.width() > 400, plot);
  }
  // The cumulative RE plot draws both engines: pixels of each one's colour.
  const QImage image =
      QImage(dir + QStringLiteral("/cumulative-re.png")).convertToFormat(QImage::Format_RGB32);
  int first = 0;
  int second = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QRgb p = image.pixel(x, y);
      first += qRed(p) == 40 && qGreen(p) == 90 && qBlue(p) == 200;
      second += qRed(p) == 230 && qGreen(p) == 130 && qBlue(p) == 20;
    }
  QVERIFY2(first > 50 && second > 50, qPrintable(QStringLiteral("%1, %2").arg(first).arg(second)));
  QVERIFY(page.contains(QStringLiteral("The engines disagree on")));
}

void TestBatchView::setupCoversDefaultsAndTheModel() {
  // Stored results are reused only for the same setup: every option counts, defaults included
  // (a later version's defaults must not reuse them), and for the model engines the model file.
  pare::ui::EngineSettings settings;
  const std::string fpfh = pare::ui::batchSetupFingerprint("fpfh", settings);
  QVERIFY2(fpfh.find("|fpfh.seed=") != std::string::npos, fpfh.c_str());
  QVERIFY(fpfh.find("parenet.") == std::string::npos);  // fpfh does not use the model
  pare::ui::engineCatalogue().set(settings, "fpfh", "seed", std::int64_t{99});
  QVERIFY(pare::ui::batchSetupFingerprint("fpfh", settings) != fpfh);
  // auto uses PARE-Net and FPFH: both engines' options, and the model file.
  QTemporaryDir dir;
  const QString model = dir.filePath(QStringLiteral("model.pt"));
  const std::filesystem::path bundled = pare::ui::parenetModelFile(pare::ui::EngineSettings{});
  if (bundled.empty()) QSKIP("no bundled model");
  QVERIFY(QFile::copy(QString::fromStdString(bundled.string()), model));
  pare::ui::engineCatalogue().set(settings, "parenet", "weights", model.toStdString());
  const std::string before = pare::ui::batchSetupFingerprint("auto", settings);
  QVERIFY2(before.find("|parenet.") != std::string::npos &&
               before.find("|fpfh.seed=99") != std::string::npos &&
               before.find("|model=" + model.toStdString()) != std::string::npos,
           before.c_str());
  // Another model in the same file (here: the same bytes written again, later) is another setup.
  std::filesystem::last_write_time(
      model.toStdString(),
      std::filesystem::last_write_time(model.toStdString()) + std::chrono::seconds(5));
  QVERIFY(pare::ui::batchSetupFingerprint("auto", settings) != before);
}

int main(int argc, char** argv) {
  pare::ui::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  TestBatchView test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_batch_view.moc"
