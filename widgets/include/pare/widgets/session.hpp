#pragma once
/// @file session.hpp
/// @brief The workbench document: the pair, ground truth, the current alignment with its
///        undo history, the hypothesis preview, and the view / engine settings.

#include <pare/eval/pose_clusters.hpp>
#include <pare/point_cloud.hpp>
#include <pare/registration/result.hpp>
#include <pare/widgets/engine_settings.hpp>
#include <pare/widgets/view_config.hpp>

#include <QObject>
#include <QString>

#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <vector>

class QUndoStack;

namespace pare::ui {

/// @brief One point of the alignment history.
struct AlignmentState {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  std::shared_ptr<const RegistrationResult> result;  ///< the result on display (may be null)
  int acceptedHypothesis = -1;                       ///< index into result->hypotheses, or -1
  QString label;                                     ///< "fpfh: ok", "accept hypothesis #3"...
};

/// @brief A history entry as stored in a workspace file: the transform, its label, and the
///        engine result on display with the hypothesis accepted from it.
struct HistoryEntry {
  QString label;
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  std::shared_ptr<const RegistrationResult> result;  ///< may be null
  int acceptedHypothesis = -1;
};

/// @brief Owns everything the panels and the view show. Every change of the alignment goes
///        through its QUndoStack (engine results, accepted hypotheses, manual transforms).
/// @note GUI thread only. Signals say what changed; nothing is recomputed twice.
class Session final : public QObject {
  Q_OBJECT

public:
  explicit Session(QObject* parent = nullptr);
  ~Session() override;

  /// @brief Replaces a cloud; resets alignment (identity), result, preview and history, and
  ///        forgets the ground truth (it belonged to the old pair).
  void setSource(std::shared_ptr<const PointCloud> cloud, const QString& path);
  void setTarget(std::shared_ptr<const PointCloud> cloud, const QString& path);
  /// @brief Sets (or, with nullopt, clears) the ground truth T_target_source.
  void setGroundTruth(const std::optional<Eigen::Isometry3d>& T_gt, const QString& path = {});

  [[nodiscard]] const std::shared_ptr<const PointCloud>& source() const noexcept;
  [[nodiscard]] const std::shared_ptr<const PointCloud>& target() const noexcept;
  [[nodiscard]] const QString& sourcePath() const noexcept;
  [[nodiscard]] const QString& targetPath() const noexcept;
  [[nodiscard]] const QString& groundTruthPath() const noexcept;
  [[nodiscard]] const std::optional<Eigen::Isometry3d>& groundTruth() const noexcept;
  [[nodiscard]] bool hasPair() const noexcept;

  /// @brief Pushes the result: it becomes the displayed result, and its transform the
  ///        alignment when the status has one (Ok, NotConverged); else the alignment stays.
  void applyEngineResult(RegistrationResult result);
  /// @brief Makes hypothesis @p index of the current result the alignment. False (nothing
  ///        pushed) for an invalid index.
  bool acceptHypothesis(int index);
  /// @brief Pushes a hand-made alignment (typed, loaded or reset), keeping the result.
  void setManualAlignment(const Eigen::Isometry3d& T_target_source, const QString& label);

  /// @brief Moves the pose on screen by @p delta (in the target frame: p' = delta * T * p) and
  ///        makes it the alignment; consecutive nudges are one history entry ("nudge").
  void nudgeAlignment(const Eigen::Isometry3d& delta);

  /// @brief Shows what a running job has so far (superpoints, matches) without touching the
  ///        alignment or the history: result() returns it until the state changes (the final
  ///        result arrives, undo, ...) or clearPartialResult().
  void showPartialResult(std::shared_ptr<const RegistrationResult> partial);
  void clearPartialResult();
  [[nodiscard]] bool showsPartialResult() const noexcept;

  [[nodiscard]] const AlignmentState& state() const noexcept;
  [[nodiscard]] const Eigen::Isometry3d& alignment() const noexcept;
  /// @brief The displayed result (a running job's partial result, else the state's), or null.
  [[nodiscard]] const RegistrationResult* result() const noexcept;
  [[nodiscard]] QUndoStack& undoStack() noexcept;
  [[nodiscard]] const QUndoStack& undoStack() const noexcept;

  /// @brief The history as transforms: entry 0 is the state before any change, then one entry
  ///        per undo command. historyIndex() is the undo stack's index.
  [[nodiscard]] std::vector<HistoryEntry> history() const;
  [[nodiscard]] int historyIndex() const;
  /// @brief Rebuilds the undo stack from @p entries (transforms, results, accepted hypotheses)
  ///        and moves to @p index (clamped). An empty list resets to identity.
  void restoreHistory(const std::vector<HistoryEntry>& entries, int index);

  /// @brief Shows hypothesis @p index of the result without changing the alignment (-1 = none).
  ///        Any change of the alignment (push, undo, redo) ends the preview.
  void setPreviewHypothesis(int index);
  [[nodiscard]] int previewHypothesis() const noexcept;
  /// @brief The pose the view draws the source under: the previewed hypothesis, else the
  ///        alignment.
  [[nodiscard]] Eigen::Isometry3d displayedPose() const;
  /// @brief The hypothesis whose inliers are shown: previewed, else accepted, else winning; -1.
  [[nodiscard]] int focusHypothesis() const noexcept;

  /// @brief Candidate poses of the result's hypotheses (recomputed when the result changes).
  [[nodiscard]] const std::vector<eval::PoseCluster>& poseClusters() const noexcept;
  /// @brief Winner vs runner-up; empty without hypotheses.
  [[nodiscard]] const std::optional<eval::PoseAmbiguity>& ambiguity() const noexcept;
  /// @brief The hypothesis *Show runner-up* previews (eval::runnerUpHypothesis); -1 when none.
  [[nodiscard]] int runnerUpHypothesis() const;
  /// @brief Ground-truth-free confidence of the result; Unknown without one.
  [[nodiscard]] eval::Confidence confidence() const;
  [[nodiscard]] const eval::PoseClusterConfig& clusterConfig() const noexcept;
  /// @brief The hypothesis browser's groups: the result's hypotheses clustered as "the same
  ///        answer" by the registration criterion, scaled to the data (15 deg, 3x the inlier
  ///        radius: 0.3 m on room scans), by decreasing inlier sum.
  [[nodiscard]] const std::vector<eval::PoseCluster>& poseGroups() const noexcept;
  /// @brief The pose the user has chosen: the alignment (engine result, accepted hypothesis,
  ///        manual). The index of the result's hypothesis it is, or -1.
  [[nodiscard]] int chosenHypothesis() const noexcept;
  /// @brief A/B: ends the preview (showing the chosen pose), or brings the last one back.
  ///        False when there is nothing to toggle.
  bool togglePreview();

  [[nodiscard]] const ViewConfig& viewConfig() const noexcept;
  void setViewConfig(const ViewConfig& config);
  [[nodiscard]] const EngineSettings& engineSettings() const noexcept;
  /// @brief Sets the scale-dependent view defaults for the pair loaded (the inlier radius:
  ///        twice FPFH's voxel on these clouds) and forgets the user's radius of the last pair.
  void followDataScale();
  void setEngineSettings(const EngineSettings& settings);

Q_SIGNALS:
  void cloudsChanged();
  void groundTruthChanged();
  /// @brief The displayed result changed (layers, hypothesis table, metrics).
  void resultChanged();
  /// @brief The alignment or the accepted hypothesis changed.
  void alignmentChanged();
  void previewChanged();
  void viewConfigChanged();
  /// @brief poseGroups() changed without a new result (the inlier radius changed).
  void groupsChanged();
  void engineSettingsChanged();

private:
  struct Data;

  void push(AlignmentState after, bool nudge = false);
  void applyState(const AlignmentState& state);
  void resetHistory();
  /// The inlier radius from the pair's scale, unless the user set it.
  void fitRadiusToData();
  void recomputeClusters();
  void regroup();
  void forgetGroundTruth();

  std::unique_ptr<Data> d_;
};

}  // namespace pare::ui
