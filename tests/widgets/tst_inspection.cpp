// The numbers beside the picture describe the pose on screen (issue 27): inliers are defined
// once and never exceed the matches, the result's confidence is not carried over to another
// pose, the inlier radius follows the data's scale, and lengths come in a unit that fits them.

#include <pare/registration/input_check.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QApplication>
#include <QLabel>
#include <QRegularExpression>
#include <QUndoStack>

#include <memory>

#include "length_text.hpp"
#include "test_support.hpp"

class TestInspection : public QObject {
  Q_OBJECT
private Q_SLOTS:
  void init();
  void cleanup();
  void lengthsUseAUnitThatFits();
  void inliersNeverExceedTheMatches();
  void confidenceBelongsToItsPose();
  void inlierRadiusFollowsTheData();
  void legendFollowsTheColourMode();

private:
  void loadSample();
  void runAndWait(const char* engine);
  [[nodiscard]] QString metric(const char* key) const;

  std::unique_ptr<pare::ui::MainWindow> window_;
};

namespace {

QString samplePath(const char* name) {
  return QString::fromStdString((pare::test::resourcesDir() / "sample" / name).string());
}

/// "A of B (r = ...)" -> {A, B}.
std::pair<long, long> counts(const QString& text) {
  const auto m = QRegularExpression(QStringLiteral("^(\\d+) of (\\d+)")).match(text);
  return m.hasMatch() ? std::pair{m.captured(1).toLong(), m.captured(2).toLong()}
                      : std::pair{-1L, -1L};
}

}  // namespace

void TestInspection::init() {
  window_ = std::make_unique<pare::ui::MainWindow>();
  window_->setErrorDialogsEnabled(false);
  window_->resize(1000, 700);
  window_->show();
  QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
}

void TestInspection::cleanup() { window_.reset(); }

void TestInspection::loadSample() {
  window_->loadSource(samplePath("src.npy"));
  window_->loadTarget(samplePath("ref.npy"));
  window_->loadGroundTruth(samplePath("gt.npy"));
}

void TestInspection::runAndWait(const char* engine) {
  QVERIFY(window_->runRegistration(QString::fromLatin1(engine)));
  QTRY_VERIFY_WITH_TIMEOUT(!window_->isRegistrationRunning(), 120000);
}

QString TestInspection::metric(const char* key) const {
  const auto* label =
      window_->findChild<QLabel*>(QStringLiteral("metric_%1").arg(QLatin1String(key)));
  return label != nullptr ? label->text()
                          : QStringLiteral("<no metric_%1>").arg(QLatin1String(key));
}

void TestInspection::lengthsUseAUnitThatFits() {
  using pare::ui::detail::lengthText;
  QCOMPARE(lengthText(0.00042), QStringLiteral("0.42 mm"));
  QCOMPARE(lengthText(0.0031), QStringLiteral("3.1 mm"));
  QCOMPARE(lengthText(0.045), QStringLiteral("4.5 cm"));
  QCOMPARE(lengthText(-0.02), QStringLiteral("-2.0 cm"));
  QCOMPARE(lengthText(0.852), QStringLiteral("85.2 cm"));
  QCOMPARE(lengthText(1.04), QStringLiteral("1.040 m"));
  QCOMPARE(lengthText(2400.0), QStringLiteral("2.40 km"));
  QCOMPARE(lengthText(0.0), QStringLiteral("0 m"));
}

void TestInspection::inliersNeverExceedTheMatches() {
  // After ICP the engine counts every source point within its distance (thousands) while the
  // result records a sample of matches: the inliers shown are those of the recorded matches.
  loadSample();
  runAndWait("fpfh");
  auto [within, matches] = counts(metric("within"));
  QVERIFY2(matches > 0 && within >= 0 && within <= matches, qPrintable(metric("within")));
  runAndWait("icp");
  std::tie(within, matches) = counts(metric("within"));
  QVERIFY2(matches > 0 && within > 0 && within <= matches, qPrintable(metric("within")));
  QVERIFY2(metric("inliers").contains(QStringLiteral("icp")), qPrintable(metric("inliers")));
  // Inliers of a wrong pose are few: the same matches under a pose 1 m off.
  Eigen::Isometry3d off = window_->session().displayedPose();
  off.pretranslate(Eigen::Vector3d(1.0, 0.0, 0.0));
  window_->session().setManualAlignment(off, QStringLiteral("1 m off"));
  const auto [offWithin, offMatches] = counts(metric("within"));
  QCOMPARE(offMatches, matches);
  QVERIFY2(offWithin < within / 4, qPrintable(metric("within")));
}

void TestInspection::confidenceBelongsToItsPose() {
  loadSample();
  runAndWait("fpfh");
  const QString own = metric("confidence");
  QVERIFY2(!own.startsWith(QStringLiteral("\u2014")), qPrintable(own));
  // Accept a hypothesis far from the result's pose: the result's confidence is not its.
  const pare::RegistrationResult* result = window_->session().result();
  QVERIFY(result != nullptr);
  int far = -1;
  for (std::size_t i = 0; i < result->hypotheses.size() && far < 0; ++i) {
    if (pare::test::rotationErrorDeg(result->hypotheses[i].T_target_source,
                                     result->T_target_source) > 5.0) {
      far = static_cast<int>(i);
    }
  }
  if (far < 0) QSKIP("no hypothesis 5 deg from the result on this run");
  QVERIFY(window_->session().acceptHypothesis(far));
  QVERIFY2(metric("confidence").startsWith(QStringLiteral("\u2014 for the pose shown")),
           qPrintable(metric("confidence")));
  // Back to the result's pose (undo): its confidence again.
  window_->session().undoStack().undo();
  QCOMPARE(metric("confidence"), own);
}

void TestInspection::inlierRadiusFollowsTheData() {
  loadSample();
  pare::ui::Session& session = window_->session();
  const auto fpfh = pare::ui::fpfhConfig(session.engineSettings());
  const double voxel = pare::adaptedVoxelSize(*session.source(), *session.target(), fpfh.voxelSize,
                                              fpfh.adaptMinPoints, fpfh.adaptMaxPoints);
  QCOMPARE(session.viewConfig().inlierRadius, 2.0 * voxel);
  // A room scan shrunk to a 4 cm object: the radius shrinks with it (a fixed 0.1 m would call
  // every match of any pose an inlier).
  auto small = std::make_shared<pare::PointCloud>(*session.source());
  for (auto& p : small->points) p *= 0.01f;
  auto smallTarget = std::make_shared<pare::PointCloud>(*session.target());
  for (auto& p : smallTarget->points) p *= 0.01f;
  session.setSource(small, QStringLiteral("small-src"));
  session.setTarget(smallTarget, QStringLiteral("small-tgt"));
  QVERIFY2(session.viewConfig().inlierRadius < 0.005,
           qPrintable(QString::number(session.viewConfig().inlierRadius)));
  // The user's radius stays for this pair and goes with the next one.
  pare::ui::ViewConfig view = session.viewConfig();
  view.inlierRadius = 0.0123;
  view.inlierRadiusByUser = true;
  session.setViewConfig(view);
  session.setEngineSettings(session.engineSettings());
  QCOMPARE(session.viewConfig().inlierRadius, 0.0123);
  loadSample();
  QVERIFY(!session.viewConfig().inlierRadiusByUser);
  QCOMPARE(session.viewConfig().inlierRadius, 2.0 * voxel);
}

void TestInspection::legendFollowsTheColourMode() {
  // Each colour mode has its own legend: colour by height must not say "orange: source".
  loadSample();
  auto* legend = window_->findChild<QLabel*>(QStringLiteral("layerLegend"));
  QVERIFY(legend != nullptr);
  QVERIFY2(legend->text().contains(QStringLiteral("orange: source")), qPrintable(legend->text()));
  pare::ui::ViewConfig view = window_->session().viewConfig();
  view.colorMode = pare::ui::ColorMode::Height;
  window_->session().setViewConfig(view);
  QVERIFY2(!legend->text().contains(QStringLiteral("orange")) &&
               legend->text().contains(QStringLiteral("height along z")),
           qPrintable(legend->text()));
  view.colorMode = pare::ui::ColorMode::Own;
  window_->session().setViewConfig(view);
  QVERIFY2(legend->text().contains(QStringLiteral("own colours")), qPrintable(legend->text()));
}

int main(int argc, char** argv) {
  pare::ui::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  TestInspection test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_inspection.moc"
