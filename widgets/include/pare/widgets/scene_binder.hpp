#pragma once
/// @file scene_binder.hpp
/// @brief Keeps a CloudView showing a Session: clouds, pose, colours, superpoints, match lines.

#include <QObject>
#include <QPoint>
#include <QString>

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <vector>

namespace pare {
class KdTree;
struct PointCloud;
}  // namespace pare

namespace pare::ui {

class CloudView;
class Session;
struct MatchLine;

/// @brief Listens to the session and updates the view. Point matches are green (inlier) or red
///        (outlier) under the ground truth when loaded, else under the displayed pose, with
///        ViewConfig::inlierRadius, filtered and limited as the ViewConfig says (the best by
///        score, inliers drawn last so they are on top); superpoint matches use a score ramp; the
///        hypothesis layer shows the inliers of Session::focusHypothesis() in cyan and its seed
///        matches in magenta. ColorMode::Distance colours each point by its distance to the
///        other cloud under the pose shown, with a colour bar (as Height has one).
/// @note GUI thread only. Owned by (a child of) the view.
class SceneBinder final : public QObject {
  Q_OBJECT

public:
  SceneBinder(Session& session, CloudView& view);

  /// @brief The point-match lines as they are drawn now (for tests and exports).
  [[nodiscard]] std::vector<MatchLine> pointMatchLines() const;
  /// @brief The drawn point match nearest to widget position @p position (within @p pixels of
  ///        its line): its index into the result's point matches. Empty when none is that close
  ///        or the layer is hidden.
  [[nodiscard]] std::optional<std::size_t> matchLineAt(const QPoint& position,
                                                       double pixels = 5.0) const;
  /// @brief What hovering a match line says: "match #12: score 0.53, 4.1 cm off under the
  ///        ground truth (inlier, r = 10.0 cm)".
  [[nodiscard]] QString matchLineText(std::size_t match) const;
  /// @brief Per point, its distance [m] to the other cloud under the pose shown, as last
  ///        computed for ColorMode::Distance (empty in the other modes).
  [[nodiscard]] const std::vector<float>& sourceDistances() const noexcept {
    return sourceDistances_;
  }
  [[nodiscard]] const std::vector<float>& targetDistances() const noexcept {
    return targetDistances_;
  }

Q_SIGNALS:
  /// @brief A click landed on a drawn match line: @p text is matchLineText() of that match,
  ///        @p position the click in widget pixels.
  void matchLineClicked(std::size_t match, const QString& text, const QPoint& position);

protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

private:
  void onCloudsChanged();
  void onResultChanged();
  /// @p refit: fit the camera to the clouds again (unless the user moved it).
  void onPoseChanged(bool refit);
  void onViewConfigChanged();
  void refreshColors();
  void refreshMatchLines();
  void refreshVisibility();
  void refreshDistanceColors();
  /// A kd-tree of @p cloud, built once per cloud.
  const KdTree& treeOf(const std::shared_ptr<const PointCloud>& cloud, bool source);

  Session& session_;
  CloudView& view_;
  int lastMode_ = -1;
  int lastAxis_ = -1;
  struct CachedTree {
    std::shared_ptr<const PointCloud> cloud;
    std::shared_ptr<const KdTree> tree;
  };
  CachedTree sourceTree_;
  CachedTree targetTree_;
  mutable std::vector<std::size_t> shownMatches_;  ///< point matches drawn (pointMatchLines())
  Eigen::Vector3d vertical_ = -Eigen::Vector3d::UnitY();  ///< the data's up (heights)
  std::vector<float> sourceDistances_;
  std::vector<float> targetDistances_;
};

}  // namespace pare::ui
