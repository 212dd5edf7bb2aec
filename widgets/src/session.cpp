#include <pare/registration/input_check.hpp>
#include <pare/widgets/engine_settings.hpp>
#include <pare/widgets/session.hpp>

#include <QUndoCommand>
#include <QUndoStack>

#include <algorithm>
#include <functional>
#include <utility>

namespace pare::ui {

namespace {

/// One alignment change: redo applies the state after it, undo the state before it.
class AlignmentCommand final : public QUndoCommand {
public:
  using Apply = std::function<void(const AlignmentState&)>;
  AlignmentCommand(AlignmentState before, AlignmentState after, Apply apply)
      : QUndoCommand(after.label),
        before_(std::move(before)),
        after_(std::move(after)),
        apply_(std::move(apply)) {}

  void redo() override { apply_(after_); }
  void undo() override { apply_(before_); }
  /// Consecutive nudges are one history entry.
  [[nodiscard]] int id() const override { return nudge_ ? kNudgeId : -1; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* next = static_cast<const AlignmentCommand*>(other);
    after_ = next->after_;
    return true;
  }
  void setNudge() { nudge_ = true; }
  static constexpr int kNudgeId = 0x6e75;
  [[nodiscard]] const AlignmentState& after() const noexcept { return after_; }

private:
  AlignmentState before_;
  AlignmentState after_;
  Apply apply_;
  bool nudge_ = false;
};

bool hasTransform(RegistrationStatus status) {
  return status == RegistrationStatus::Ok || status == RegistrationStatus::NotConverged;
}

}  // namespace

struct Session::Data {
  std::shared_ptr<const PointCloud> source;
  std::shared_ptr<const PointCloud> target;
  QString sourcePath;
  QString targetPath;
  QString groundTruthPath;
  std::optional<Eigen::Isometry3d> T_gt;
  AlignmentState state;
  AlignmentState base;                                ///< the state before the first command
  std::shared_ptr<const RegistrationResult> partial;  ///< of the running job, shown over state
  int preview = -1;
  std::vector<eval::PoseCluster> clusters;
  std::optional<eval::PoseAmbiguity> ambiguity;
  eval::PoseClusterConfig clusterConfig;
  std::vector<eval::PoseCluster> groups;
  double groupedAtRadius = -1.0;
  int lastPreview = -1;
  ViewConfig viewConfig;
  EngineSettings engineSettings;
  QUndoStack* undo = nullptr;
};

Session::Session(QObject* parent) : QObject(parent), d_(std::make_unique<Data>()) {
  d_->undo = new QUndoStack(this);
  d_->base.label = QStringLiteral("initial");
  d_->state = d_->base;
}

Session::~Session() = default;

void Session::setSource(std::shared_ptr<const PointCloud> cloud, const QString& path) {
  d_->source = std::move(cloud);
  d_->sourcePath = path;
  resetHistory();
  followDataScale();
  Q_EMIT cloudsChanged();
  forgetGroundTruth();
}

void Session::setTarget(std::shared_ptr<const PointCloud> cloud, const QString& path) {
  d_->target = std::move(cloud);
  d_->targetPath = path;
  resetHistory();
  followDataScale();
  Q_EMIT cloudsChanged();
  forgetGroundTruth();
}

void Session::forgetGroundTruth() {
  // Ground truth belongs to a pair: with another cloud it would grade an unrelated pose.
  if (d_->T_gt) {
    setGroundTruth(std::nullopt);
  }
}

void Session::followDataScale() {
  // A new cloud is a new data set: a radius the user chose for the last one does not carry over.
  d_->viewConfig.inlierRadiusByUser = false;  // one viewConfigChanged below, for the radius
  fitRadiusToData();
}

void Session::fitRadiusToData() {
  ViewConfig view = d_->viewConfig;
  if (!view.inlierRadiusByUser && d_->source && d_->target && !d_->source->empty() &&
      !d_->target->empty()) {
    const FpfhRansacConfig fpfh = fpfhConfig(d_->engineSettings);
    double voxel = fpfh.voxelSize;
    try {
      if (fpfh.adaptVoxel) {
        voxel = adaptedVoxelSize(*d_->source, *d_->target, fpfh.voxelSize, fpfh.adaptMinPoints,
                                 fpfh.adaptMaxPoints);
      }
    } catch (const std::exception&) {
      // A cloud no voxel grid can hold (the Data tab says why): keep the configured voxel.
    }
    view.inlierRadius = 2.0 * voxel;
  }
  setViewConfig(view);
}

void Session::setGroundTruth(const std::optional<Eigen::Isometry3d>& T_gt, const QString& path) {
  d_->T_gt = T_gt;
  d_->groundTruthPath = T_gt ? path : QString();
  Q_EMIT groundTruthChanged();
}

const std::shared_ptr<const PointCloud>& Session::source() const noexcept { return d_->source; }
const std::shared_ptr<const PointCloud>& Session::target() const noexcept { return d_->target; }
const QString& Session::sourcePath() const noexcept { return d_->sourcePath; }
const QString& Session::targetPath() const noexcept { return d_->targetPath; }
const QString& Session::groundTruthPath() const noexcept { return d_->groundTruthPath; }
const std::optional<Eigen::Isometry3d>& Session::groundTruth() const noexcept { return d_->T_gt; }
bool Session::hasPair() const noexcept { return d_->source && d_->target; }

void Session::applyEngineResult(RegistrationResult result) {
  AlignmentState after;
  after.label = QStringLiteral("%1: %2").arg(QString::fromStdString(result.engine),
                                             QLatin1String(toString(result.status)));
  after.T_target_source =
      hasTransform(result.status) ? result.T_target_source : d_->state.T_target_source;
  const bool posed = hasTransform(result.status);
  after.result = std::make_shared<const RegistrationResult>(std::move(result));
  push(std::move(after));
  if (posed && !d_->viewConfig.colorModeByUser && d_->viewConfig.colorMode != ColorMode::Distance) {
    ViewConfig view = d_->viewConfig;
    view.colorMode = ColorMode::Distance;  // the picture that tells a right pose from a wrong one
    setViewConfig(view);
  }
}

bool Session::acceptHypothesis(int index) {
  const RegistrationResult* current = result();
  if (current == nullptr || index < 0 ||
      static_cast<std::size_t>(index) >= current->hypotheses.size()) {
    return false;
  }
  AlignmentState after = d_->state;
  after.T_target_source = current->hypotheses[static_cast<std::size_t>(index)].T_target_source;
  after.acceptedHypothesis = index;
  after.label = QStringLiteral("accept hypothesis #%1").arg(index);
  push(std::move(after));
  return true;
}

void Session::setManualAlignment(const Eigen::Isometry3d& T_target_source, const QString& label) {
  AlignmentState after = d_->state;
  after.T_target_source = T_target_source;
  after.acceptedHypothesis = -1;
  after.label = label;
  push(std::move(after));
}

void Session::nudgeAlignment(const Eigen::Isometry3d& delta) {
  AlignmentState after = d_->state;
  after.T_target_source = delta * displayedPose();
  after.acceptedHypothesis = -1;
  after.label = QStringLiteral("nudge");
  push(std::move(after), true);
}

void Session::push(AlignmentState after, bool nudge) {
  QUndoStack& undo = *d_->undo;
  if (undo.index() < undo.count()) {
    // A change after going back: the later entries stay reachable. The history goes on from its
    // newest entry with a step back to the state being changed, then the change.
    const AlignmentState current = d_->state;
    undo.setIndex(undo.count());  // pushing here would delete the later entries
    AlignmentState back = current;
    back.label = QStringLiteral("back to: %1").arg(current.label);
    undo.push(new AlignmentCommand(d_->state, std::move(back),
                                   [this](const AlignmentState& s) { applyState(s); }));
  }
  auto* command = new AlignmentCommand(d_->state, std::move(after),
                                       [this](const AlignmentState& s) { applyState(s); });
  if (nudge) command->setNudge();
  d_->undo->push(command);
}

void Session::recomputeClusters() {
  d_->clusters.clear();
  d_->ambiguity.reset();
  const RegistrationResult* shown = result();
  if (shown != nullptr && !shown->hypotheses.empty()) {
    d_->clusters = eval::clusterHypotheses(shown->hypotheses, d_->clusterConfig);
    d_->ambiguity = eval::findAmbiguity(d_->clusters, shown->winningHypothesis, d_->clusterConfig);
  }
  regroup();
}

void Session::regroup() {
  d_->groups.clear();
  d_->lastPreview = -1;
  d_->groupedAtRadius = d_->viewConfig.inlierRadius;
  const RegistrationResult* shown = result();
  if (shown != nullptr && !shown->hypotheses.empty()) {
    eval::PoseClusterConfig config;
    config.maxRotationDeg = 15.0;
    config.maxTranslation = 3.0 * d_->viewConfig.inlierRadius;
    d_->groups = eval::clusterHypotheses(shown->hypotheses, config);
  }
}

void Session::showPartialResult(std::shared_ptr<const RegistrationResult> partial) {
  const bool hadPreview = d_->preview >= 0;
  d_->partial = std::move(partial);
  d_->preview = -1;
  recomputeClusters();
  Q_EMIT resultChanged();
  if (hadPreview) {
    Q_EMIT previewChanged();
  }
}

void Session::clearPartialResult() {
  if (!d_->partial) {
    return;
  }
  d_->partial.reset();
  recomputeClusters();
  Q_EMIT resultChanged();
}

bool Session::showsPartialResult() const noexcept { return d_->partial != nullptr; }

void Session::applyState(const AlignmentState& state) {
  const bool newResult = state.result != d_->state.result || d_->partial != nullptr;
  const bool hadPreview = d_->preview >= 0;
  d_->state = state;
  d_->partial.reset();  // the job's partial result gives way to any real state
  d_->preview = -1;     // a change of the alignment ends any preview: the view shows the result
  if (newResult) {
    recomputeClusters();
    Q_EMIT resultChanged();
  }
  if (hadPreview) {
    Q_EMIT previewChanged();
  }
  Q_EMIT alignmentChanged();
}

void Session::resetHistory() {
  d_->undo->clear();
  d_->base = AlignmentState{};
  d_->base.label = QStringLiteral("initial");
  applyState(d_->base);
}

const AlignmentState& Session::state() const noexcept { return d_->state; }
const Eigen::Isometry3d& Session::alignment() const noexcept { return d_->state.T_target_source; }
const RegistrationResult* Session::result() const noexcept {
  return d_->partial ? d_->partial.get() : d_->state.result.get();
}
QUndoStack& Session::undoStack() noexcept { return *d_->undo; }
const QUndoStack& Session::undoStack() const noexcept { return *d_->undo; }

std::vector<HistoryEntry> Session::history() const {
  const auto entry = [](const AlignmentState& s) {
    return HistoryEntry{s.label, s.T_target_source, s.result, s.acceptedHypothesis};
  };
  std::vector<HistoryEntry> entries{entry(d_->base)};
  for (int i = 0; i < d_->undo->count(); ++i) {
    const auto* command = dynamic_cast<const AlignmentCommand*>(d_->undo->command(i));
    if (command != nullptr) {
      entries.push_back(entry(command->after()));
    }
  }
  return entries;
}

int Session::historyIndex() const { return d_->undo->index(); }

void Session::restoreHistory(const std::vector<HistoryEntry>& entries, int index) {
  d_->undo->clear();
  d_->base = AlignmentState{};
  const auto state = [](const HistoryEntry& e) {
    const bool valid = e.result && e.acceptedHypothesis >= 0 &&
                       static_cast<std::size_t>(e.acceptedHypothesis) < e.result->hypotheses.size();
    return AlignmentState{e.T_target_source, e.result, valid ? e.acceptedHypothesis : -1, e.label};
  };
  d_->base.label = QStringLiteral("initial");
  if (!entries.empty()) {
    d_->base = state(entries.front());
  }
  applyState(d_->base);
  for (std::size_t i = 1; i < entries.size(); ++i) {
    push(state(entries[i]));
  }
  d_->undo->setIndex(std::clamp(index, 0, d_->undo->count()));
}

void Session::setPreviewHypothesis(int index) {
  const RegistrationResult* current = result();
  const bool valid = current != nullptr && index >= 0 &&
                     static_cast<std::size_t>(index) < current->hypotheses.size();
  const int preview = valid ? index : -1;
  if (preview == d_->preview) {
    return;
  }
  d_->preview = preview;
  Q_EMIT previewChanged();
}

int Session::previewHypothesis() const noexcept { return d_->preview; }

Eigen::Isometry3d Session::displayedPose() const {
  if (d_->preview >= 0) {
    return result()->hypotheses[static_cast<std::size_t>(d_->preview)].T_target_source;
  }
  return d_->state.T_target_source;
}

int Session::focusHypothesis() const noexcept {
  if (d_->preview >= 0) {
    return d_->preview;
  }
  if (d_->state.acceptedHypothesis >= 0) {
    return d_->state.acceptedHypothesis;
  }
  const RegistrationResult* current = result();
  return current != nullptr ? current->winningHypothesis : -1;
}

const std::vector<eval::PoseCluster>& Session::poseClusters() const noexcept {
  return d_->clusters;
}
const std::optional<eval::PoseAmbiguity>& Session::ambiguity() const noexcept {
  return d_->ambiguity;
}
const eval::PoseClusterConfig& Session::clusterConfig() const noexcept { return d_->clusterConfig; }

const std::vector<eval::PoseCluster>& Session::poseGroups() const noexcept { return d_->groups; }

int Session::chosenHypothesis() const noexcept {
  if (d_->state.acceptedHypothesis >= 0) {
    return d_->state.acceptedHypothesis;
  }
  const RegistrationResult* current = result();
  if (current == nullptr || current->winningHypothesis < 0 ||
      static_cast<std::size_t>(current->winningHypothesis) >= current->hypotheses.size()) {
    return -1;
  }
  // The winner only while the alignment is its pose (a manual change or ICP moves it away).
  const Hypothesis& winner =
      current->hypotheses[static_cast<std::size_t>(current->winningHypothesis)];
  return winner.T_target_source.isApprox(d_->state.T_target_source, 1e-9)
             ? current->winningHypothesis
             : -1;
}

bool Session::togglePreview() {
  if (d_->preview >= 0) {
    d_->lastPreview = d_->preview;
    d_->preview = -1;
    Q_EMIT previewChanged();
    return true;
  }
  const int back = d_->lastPreview;
  const RegistrationResult* current = result();
  if (current == nullptr || back < 0 ||
      static_cast<std::size_t>(back) >= current->hypotheses.size()) {
    return false;
  }
  d_->preview = back;
  Q_EMIT previewChanged();
  return true;
}

int Session::runnerUpHypothesis() const {
  const RegistrationResult* current = result();
  return current != nullptr ? eval::runnerUpHypothesis(*current, d_->ambiguity, d_->clusters) : -1;
}

eval::Confidence Session::confidence() const {
  const RegistrationResult* current = result();
  return current != nullptr ? eval::estimateConfidence(*current, d_->ambiguity)
                            : eval::Confidence{};
}

const ViewConfig& Session::viewConfig() const noexcept { return d_->viewConfig; }

void Session::setViewConfig(const ViewConfig& config) {
  if (config == d_->viewConfig) {
    return;
  }
  d_->viewConfig = config;
  Q_EMIT viewConfigChanged();
  if (config.inlierRadius != d_->groupedAtRadius) {
    regroup();  // the groups' translation threshold follows the radius
    Q_EMIT groupsChanged();
  }
}

const EngineSettings& Session::engineSettings() const noexcept { return d_->engineSettings; }

void Session::setEngineSettings(const EngineSettings& settings) {
  d_->engineSettings = settings;
  fitRadiusToData();  // FPFH's voxel may have changed
  Q_EMIT engineSettingsChanged();
}

}  // namespace pare::ui
