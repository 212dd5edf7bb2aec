// pare-workbench --batch SET --engine E --run --report DIR (issue 28): without a window it writes
// DIR/report.csv and DIR/report.html, and each pair's numbers are those `pare eval` prints for the
// same set, engine and seed; a pair that cannot run is a row, not a crash; bad usage is refused.

#include <pare/io/transform_io.hpp>

#include <QDir>
#include <QFile>
#include <QImage>
#include <QProcess>
#include <QStringList>
#include <QTemporaryDir>
#include <QTextStream>

#include <fstream>

#include "test_support.hpp"

namespace {

struct Run {
  int exitCode = -1;
  QString out;
  QString err;
};

Run run(const QString& program, const QStringList& arguments, bool offscreen = false) {
  QProcess process;
  QProcessEnvironment environment = QProcessEnvironment::systemEnvironment();
  environment.remove(QStringLiteral("DISPLAY"));  // the report needs no display
  if (offscreen) environment.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
  process.setProcessEnvironment(environment);
  process.start(program, arguments);
  Run r;
  if (!process.waitForStarted(10000) || !process.waitForFinished(600000)) {
    r.err = process.errorString();
    return r;
  }
  r.exitCode = process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1;
  r.out = QString::fromLocal8Bit(process.readAllStandardOutput());
  r.err = QString::fromLocal8Bit(process.readAllStandardError());
  return r;
}

/// The rows of a CSV file without its header, split on commas (no field here holds one).
QList<QStringList> csvRows(const QString& path) {
  QFile file(path);
  QList<QStringList> rows;
  if (!file.open(QIODevice::ReadOnly)) return rows;
  QTextStream in(&file);
  in.readLine();
  while (!in.atEnd()) rows << in.readLine().split(QLatin1Char(','));
  return rows;
}

}  // namespace

class TestBatchReport : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void initTestCase();
  void reportMatchesPareEval();
  void storedResultsResumeTheRun();
  void badUsageIsRefused();
  void pairThatWouldNotFitInMemoryIsARow();
  void twoEnginesSideBySideWithPlots();

private:
  QTemporaryDir dir_;
  QString pairs_;
};

void TestBatchReport::initTestCase() {
  QVERIFY(dir_.isValid());
  // The bundled pair twice (the second from the cache of clouds) and a pair whose file is absent.
  const std::filesystem::path sample = pare::test::resourcesDir() / "sample";
  const Eigen::Isometry3d gt = pare::io::readTransform(sample / "gt.npy");
  std::string values;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) values += " " + std::to_string(gt.matrix()(r, c));
  pairs_ = dir_.filePath(QStringLiteral("pairs.txt"));
  std::ofstream out(pairs_.toStdString());
  const std::string src = (sample / "src.npy").string();
  const std::string ref = (sample / "ref.npy").string();
  out << src << ' ' << ref << values << '\n'
      << (sample / "absent.ply").string() << ' ' << ref << values << '\n'
      << src << ' ' << ref << values << '\n';
}

void TestBatchReport::reportMatchesPareEval() {
  const QString report = dir_.filePath(QStringLiteral("report"));
  const Run batch =
      run(QStringLiteral(PARE_WORKBENCH),
          {QStringLiteral("--batch"), pairs_, QStringLiteral("--engine"), QStringLiteral("fpfh"),
           QStringLiteral("--run"), QStringLiteral("--report"), report});
  QVERIFY2(batch.exitCode == 0, qPrintable(batch.err));
  const QString csv = dir_.filePath(QStringLiteral("eval.csv"));
  const Run eval =
      run(QStringLiteral(PARE_CLI),
          {QStringLiteral("eval"), pairs_, QStringLiteral("--engine"), QStringLiteral("fpfh"),
           QStringLiteral("--quiet"), QStringLiteral("--csv"), csv});
  QVERIFY2(eval.exitCode == 0, qPrintable(eval.err));
  const QList<QStringList> ours = csvRows(QDir(report).filePath(QStringLiteral("report.csv")));
  const QList<QStringList> theirs = csvRows(csv);
  QCOMPARE(ours.size(), 3);
  QCOMPARE(theirs.size(), 3);
  // report.csv: src,tgt,engine,re_deg,te_m,rmse_m,ir,inliers,confidence,seconds,registered,status
  // pare eval:  pair,scene,ran,status,re_deg,te_m,rmse_m,ir,inliers,seconds,transform_ok,...,conf.
  for (const int i : {0, 2}) {
    const QStringList& a = ours[i];
    const QStringList& b = theirs[i];
    QCOMPARE(a[2], QStringLiteral("fpfh"));
    QCOMPARE(a[3], b[4]);    // RE
    QCOMPARE(a[4], b[5]);    // TE
    QCOMPARE(a[5], b[6]);    // RMSE
    QCOMPARE(a[6], b[7]);    // IR
    QCOMPARE(a[7], b[8]);    // inliers
    QCOMPARE(a[8], b[14]);   // confidence
    QCOMPARE(a[10], b[10]);  // registered
    QCOMPARE(a[10], QStringLiteral("1"));
  }
  // The absent file: a row naming it, no numbers.
  QVERIFY2(ours[1].join(QLatin1Char(',')).contains(QStringLiteral("absent.ply: file not found")),
           qPrintable(ours[1].join(QLatin1Char(','))));
  QVERIFY(ours[1][3].isEmpty() && ours[1][10].isEmpty());
  QFile html(QDir(report).filePath(QStringLiteral("report.html")));
  QVERIFY(html.open(QIODevice::ReadOnly));
  const QString page = QString::fromUtf8(html.readAll());
  QVERIFY2(page.contains(QStringLiteral("TR (RE &lt; 15&deg;, TE &lt; 0.3 m): 2/3")),
           qPrintable(page.left(2000)));
  QVERIFY(page.contains(QStringLiteral("error: ")));
}

void TestBatchReport::storedResultsResumeTheRun() {
  // reportMatchesPareEval ran first: the two pairs that ran are stored beside the set.
  const QDir cache(pairs_ + QStringLiteral(".pare-results"));
  QVERIFY2(cache.exists(), qPrintable(cache.path()));
  const QString report = dir_.filePath(QStringLiteral("again"));
  const QStringList arguments{QStringLiteral("--batch"),
                              pairs_,
                              QStringLiteral("--engine"),
                              QStringLiteral("fpfh"),
                              QStringLiteral("--run"),
                              QStringLiteral("--report"),
                              report};
  const Run again = run(QStringLiteral(PARE_WORKBENCH), arguments);
  QVERIFY2(again.exitCode == 0, qPrintable(again.err));
  QCOMPARE(again.err.count(QStringLiteral("(stored result)")), 2);  // the absent file is retried
  // The stored rows are the first run's, seconds included.
  const QList<QStringList> first = csvRows(dir_.filePath(QStringLiteral("report/report.csv")));
  const QList<QStringList> second = csvRows(QDir(report).filePath(QStringLiteral("report.csv")));
  QCOMPARE(second, first);
  // --rerun runs every pair again (another setup is tst_batch_cache's).
  const Run other =
      run(QStringLiteral(PARE_WORKBENCH), arguments + QStringList{QStringLiteral("--rerun")});
  QVERIFY2(other.exitCode == 0, qPrintable(other.err));
  QCOMPARE(other.err.count(QStringLiteral("(stored result)")), 0);
}

void TestBatchReport::badUsageIsRefused() {
  Run r = run(QStringLiteral(PARE_WORKBENCH),
              {QStringLiteral("--batch"), pairs_, QStringLiteral("--report"),
               dir_.filePath(QStringLiteral("r1"))});
  QCOMPARE(r.exitCode, 2);
  QVERIFY2(r.err.contains(QStringLiteral("--report needs --run")), qPrintable(r.err));
  r = run(
      QStringLiteral(PARE_WORKBENCH),
      {QStringLiteral("--batch"), pairs_, QStringLiteral("a.ply"), QStringLiteral("b.ply"),
       QStringLiteral("--run"), QStringLiteral("--report"), dir_.filePath(QStringLiteral("r1"))});
  QCOMPARE(r.exitCode, 2);
  QVERIFY2(r.err.contains(QStringLiteral("not SRC TGT")), qPrintable(r.err));
  r = run(
      QStringLiteral(PARE_WORKBENCH),
      {QStringLiteral("--batch"), dir_.filePath(QStringLiteral("none.txt")),
       QStringLiteral("--run"), QStringLiteral("--report"), dir_.filePath(QStringLiteral("r2"))});
  QCOMPARE(r.exitCode, 2);
  QVERIFY2(r.err.contains(QStringLiteral("none.txt")), qPrintable(r.err));
  QVERIFY(!QFile::exists(dir_.filePath(QStringLiteral("r2/report.csv"))));
}

void TestBatchReport::pairThatWouldNotFitInMemoryIsARow() {
  // Under a 300 MB data limit PARE-Net's predicted peak on the sample pair (about 400 MB) does
  // not fit: the pair is refused before the run, with the numbers, and the report is written.
  const QString report = dir_.filePath(QStringLiteral("memory"));
  QProcess p;
  p.setProcessEnvironment([] {
    QProcessEnvironment e = QProcessEnvironment::systemEnvironment();
    e.remove(QStringLiteral("DISPLAY"));
    return e;
  }());
  p.start(QStringLiteral("/bin/sh"),
          {QStringLiteral("-c"),
           QStringLiteral("ulimit -d 300000 && exec '%1' --batch '%2' --engine parenet --run "
                          "--rerun --report '%3'")
               .arg(QStringLiteral(PARE_WORKBENCH), pairs_, report)});
  QVERIFY(p.waitForFinished(600000));
  const QString err = QString::fromUtf8(p.readAllStandardError());
  QVERIFY2(p.exitStatus() == QProcess::NormalExit && p.exitCode() == 0, qPrintable(err));
  const QList<QStringList> rows = csvRows(QDir(report).filePath(QStringLiteral("report.csv")));
  QCOMPARE(rows.size(), 3);
  for (const int i : {0, 2}) {
    const QString row = rows[i].join(QLatin1Char(','));
    QVERIFY2(row.contains(QStringLiteral("PARE-Net would need about")), qPrintable(row));
    QVERIFY(rows[i][3].isEmpty() && rows[i][10].isEmpty());  // no numbers, not graded
  }
}

void TestBatchReport::twoEnginesSideBySideWithPlots() {
  const QString report = dir_.filePath(QStringLiteral("two"));
  const Run r = run(
      QStringLiteral(PARE_WORKBENCH),
      {QStringLiteral("--batch"), pairs_, QStringLiteral("--engine"), QStringLiteral("fpfh,icp"),
       QStringLiteral("--run"), QStringLiteral("--report"), report});
  QVERIFY2(r.exitCode == 0, qPrintable(r.err));
  const QList<QStringList> rows = csvRows(QDir(report).filePath(QStringLiteral("report.csv")));
  QCOMPARE(rows.size(), 6);  // three pairs under two engines, pair by pair
  for (int i = 0; i < rows.size(); ++i)
    QCOMPARE(rows[i][2], i % 2 == 0 ? QStringLiteral("fpfh") : QStringLiteral("icp"));
  // fpfh's rows are those of the one-engine report (the same engine and seed; the seconds are
  // of a later run, --rerun above).
  const QList<QStringList> one = csvRows(dir_.filePath(QStringLiteral("report/report.csv")));
  const auto withoutSeconds = [](QStringList row) {
    row.removeAt(9);
    return row;
  };
  QCOMPARE(withoutSeconds(rows[0]), withoutSeconds(one[0]));
  QCOMPARE(withoutSeconds(rows[4]), withoutSeconds(one[2]));
  QFile html(QDir(report).filePath(QStringLiteral("report.html")));
  QVERIFY(html.open(QIODevice::ReadOnly));
  const QString page = QString::fromUtf8(html.readAll());
  QVERIFY(page.contains(QStringLiteral("<h2>fpfh</h2>")) &&
          page.contains(QStringLiteral("<h2>icp</h2>")));
  for (const char* plot : {"rate-vs-overlap", "cumulative-re", "cumulative-te",
                           "confidence-vs-success", "engine-vs-engine"}) {
    const QString png = QStringLiteral("%1.png").arg(QLatin1String(plot));
    QVERIFY2(page.contains(QStringLiteral("<img src=\"%1\"").arg(png)), plot);
    QVERIFY2(r.out.contains(png), qPrintable(r.out));
    const QImage image(QDir(report).filePath(png));  // drawn without a display
    QVERIFY2(!image.isNull() && image.width() > 400, plot);
  }
  // One engine: nothing to set against it, so no engine-against-engine plot.
  QVERIFY(!QFile::exists(dir_.filePath(QStringLiteral("report/engine-vs-engine.png"))));
  QVERIFY(QFile::exists(dir_.filePath(QStringLiteral("report/cumulative-re.png"))));
  // Two engines only for a set.
  const Run bad = run(QStringLiteral(PARE_WORKBENCH),
                      {QStringLiteral("--engine"), QStringLiteral("fpfh,icp"),
                       QStringLiteral("--screenshot"), dir_.filePath(QStringLiteral("x.png"))},
                      true);
  QCOMPARE(bad.exitCode, 2);
  QVERIFY2(bad.err.contains(QStringLiteral("need --batch")), qPrintable(bad.err));
  const Run unknown = run(
      QStringLiteral(PARE_WORKBENCH),
      {QStringLiteral("--batch"), pairs_, QStringLiteral("--engine"), QStringLiteral("fpfh,nope"),
       QStringLiteral("--run"), QStringLiteral("--report"), dir_.filePath(QStringLiteral("r3"))});
  QCOMPARE(unknown.exitCode, 2);
  QVERIFY2(unknown.err.contains(QStringLiteral("fpfh,nope")), qPrintable(unknown.err));
}

QTEST_GUILESS_MAIN(TestBatchReport)

#include "tst_batch_report.moc"
