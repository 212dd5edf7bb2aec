// Manual alignment from picked point pairs: the pair model (alternation, replacement, removal,
// too few / collinear pairs, exact recovery), picking on the real view (projection round trip,
// real mouse clicks under xvfb-run) and the whole flow on the sample pair against its ground
// truth, including Align + ICP.

#include <pare/engines/icp.hpp>
#include <pare/geometry/kdtree.hpp>
#include <pare/io/transform_io.hpp>
#include <pare/widgets/cloud_view.hpp>
#include <pare/widgets/main_window.hpp>
#include <pare/widgets/model/point_pairs.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QApplication>
#include <QCheckBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QUndoStack>

#include <algorithm>
#include <memory>
#include <vector>

#include "test_support.hpp"
#include "workbench_fixture.hpp"

using pare::test::samplePath;

using pare::ui::PickedCloud;
using pare::ui::PickedPoint;
using pare::ui::PointPairs;

namespace {

PickedPoint at(PickedCloud cloud, float x, float y, float z, int index = 0) {
  return {cloud, index, Eigen::Vector3f(x, y, z)};
}

}  // namespace

class TestPointPairs : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void picksAlternateIntoPairs() {
    PointPairs pairs;
    pairs.add(at(PickedCloud::Source, 0, 0, 0, 1));
    pairs.add(at(PickedCloud::Source, 1, 0, 0, 2));  // replaces the pending source pick
    QCOMPARE(pairs.pending()->index, 2);
    pairs.add(at(PickedCloud::Target, 5, 0, 0, 7));
    QCOMPARE(pairs.pairs().size(), std::size_t{1});
    QCOMPARE(pairs.pairs()[0].source.index, 2);
    QCOMPARE(pairs.pairs()[0].target.index, 7);
    QVERIFY(!pairs.pending());
    pairs.add(at(PickedCloud::Target, 6, 0, 0, 8));  // target first works too
    pairs.add(at(PickedCloud::Source, 2, 0, 0, 3));
    QCOMPARE(pairs.pairs()[1].source.index, 3);
    QCOMPARE(pairs.pairs()[1].target.index, 8);
    pairs.add(at(PickedCloud::Source, 9, 9, 9, 4));
    pairs.removeLast();  // the pending pick goes first
    QCOMPARE(pairs.pairs().size(), std::size_t{2});
    QVERIFY(!pairs.pending());
    pairs.removeLast();
    QCOMPARE(pairs.pairs().size(), std::size_t{1});
    pairs.clear();
    QVERIFY(pairs.pairs().empty());
  }

  void solveNeedsThreeNonCollinearPairs() {
    PointPairs pairs;
    const Eigen::Isometry3d T = pare::test::knownTransform();
    const auto pair = [&](float x, float y, float z) {
      const Eigen::Vector3f s(x, y, z);
      pairs.add(at(PickedCloud::Source, x, y, z));
      pairs.add({PickedCloud::Target, 0, (T * s.cast<double>()).cast<float>()});
    };
    pair(0, 0, 0);
    pair(1, 0, 0);
    QVERIFY(!pairs.solve().T_target_source);
    QVERIFY(QString::fromStdString(pairs.solve().problem).contains(QStringLiteral("at least 3")));
    pair(2, 0, 0);  // on the line through the first two
    QVERIFY(!pairs.solve().T_target_source);
    QVERIFY(QString::fromStdString(pairs.solve().problem).contains(QStringLiteral("line")));
    pair(0.5f, 1.5f, 0.2f);
    const auto a = pairs.solve();
    QVERIFY(a.T_target_source.has_value());
    PARE_EXPECT_POSE_NEAR(T, *a.T_target_source, 1e-4, 1e-5);
    QCOMPARE(a.residuals.size(), std::size_t{4});
    QVERIFY(a.rmse < 1e-5);
  }

  void init() {
    window_ = std::make_unique<pare::ui::MainWindow>();
    window_->setErrorDialogsEnabled(false);
    window_->resize(1280, 800);
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    window_->loadSource(samplePath("src.npy"));
    window_->loadTarget(samplePath("ref.npy"));
    window_->loadGroundTruth(samplePath("gt.npy"));
    T_gt_ = pare::io::readTransform(samplePath("gt.npy").toStdString());
  }
  void cleanup() { window_.reset(); }

  void pickedPairsAlignTheSample() {
    auto* checkbox = window_->findChild<QCheckBox*>(QStringLiteral("pickPairs"));
    checkbox->setChecked(true);
    QCOMPARE(window_->session().viewConfig().mode, pare::ui::ViewMode::SideBySide);
    QTest::qWait(50);
    pare::ui::CloudView& view = window_->cloudView();
    view.resetView();
    QTest::qWait(50);
    const pare::PointCloud& tgt = *window_->session().target();
    const pare::KdTree targetTree(tgt.points);
    int made = 0;
    // As a user would: click spots spread over the source (at least 40 cm apart), see which
    // point was picked, find its partner on the target (ground truth, nearest target point) and
    // click where that is drawn. Spots whose partner is hidden or outside the overlap are skipped.
    std::vector<Eigen::Vector3f> chosen;
    for (int y = 8; y < view.height() && made < 6; y += 9) {
      for (int x = 8; x < view.width() && made < 6; x += 9) {
        const QPoint spot(x, y);
        const auto s = view.pick(spot, 2.0);
        if (!s || s->cloud != PickedCloud::Source) continue;
        if (std::any_of(chosen.begin(), chosen.end(),
                        [&](const Eigen::Vector3f& c) { return (c - s->position).norm() < 0.4f; }))
          continue;
        const auto [j, d2] = targetTree.nearest((T_gt_ * s->position.cast<double>()).cast<float>());
        if (d2 > 0.02f * 0.02f) continue;  // no partner within 2 cm: outside the overlap
        const Eigen::Vector3f partner = tgt.points[static_cast<std::size_t>(j)];
        const auto there = view.projectToWidget(partner.cast<double>());
        if (!there) continue;
        const auto t = view.pick(there->toPoint());
        if (!t || t->cloud != PickedCloud::Target || (t->position - partner).norm() > 0.03f)
          continue;
        QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, spot);
        QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, there->toPoint());
        chosen.push_back(s->position);
        ++made;
      }
    }
    const auto* table = window_->findChild<QTableWidget*>(QStringLiteral("pairTable"));
    QVERIFY2(made >= 4, qPrintable(QStringLiteral("only %1 visible pairs").arg(made)));
    QCOMPARE(table->rowCount(), made);
    QCOMPARE(window_->cloudView().pickMarkerCount(), std::size_t(2 * made));
    // Each marker carries its pair's number: 1 1 2 2 3 3 ...
    const std::vector<QString> labels = window_->cloudView().pickLabels();
    QCOMPARE(labels.size(), std::size_t(2 * made));
    for (int k = 0; k < 2 * made; ++k) {
      QCOMPARE(labels[static_cast<std::size_t>(k)], QString::number(k / 2 + 1));
    }
    auto* align = window_->findChild<QPushButton*>(QStringLiteral("alignFromPairs"));
    QVERIFY(align->isEnabled());
    const int before = window_->session().undoStack().count();
    align->click();
    QCOMPARE(window_->session().undoStack().count(), before + 1);
    QVERIFY(window_->session().state().label.startsWith(QStringLiteral("manual:")));
    // Each pick is off by up to ~2 cm (nearest point) + 3 cm (what was under the cursor): a
    // coarse start, which is what ICP is for.
    PARE_EXPECT_POSE_NEAR(T_gt_, window_->session().alignment(), 4.0, 0.10);
    // Align + ICP refines from there into the same optimum as ICP started at the ground truth
    // (on this pair that optimum is itself 1.6 deg / 0.12 m from the provided ground truth).
    QSignalSpy ended(window_.get(), &pare::ui::MainWindow::registrationEnded);
    window_->findChild<QPushButton*>(QStringLiteral("alignFromPairsIcp"))->click();
    QVERIFY(ended.wait(120000));
    QCOMPARE(window_->lastResult()->engine, std::string("icp"));
    pare::RegistrationInput fromTruth;
    fromTruth.source = window_->session().source();
    fromTruth.target = window_->session().target();
    fromTruth.T_initial = T_gt_;
    const auto icpOptimum =
        pare::IcpEngine(pare::ui::icpConfig(window_->session().engineSettings()))
            .run(fromTruth)
            .T_target_source;
    PARE_EXPECT_POSE_NEAR(icpOptimum, window_->session().alignment(), 0.3, 0.01);
    QCOMPARE(window_->session().undoStack().count(), before + 3);
  }

  void clickingEmptySpacePicksNothing() {
    window_->findChild<QCheckBox*>(QStringLiteral("pickPairs"))->setChecked(true);
    QTest::qWait(50);
    pare::ui::CloudView& view = window_->cloudView();
    QVERIFY(!view.pick(QPoint(2, 2)));  // the corner shows background
    QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, QPoint(2, 2));
    QVERIFY(window_->findChild<QLabel*>(QStringLiteral("pairStatus"))
                ->text()
                .contains(QStringLiteral("No point")));
    QVERIFY(!window_->findChild<QPushButton*>(QStringLiteral("alignFromPairs"))->isEnabled());
    // With picking off, clicks do not pick.
    window_->findChild<QCheckBox*>(QStringLiteral("pickPairs"))->setChecked(false);
    const auto centre = view.rect().center();
    QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, centre);
    QCOMPARE(window_->findChild<QTableWidget*>(QStringLiteral("pairTable"))->rowCount(), 0);
    QVERIFY(window_->cloudView().pickMarkerCount() == 0);
  }

private:
  std::unique_ptr<pare::ui::MainWindow> window_;
  Eigen::Isometry3d T_gt_ = Eigen::Isometry3d::Identity();
};

int main(int argc, char** argv) {
  pare::ui::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  TestPointPairs test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_point_pairs.moc"
