// The hypothesis browser's model: rows, columns, sorting through a QSortFilterProxyModel,
// RE/TE against ground truth, accepting a hypothesis.

#include <pare/eval/metrics.hpp>
#include <pare/widgets/hypothesis_table_model.hpp>
#include <pare/widgets/session.hpp>

#include <QApplication>
#include <QSignalSpy>
#include <QSortFilterProxyModel>
#include <QUndoStack>

#include "test_support.hpp"

namespace {

using Model = pare::ui::HypothesisTableModel;

Eigen::Isometry3d pose(double angleDeg, double tx) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(angleDeg * M_PI / 180.0, Eigen::Vector3d::UnitY()));
  T.pretranslate(Eigen::Vector3d(tx, 0.2, -0.1));
  return T;
}

/// Four hypotheses (inliers 50, 200, 120, 10); the winner is #1.
pare::RegistrationResult fourHypotheses() {
  pare::RegistrationResult result;
  result.engine = "fpfh";
  const double angles[] = {10.0, 0.0, 0.5, 90.0};
  const int inliers[] = {50, 200, 120, 10};
  for (int i = 0; i < 4; ++i) {
    pare::Hypothesis h;
    h.T_target_source = pose(angles[i], 0.05 * i);
    h.numInliers = inliers[i];
    h.fromMatches = {3 * i, 3 * i + 1, 3 * i + 2};
    result.hypotheses.push_back(h);
  }
  result.pointMatches.resize(12);
  result.winningHypothesis = 1;
  result.T_target_source = result.hypotheses[1].T_target_source;
  result.numInliers = 200;
  return result;
}

QVariant cell(const QAbstractItemModel& model, int row, int column, int role = Qt::DisplayRole) {
  return model.index(row, column).data(role);
}

}  // namespace

class TestHypothesisTableModel : public QObject {
  Q_OBJECT

private Q_SLOTS:
  void init();
  void cleanup();
  void emptyWithoutResult();
  void oneRowPerHypothesis();
  void sortsByInliersThroughProxy();
  void errorColumnsNeedGroundTruth();
  void errorColumnsSortNumerically();
  void acceptMakesHypothesisTheAlignment();
  void invalidAcceptIsRejected();
  void previewDoesNotChangeAlignment();
  void chosenPoseIsPinnedOnTop();
  void groupsFollowTheDataScale();
  void abTogglesBetweenChosenAndPreview();

private:
  std::unique_ptr<pare::ui::Session> session_;
  std::unique_ptr<Model> model_;
};

void TestHypothesisTableModel::init() {
  session_ = std::make_unique<pare::ui::Session>();
  model_ = std::make_unique<Model>(*session_);
}

void TestHypothesisTableModel::cleanup() {
  model_.reset();
  session_.reset();
}

void TestHypothesisTableModel::emptyWithoutResult() {
  QCOMPARE(model_->rowCount(), 0);
  QCOMPARE(model_->columnCount(), int(Model::ColumnCount));
  QCOMPARE(model_->headerData(Model::Inliers, Qt::Horizontal, Qt::DisplayRole).toString(),
           QStringLiteral("Inliers"));
}

void TestHypothesisTableModel::oneRowPerHypothesis() {
  QSignalSpy reset(model_.get(), &QAbstractItemModel::modelReset);
  session_->applyEngineResult(fourHypotheses());
  QCOMPARE(reset.count(), 1);
  QCOMPARE(model_->rowCount(), 4);
  QCOMPARE(cell(*model_, 2, Model::Inliers).toInt(), 120);
  // The seed matches themselves: score and residual under the hypothesis, one per match.
  QCOMPARE(cell(*model_, 2, Model::FromMatches).toString().count(QStringLiteral("score ")), 3);
  QVERIFY(cell(*model_, 1, Model::Id).toString().startsWith(QStringLiteral("1")));
  QVERIFY(cell(*model_, 1, Model::Id, Qt::FontRole).value<QFont>().bold());  // the winner
  QVERIFY(!cell(*model_, 0, Model::Id, Qt::FontRole).value<QFont>().bold());
  // Hypotheses 0, 1 and 2 (10, 0 and 0.5 deg, 5-10 cm apart) are one group (15 deg, 3x the
  // 0.1 m radius), the most supported; 3 (90 deg) is another.
  QCOMPARE(cell(*model_, 1, Model::Pose).toString(), QStringLiteral("G1"));
  QCOMPARE(cell(*model_, 2, Model::Pose).toString(), QStringLiteral("G1"));
  QCOMPARE(cell(*model_, 0, Model::Pose).toString(), QStringLiteral("G1"));
  QCOMPARE(cell(*model_, 3, Model::Pose).toString(), QStringLiteral("G2"));
  QCOMPARE(cell(*model_, 1, Model::Support).toLongLong(), 370LL);
  // The chosen pose (the winner's) is 0 from itself.
  QCOMPARE(cell(*model_, 1, Model::FromChosenDeg).toString(), QStringLiteral("0.00"));
  QVERIFY(cell(*model_, 1, Model::Id).toString().contains(QStringLiteral("chosen")));
  QCOMPARE(cell(*model_, 3, Model::Id, Model::kHypothesisRole).toInt(), 3);
}

void TestHypothesisTableModel::sortsByInliersThroughProxy() {
  session_->applyEngineResult(fourHypotheses());
  QSortFilterProxyModel proxy;
  proxy.setSourceModel(model_.get());
  proxy.setSortRole(Model::kSortRole);
  proxy.sort(Model::Inliers, Qt::DescendingOrder);
  QList<int> order;
  for (int row = 0; row < proxy.rowCount(); ++row) {
    order << cell(proxy, row, Model::Id, Model::kHypothesisRole).toInt();
  }
  QCOMPARE(order, (QList<int>{1, 2, 0, 3}));
  proxy.sort(Model::Id, Qt::AscendingOrder);
  QCOMPARE(cell(proxy, 3, Model::Id, Model::kHypothesisRole).toInt(), 3);
}

void TestHypothesisTableModel::errorColumnsNeedGroundTruth() {
  session_->applyEngineResult(fourHypotheses());
  QVERIFY(!model_->hasErrors());
  QVERIFY(cell(*model_, 0, Model::RotationError).toString().isEmpty());
  QVERIFY(cell(*model_, 0, Model::TranslationError).toString().isEmpty());
  const Eigen::Isometry3d T_gt = pose(0.0, 0.05);  // hypothesis 1 exactly
  session_->setGroundTruth(T_gt);
  QVERIFY(model_->hasErrors());
  QCOMPARE(cell(*model_, 1, Model::RotationError).toString(), QStringLiteral("0.00"));
  QCOMPARE(cell(*model_, 1, Model::TranslationError).toString(), QStringLiteral("0.000"));
  const auto& h0 = session_->result()->hypotheses[0].T_target_source;
  const double re0 = pare::eval::rotationErrorDeg(T_gt.rotation(), h0.rotation());
  const double te0 = pare::eval::translationError(T_gt.translation(), h0.translation());
  QCOMPARE(cell(*model_, 0, Model::RotationError, Model::kSortRole).toDouble(), re0);
  QCOMPARE(cell(*model_, 0, Model::TranslationError, Model::kSortRole).toDouble(), te0);
  QCOMPARE(cell(*model_, 0, Model::RotationError).toString(), QString::number(re0, 'f', 2));
  session_->setGroundTruth(std::nullopt);
  QVERIFY(!model_->hasErrors());
}

void TestHypothesisTableModel::errorColumnsSortNumerically() {
  session_->applyEngineResult(fourHypotheses());
  session_->setGroundTruth(pose(0.0, 0.05));
  QSortFilterProxyModel proxy;
  proxy.setSourceModel(model_.get());
  proxy.setSortRole(Model::kSortRole);
  proxy.sort(Model::RotationError, Qt::AscendingOrder);  // 0, 0.5, 10, 90 deg
  QList<int> order;
  for (int row = 0; row < proxy.rowCount(); ++row) {
    order << cell(proxy, row, Model::Id, Model::kHypothesisRole).toInt();
  }
  QCOMPARE(order, (QList<int>{1, 2, 0, 3}));
}

void TestHypothesisTableModel::acceptMakesHypothesisTheAlignment() {
  session_->applyEngineResult(fourHypotheses());
  QSignalSpy changed(model_.get(), &QAbstractItemModel::dataChanged);
  QVERIFY(session_->acceptHypothesis(2));
  QCOMPARE(session_->alignment().matrix(),
           session_->result()->hypotheses[2].T_target_source.matrix());
  QCOMPARE(session_->state().acceptedHypothesis, 2);
  QVERIFY(cell(*model_, 2, Model::Id, Model::kChosenRole).toBool());
  QVERIFY(!cell(*model_, 1, Model::Id, Model::kChosenRole).toBool());
  QVERIFY(cell(*model_, 2, Model::Id, Qt::FontRole).value<QFont>().bold());
  QVERIFY(!cell(*model_, 1, Model::Id, Qt::FontRole).value<QFont>().bold());
  QVERIFY(!cell(*model_, 2, Model::Id, Qt::CheckStateRole).isValid());  // no check column
  QVERIFY(changed.count() >= 1);
  QCOMPARE(session_->undoStack().count(), 2);  // engine result, accept
  QCOMPARE(session_->undoStack().undoText(), QStringLiteral("accept hypothesis #2"));
}

void TestHypothesisTableModel::invalidAcceptIsRejected() {
  QVERIFY(!session_->acceptHypothesis(0));  // no result
  session_->applyEngineResult(fourHypotheses());
  QVERIFY(!session_->acceptHypothesis(-1));
  QVERIFY(!session_->acceptHypothesis(4));
  QCOMPARE(session_->undoStack().count(), 1);
}

void TestHypothesisTableModel::previewDoesNotChangeAlignment() {
  session_->applyEngineResult(fourHypotheses());
  const Eigen::Matrix4d before = session_->alignment().matrix();
  session_->setPreviewHypothesis(3);
  QCOMPARE(session_->previewHypothesis(), 3);
  QCOMPARE(session_->displayedPose().matrix(),
           session_->result()->hypotheses[3].T_target_source.matrix());
  QCOMPARE(session_->alignment().matrix(), before);
  QCOMPARE(session_->focusHypothesis(), 3);
  QCOMPARE(session_->undoStack().count(), 1);
  session_->setPreviewHypothesis(-1);
  QCOMPARE(session_->displayedPose().matrix(), before);
  QCOMPARE(session_->focusHypothesis(), 1);  // the winner
}

void TestHypothesisTableModel::chosenPoseIsPinnedOnTop() {
  session_->applyEngineResult(fourHypotheses());
  QVERIFY(session_->acceptHypothesis(3));  // the least supported
  pare::ui::HypothesisSortProxy proxy;
  proxy.setSourceModel(model_.get());
  proxy.setSortRole(Model::kSortRole);
  for (const Qt::SortOrder order : {Qt::DescendingOrder, Qt::AscendingOrder}) {
    for (const int column : {int(Model::Support), int(Model::Inliers), int(Model::Id)}) {
      proxy.sort(column, order);
      QCOMPARE(cell(proxy, 0, Model::Id, Model::kHypothesisRole).toInt(), 3);
    }
  }
  proxy.sort(Model::Support, Qt::DescendingOrder);
  QList<int> order;
  for (int row = 0; row < proxy.rowCount(); ++row) {
    order << cell(proxy, row, Model::Id, Model::kHypothesisRole).toInt();
  }
  QCOMPARE(order, (QList<int>{3, 1, 2, 0}));  // then by group support, then own inliers
  // Back to the result: the winner is chosen and pinned.
  session_->undoStack().undo();
  QCOMPARE(cell(proxy, 0, Model::Id, Model::kHypothesisRole).toInt(), 1);
}

void TestHypothesisTableModel::groupsFollowTheDataScale() {
  session_->applyEngineResult(fourHypotheses());
  QCOMPARE(session_->poseGroups().size(), std::size_t{2});
  // A 1 cm radius (an object): 3 cm of translation apart is no longer the same answer.
  pare::ui::ViewConfig view = session_->viewConfig();
  view.inlierRadius = 0.01;
  QSignalSpy groups(session_.get(), &pare::ui::Session::groupsChanged);
  session_->setViewConfig(view);
  QCOMPARE(groups.count(), 1);
  QCOMPARE(session_->poseGroups().size(), std::size_t{4});
  QCOMPARE(cell(*model_, 2, Model::Pose).toString(), QStringLiteral("G2"));
}

void TestHypothesisTableModel::abTogglesBetweenChosenAndPreview() {
  session_->applyEngineResult(fourHypotheses());
  QVERIFY(!session_->togglePreview());  // nothing previewed yet
  session_->setPreviewHypothesis(3);
  QVERIFY(session_->togglePreview());
  QCOMPARE(session_->previewHypothesis(), -1);
  QCOMPARE(session_->displayedPose().matrix(), session_->alignment().matrix());
  QVERIFY(session_->togglePreview());
  QCOMPARE(session_->previewHypothesis(), 3);
  QCOMPARE(session_->undoStack().count(), 1);  // never touches the history
}

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
    qputenv("QT_QPA_PLATFORM", "offscreen");  // no drawing here: any platform will do
  }
  QApplication app(argc, argv);
  TestHypothesisTableModel test;
  return QTest::qExec(&test, argc, argv);
}

#include "tst_hypothesis_table_model.moc"
