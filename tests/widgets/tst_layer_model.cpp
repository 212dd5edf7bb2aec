// The layer legend model: which layers are listed (empty ones hidden), toggling visibility,
// legend texts (ground truth vs estimate).

#include <pare/widgets/layer_model.hpp>
#include <pare/widgets/session.hpp>

#include <QApplication>
#include <QColor>
#include <QSignalSpy>
#include <QUndoStack>

#include <memory>

#include "test_support.hpp"

namespace {

using pare::ui::LayerId;
using pare::ui::LayerModel;

std::shared_ptr<const pare::PointCloud> cloudOf(int n) {
  auto cloud = std::make_shared<pare::PointCloud>();
  for (int i = 0; i < n; ++i) {
    cloud->points.emplace_back(0.01f * static_cast<float>(i), 0.0f, 0.0f);
  }
  return cloud;
}

/// Three point matches, the first two exact under identity; one hypothesis built from #0.
pare::RegistrationResult classicalResult() {
  pare::RegistrationResult r;
  r.engine = "fpfh";
  r.pointMatches = {{{0, 0, 0}, {0, 0, 0}, 1.0f, -1},
                    {{1, 0, 0}, {1, 0, 0}, 1.0f, -1},
                    {{0, 0, 0}, {5, 0, 0}, 1.0f, -1}};
  pare::Hypothesis h;
  h.numInliers = 2;
  h.fromMatches = {0};
  r.hypotheses = {h};
  r.winningHypothesis = 0;
  return r;
}

/// Like a learned engine: superpoints and superpoint matches as well.
pare::RegistrationResult learnedResult() {
  pare::RegistrationResult r = classicalResult();
  r.engine = "parenet";
  r.sourceSuperpoints = {{0, 0, 0}, {1, 0, 0}};
  r.targetSuperpoints = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  r.superpointMatches = {{0, 0, 0.9f}, {1, 1, 0.4f}};
  return r;
}

QList<LayerId> listed(const LayerModel& model) {
  QList<LayerId> ids;
  for (int row = 0; row < model.rowCount(); ++row) {
    ids << static_cast<LayerId>(model.index(row).data(LayerModel::kLayerRole).toInt());
  }
  return ids;
}

}  // namespace

class TestLayerModel : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void init();
  void cleanup();
  void nothingListedForAnEmptySession();
  void cloudsAreListedWithCounts();
  void classicalEngineHidesSuperpointLayers();
  void learnedEngineShowsSuperpointLayers();
  void togglingChangesTheViewConfig();
  void hiddenLayerKeepsItsWish();
  void legendNamesTheReferenceTransform();
  void hypothesisLayerCountsInliersAndSeeds();

private:
  std::unique_ptr<pare::ui::Session> session_;
  std::unique_ptr<LayerModel> model_;
};

void TestLayerModel::init() {
  session_ = std::make_unique<pare::ui::Session>();
  model_ = std::make_unique<LayerModel>(*session_);
}

void TestLayerModel::cleanup() {
  model_.reset();
  session_.reset();
}

void TestLayerModel::nothingListedForAnEmptySession() { QCOMPARE(model_->rowCount(), 0); }

void TestLayerModel::cloudsAreListedWithCounts() {
  session_->setSource(cloudOf(5), QStringLiteral("s.ply"));
  QCOMPARE(listed(*model_), (QList<LayerId>{LayerId::SourcePoints}));
  session_->setTarget(cloudOf(7), QStringLiteral("t.ply"));
  QCOMPARE(listed(*model_), (QList<LayerId>{LayerId::SourcePoints, LayerId::TargetPoints}));
  QCOMPARE(model_->itemCount(LayerId::TargetPoints), std::size_t{7});
  QCOMPARE(model_->index(1).data().toString(), QStringLiteral("Target points (7)"));
  QCOMPARE(model_->index(0).data(Qt::CheckStateRole).toInt(), int(Qt::Checked));
  QVERIFY(model_->index(0).data(Qt::DecorationRole).value<QColor>().isValid());
  QVERIFY(model_->flags(model_->index(0)) & Qt::ItemIsUserCheckable);
}

void TestLayerModel::classicalEngineHidesSuperpointLayers() {
  session_->setSource(cloudOf(5), {});
  session_->setTarget(cloudOf(7), {});
  session_->applyEngineResult(classicalResult());
  const QList<LayerId> expected{LayerId::SourcePoints, LayerId::TargetPoints, LayerId::PointMatches,
                                LayerId::HypothesisInliers};
  QCOMPARE(listed(*model_), expected);
  QVERIFY(!model_->isListed(LayerId::Superpoints));
  QVERIFY(!model_->isListed(LayerId::SuperpointMatches));
  QCOMPARE(model_->rowOf(LayerId::Superpoints), -1);
  QCOMPARE(model_->itemCount(LayerId::PointMatches), std::size_t{3});
  // Undo removes the result: its layers go away again.
  session_->undoStack().undo();
  QCOMPARE(listed(*model_), (QList<LayerId>{LayerId::SourcePoints, LayerId::TargetPoints}));
}

void TestLayerModel::learnedEngineShowsSuperpointLayers() {
  session_->applyEngineResult(learnedResult());
  QVERIFY(model_->isListed(LayerId::Superpoints));
  QCOMPARE(model_->itemCount(LayerId::Superpoints), std::size_t{5});
  QCOMPARE(model_->itemCount(LayerId::SuperpointMatches), std::size_t{2});
  QCOMPARE(model_->rowOf(LayerId::Superpoints), 0);  // the clouds are not loaded here
}

void TestLayerModel::togglingChangesTheViewConfig() {
  session_->setSource(cloudOf(5), {});
  session_->applyEngineResult(classicalResult());
  QSignalSpy configChanged(session_.get(), &pare::ui::Session::viewConfigChanged);
  QSignalSpy dataChanged(model_.get(), &QAbstractItemModel::dataChanged);
  const QModelIndex matches = model_->index(model_->rowOf(LayerId::PointMatches));
  QVERIFY(model_->setData(matches, Qt::Unchecked, Qt::CheckStateRole));
  QVERIFY(!session_->viewConfig().visible(LayerId::PointMatches));
  QCOMPARE(matches.data(Qt::CheckStateRole).toInt(), int(Qt::Unchecked));
  QCOMPARE(configChanged.count(), 1);
  QVERIFY(dataChanged.count() >= 1);
  model_->setLayerVisible(LayerId::PointMatches, true);
  QVERIFY(session_->viewConfig().visible(LayerId::PointMatches));
  QVERIFY(!model_->setData(matches, Qt::Unchecked, Qt::DisplayRole));  // only the check state
}

void TestLayerModel::hiddenLayerKeepsItsWish() {
  // Switch superpoints off while none exist; a later result with superpoints stays unchecked.
  model_->setLayerVisible(LayerId::Superpoints, false);
  session_->applyEngineResult(learnedResult());
  QCOMPARE(model_->index(model_->rowOf(LayerId::Superpoints)).data(Qt::CheckStateRole).toInt(),
           int(Qt::Unchecked));
}

void TestLayerModel::legendNamesTheReferenceTransform() {
  session_->applyEngineResult(classicalResult());
  QVERIFY(model_->legend(LayerId::PointMatches).contains(QStringLiteral("current estimate")));
  session_->setGroundTruth(Eigen::Isometry3d::Identity());
  QVERIFY(model_->legend(LayerId::PointMatches).contains(QStringLiteral("ground truth")));
  pare::ui::ViewConfig config = session_->viewConfig();
  config.inlierRadius = 0.25;
  session_->setViewConfig(config);
  QVERIFY2(model_->legend(LayerId::PointMatches).contains(QStringLiteral("r = 25.0 cm")),
           qPrintable(model_->legend(LayerId::PointMatches)));
}

void TestLayerModel::hypothesisLayerCountsInliersAndSeeds() {
  session_->applyEngineResult(classicalResult());
  // Identity hypothesis: matches 0 and 1 are inliers (r = 0.1 m); its seed #0 is one of them.
  QCOMPARE(model_->itemCount(LayerId::HypothesisInliers), std::size_t{2});
  pare::ui::ViewConfig config = session_->viewConfig();
  config.inlierRadius = 10.0;  // now all three are inliers
  session_->setViewConfig(config);
  QCOMPARE(model_->itemCount(LayerId::HypothesisInliers), std::size_t{3});
  // A seed that is not an inlier is still drawn (and counted).
  pare::RegistrationResult r = classicalResult();
  r.hypotheses[0].fromMatches = {2};
  config.inlierRadius = 0.1;
  session_->setViewConfig(config);
  session_->applyEngineResult(r);
  QCOMPARE(model_->itemCount(LayerId::HypothesisInliers), std::size_t{3});
}

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
  }
  QApplication app(argc, argv);
  TestLayerModel test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_layer_model.moc"
