// The numbers beside the picture describe the pose on screen (issue 27): inliers are defined
// once and never exceed the matches, the result's confidence is not carried over to another
// pose, the inlier radius follows the data's scale, and lengths come in a unit that fits them.

#include <pare/registration/input_check.hpp>
#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/hypothesis_table_model.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/palette.hpp>
#include <pare/widgets/scene_binder.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QAction>
#include <QApplication>
#include <QHeaderView>
#include <QLabel>
#include <QRegularExpression>
#include <QTableView>
#include <QUndoStack>

#include <algorithm>
#include <memory>
#include <random>

#include "home_view.hpp"
#include "length_text.hpp"
#include "test_support.hpp"
#include "workbench_fixture.hpp"

using pare::test::samplePath;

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
  void distanceColoursFollowThePose();
  void aRunSwitchesToDistanceColours();
  void matchLinesAreFilteredAndLimited();
  void chosenPoseIsPinnedOnScreen();
  void hypothesisSortSurvivesANewRun();
  void homeViewFollowsTheDataFrame();

private:
  void loadSample();
  void runAndWait(const char* engine);
  [[nodiscard]] QString metric(const char* key) const;

  std::unique_ptr<pare::ui::MainWindow> window_;
};

namespace {

/// "A of B (r = ...)" -> {A, B}.
std::pair<long, long> counts(const QString& text) {
  const auto m = QRegularExpression(QStringLiteral("^(\\d+) of (\\d+)")).match(text);
  return m.hasMatch() ? std::pair{m.captured(1).toLong(), m.captured(2).toLong()}
                      : std::pair{-1L, -1L};
}

double shareWithin(const std::vector<float>& distances, double radius) {
  if (distances.empty()) return -1.0;
  const auto n =
      std::count_if(distances.begin(), distances.end(), [radius](float d) { return d < radius; });
  return static_cast<double>(n) / static_cast<double>(distances.size());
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

void TestInspection::loadSample() { pare::test::loadSample(*window_); }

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
  pare::test::scaleClouds(session, 0.01f);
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
               legend->text().contains(QStringLiteral("height along the data's up")),
           qPrintable(legend->text()));
  // The sample pair is a 3DMatch fragment (a camera frame): its up is -y, not z (the depth).
  auto* cloudView = window_->findChild<pare::ui::CloudView*>();
  QVERIFY(cloudView->colorBar().has_value());
  QVERIFY2(cloudView->colorBar()->title.contains(QStringLiteral("-y")),
           qPrintable(cloudView->colorBar()->title));
  pare::ui::ViewConfig byAxis = window_->session().viewConfig();
  byAxis.heightAxis = 2;
  window_->session().setViewConfig(byAxis);
  QVERIFY2(legend->text().contains(QStringLiteral("height along z")), qPrintable(legend->text()));
  QVERIFY2(cloudView->colorBar()->title.contains(QStringLiteral("+z")),
           qPrintable(cloudView->colorBar()->title));
  view.colorMode = pare::ui::ColorMode::Own;
  window_->session().setViewConfig(view);
  QVERIFY2(legend->text().contains(QStringLiteral("own colours")), qPrintable(legend->text()));
}

void TestInspection::distanceColoursFollowThePose() {
  loadSample();
  pare::ui::Session& session = window_->session();
  auto* binder = window_->findChild<pare::ui::SceneBinder*>();
  QVERIFY(binder != nullptr);
  pare::ui::CloudView& view = window_->cloudView();
  QVERIFY(!view.colorBar());  // cloud colours: no bar
  session.setManualAlignment(*session.groundTruth(), QStringLiteral("truth"));
  pare::ui::ViewConfig config = session.viewConfig();
  config.colorMode = pare::ui::ColorMode::Distance;
  session.setViewConfig(config);
  const double r = config.inlierRadius;
  QCOMPARE(binder->sourceDistances().size(), session.source()->size());
  QCOMPARE(binder->targetDistances().size(), session.target()->size());
  const double rightSource = shareWithin(binder->sourceDistances(), r);
  const double rightTarget = shareWithin(binder->targetDistances(), r);
  QVERIFY(view.colorBar().has_value());
  QVERIFY2(view.colorBar()->title.contains(QStringLiteral("cm")),
           qPrintable(view.colorBar()->title));
  QCOMPARE(view.colorBar()->max, r / 0.01);
  // 25 deg and 0.6 m off: the distances follow the pose shown.
  Eigen::Isometry3d wrong = *session.groundTruth();
  wrong.prerotate(Eigen::AngleAxisd(25.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  wrong.pretranslate(Eigen::Vector3d(0.6, 0.3, 0.0));
  session.setManualAlignment(wrong, QStringLiteral("wrong"));
  const double wrongSource = shareWithin(binder->sourceDistances(), r);
  const double wrongTarget = shareWithin(binder->targetDistances(), r);
  qInfo("share within r: right %.3f / %.3f, wrong %.3f / %.3f", rightSource, rightTarget,
        wrongSource, wrongTarget);
  QVERIFY(rightSource > 0.3 && rightTarget > 0.3);
  QVERIFY(wrongSource < rightSource / 3 && wrongTarget < rightTarget / 3);
  // Overlap only draws just the points within r.
  const std::size_t all = view.drawnPointCount();
  config.overlapOnly = true;
  session.setViewConfig(config);
  const auto within = static_cast<std::size_t>(
      std::llround(wrongSource * static_cast<double>(session.source()->size())) +
      std::llround(wrongTarget * static_cast<double>(session.target()->size())));
  QCOMPARE(view.drawnPointCount(), within);
  QVERIFY(view.drawnPointCount() < all / 3);
  config.colorMode = pare::ui::ColorMode::Cloud;
  session.setViewConfig(config);
  QCOMPARE(view.drawnPointCount(), all);
  QVERIFY(!view.colorBar());
  QVERIFY(binder->sourceDistances().empty());
}

void TestInspection::aRunSwitchesToDistanceColours() {
  loadSample();
  pare::ui::Session& session = window_->session();
  QCOMPARE(session.viewConfig().colorMode, pare::ui::ColorMode::Cloud);
  runAndWait("fpfh");
  QCOMPARE(session.viewConfig().colorMode, pare::ui::ColorMode::Distance);
  auto* legend = window_->findChild<QLabel*>(QStringLiteral("layerLegend"));
  QVERIFY2(legend->text().contains(QStringLiteral("distance to the nearest target point")),
           qPrintable(legend->text()));
  // The user's choice (View > Colour by cloud) survives the next run.
  auto* cloud = window_->findChild<QAction*>(QStringLiteral("actionColorCloud"));
  QVERIFY(cloud != nullptr);
  cloud->trigger();
  QCOMPARE(session.viewConfig().colorMode, pare::ui::ColorMode::Cloud);
  runAndWait("icp");
  QCOMPARE(session.viewConfig().colorMode, pare::ui::ColorMode::Cloud);
}

void TestInspection::matchLinesAreFilteredAndLimited() {
  loadSample();
  runAndWait("fpfh");
  pare::ui::Session& session = window_->session();
  auto* binder = window_->findChild<pare::ui::SceneBinder*>();
  const std::size_t matches = session.result()->pointMatches.size();
  QVERIFY(matches > 200);
  // Default: the 200 best by score, and the legend says so.
  pare::ui::ViewConfig config = session.viewConfig();
  QCOMPARE(config.matchLimit, 200);
  const std::vector<pare::ui::MatchLine> best = binder->pointMatchLines();
  QCOMPARE(best.size(), std::size_t{200});
  auto* legend = window_->findChild<QLabel*>(QStringLiteral("layerLegend"));
  QVERIFY2(legend->text().contains(QStringLiteral("200 of %1 drawn").arg(matches)),
           qPrintable(legend->text()));
  // Inliers are drawn last (on top).
  const auto firstInlier = std::find_if(best.begin(), best.end(), [](const auto& l) {
    return l.color == pare::ui::palette::kInlier;
  });
  QVERIFY(std::all_of(firstInlier, best.end(),
                      [](const auto& l) { return l.color == pare::ui::palette::kInlier; }));
  // Filters.
  config.matchLimit = 0;
  config.matchFilter = pare::ui::MatchFilter::InliersOnly;
  session.setViewConfig(config);
  const auto inliers = binder->pointMatchLines();
  QVERIFY(!inliers.empty());
  QVERIFY(std::all_of(inliers.begin(), inliers.end(),
                      [](const auto& l) { return l.color == pare::ui::palette::kInlier; }));
  config.matchFilter = pare::ui::MatchFilter::OutliersOnly;
  session.setViewConfig(config);
  const auto outliers = binder->pointMatchLines();
  QVERIFY(std::all_of(outliers.begin(), outliers.end(),
                      [](const auto& l) { return l.color == pare::ui::palette::kOutlier; }));
  QCOMPARE(inliers.size() + outliers.size(), matches);
  // A score threshold: only the matches scoring at least it.
  std::vector<float> scores;
  for (const auto& m : session.result()->pointMatches) scores.push_back(m.score);
  std::sort(scores.begin(), scores.end());
  const float median = scores[scores.size() / 2];
  config.matchFilter = pare::ui::MatchFilter::All;
  config.minMatchScore = median;
  session.setViewConfig(config);
  const auto expected = static_cast<std::size_t>(
      scores.end() - std::lower_bound(scores.begin(), scores.end(), median));
  QCOMPARE(binder->pointMatchLines().size(), expected);
  // Clicking a drawn line names it in the status bar; clicking beside every line does not.
  auto* view = window_->findChild<pare::ui::CloudView*>();
  auto* status = window_->findChild<QLabel*>(QStringLiteral("registrationResult"));
  (void)view->grabFramebuffer();  // the frame the user clicks on (camera clipping range set)
  const pare::ui::MatchLine line = binder->pointMatchLines().front();
  const auto a = view->projectToWidget(view->viewFromSource() * line.source.cast<double>());
  const auto b = view->projectToWidget(line.target.cast<double>());
  QVERIFY(a && b);
  const QPoint middle = ((*a + *b) / 2.0).toPoint();
  const auto clicked = binder->matchLineAt(middle);
  QVERIFY(clicked.has_value());
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, middle);
  QVERIFY2(status->text() == binder->matchLineText(*clicked), qPrintable(status->text()));
  QVERIFY(status->text().startsWith(QStringLiteral("match #")));
  status->clear();
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, QPoint(2, 2));
  QVERIFY2(status->text().isEmpty(), qPrintable(status->text()));
}

void TestInspection::chosenPoseIsPinnedOnScreen() {
  loadSample();
  runAndWait("fpfh");
  pare::ui::Session& session = window_->session();
  const int count = static_cast<int>(session.result()->hypotheses.size());
  QVERIFY(count > 5);
  // Accept the hypothesis with the fewest inliers: sorted by support it would be last.
  int weakest = 0;
  for (int i = 1; i < count; ++i) {
    if (session.result()->hypotheses[static_cast<std::size_t>(i)].numInliers <
        session.result()->hypotheses[static_cast<std::size_t>(weakest)].numInliers)
      weakest = i;
  }
  QVERIFY(session.acceptHypothesis(weakest));
  auto* table = window_->findChild<QTableView*>(QStringLiteral("hypothesisTable"));
  QVERIFY(table != nullptr);
  QCOMPARE(
      table->model()->index(0, 0).data(pare::ui::HypothesisTableModel::kHypothesisRole).toInt(),
      weakest);
  // On screen: the first row has the chosen background, the second does not.
  QTest::qWait(50);
  const QImage shot = table->viewport()->grab().toImage().convertToFormat(QImage::Format_RGB32);
  const int rowHeight = table->rowHeight(0);
  const auto chosenPixels = [&shot](int y0, int y1) {
    int n = 0;
    for (int y = y0; y < y1 && y < shot.height(); ++y) {
      for (int x = 0; x < shot.width(); ++x) {
        const QRgb p = shot.pixel(x, y);
        const auto* c = pare::ui::HypothesisTableModel::kChosenBackground;
        n += (std::abs(qRed(p) - c[0]) < 6 && std::abs(qGreen(p) - c[1]) < 6 &&
              std::abs(qBlue(p) - c[2]) < 6)
                 ? 1
                 : 0;
      }
    }
    return n;
  };
  const int first = chosenPixels(0, rowHeight);
  const int second = chosenPixels(rowHeight + 1, 2 * rowHeight);
  qInfo("chosen background: %d px in row 1, %d px in row 2", first, second);
  QVERIFY(first > 10 * rowHeight);
  QCOMPARE(second, 0);
}

void TestInspection::hypothesisSortSurvivesANewRun() {
  loadSample();
  runAndWait("fpfh");
  auto* table = window_->findChild<QTableView*>(QStringLiteral("hypothesisTable"));
  // Default: by group support, descending.
  QCOMPARE(table->horizontalHeader()->sortIndicatorSection(),
           int(pare::ui::HypothesisTableModel::Support));
  QCOMPARE(table->horizontalHeader()->sortIndicatorOrder(), Qt::DescendingOrder);
  table->sortByColumn(pare::ui::HypothesisTableModel::Inliers, Qt::AscendingOrder);
  runAndWait("fpfh");
  QCOMPARE(table->horizontalHeader()->sortIndicatorSection(),
           int(pare::ui::HypothesisTableModel::Inliers));
  // The rows follow it: ascending inliers after the pinned row (none pinned: the pose is refined).
  int last = -1;
  for (int row = 0; row < table->model()->rowCount(); ++row) {
    if (table->model()->index(row, 0).data(pare::ui::HypothesisTableModel::kChosenRole).toBool())
      continue;
    const int inliers =
        table->model()->index(row, pare::ui::HypothesisTableModel::Inliers).data().toInt();
    QVERIFY(inliers >= last);
    last = inliers;
  }
}

void TestInspection::homeViewFollowsTheDataFrame() {
  using pare::ui::detail::homeDirection;
  std::mt19937 rng(3);  // fixed seed
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  // Points at origin + a * u + b * v + c * w, a, b, c uniform in [0, 1].
  const auto box = [&](const Eigen::Vector3f& origin, const Eigen::Vector3f& u,
                       const Eigen::Vector3f& v, const Eigen::Vector3f& w) {
    pare::PointCloud cloud;
    for (int i = 0; i < 5000; ++i) {
      cloud.points.push_back(origin + unit(rng) * u + unit(rng) * v + unit(rng) * w);
    }
    return cloud;
  };
  const auto expect = [](const pare::PointCloud& cloud, const Eigen::Vector3d& forward,
                         const Eigen::Vector3d& up, const char* what) {
    const auto home = homeDirection(cloud);
    QVERIFY2(home.forward.isApprox(forward, 0.05) && home.up.isApprox(up, 0.05),
             qPrintable(QStringLiteral("%1: forward %2 %3 %4, up %5 %6 %7")
                            .arg(QLatin1String(what))
                            .arg(home.forward.x(), 0, 'f', 2)
                            .arg(home.forward.y(), 0, 'f', 2)
                            .arg(home.forward.z(), 0, 'f', 2)
                            .arg(home.up.x(), 0, 'f', 2)
                            .arg(home.up.y(), 0, 'f', 2)
                            .arg(home.up.z(), 0, 'f', 2)));
    QVERIFY(std::abs(home.forward.dot(home.up)) < 1e-9);
  };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  // A room seen by an RGB-D camera: in front of it, the camera's own view.
  expect(box({-2, -1.5f, 1}, {4, 0, 0}, {0, 3, 0}, {0, 0, 3}), z, -y, "room");
  // A floor in that frame would be edge-on from the camera: seen from above (camera y is down).
  expect(box({-2, 1.4f, 1}, {4, 0, 0}, {0, 0.05f, 0}, {0, 0, 3}), y, x, "floor");
  // A LiDAR sweep (z up, sensor above the ground): from above.
  expect(box({-20, -10, -1.7f}, {40, 0, 0}, {0, 20, 0}, {0, 0, 3}), -z, y, "lidar");
  // A scanned object about the origin: the front view, y up.
  expect(box({-0.05f, -0.07f, -0.04f}, {0.1f, 0, 0}, {0, 0.15f, 0}, {0, 0, 0.08f}), -z, y,
         "object");
  // A flat object standing in the y-z plane, 0.3 m in front of the origin: face-on, y up.
  expect(box({0.29f, -0.5f, -0.5f}, {0.02f, 0, 0}, {0, 1, 0}, {0, 0, 1}), x, y, "panel");
  // Georeferenced: from above whatever the shape.
  pare::PointCloud geo = box({-5, -5, 0}, {10, 0, 0}, {0, 0, 10}, {0, 10, 0});
  geo.origin = Eigen::Vector3d(500000.0, 4100000.0, 300.0);
  expect(geo, -z, y, "georeferenced");
  // Too few points to say: the camera convention.
  expect(pare::PointCloud{}, z, -y, "empty");
}

int main(int argc, char** argv) {
  pare::ui::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  TestInspection test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_inspection.moc"
