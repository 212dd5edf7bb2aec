#pragma once
/// @file cloud_view.hpp
/// @brief The 3D view of a registration pair: source and target clouds as coloured points, the
///        source drawn under the current alignment T_target_source, plus superpoints and match
///        lines, in overlay or side-by-side mode.

#include <pare/point_cloud.hpp>
#include <pare/widgets/model/point_pairs.hpp>
#include <pare/widgets/palette.hpp>
#include <pare/widgets/view_config.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QPointF>
#include <QString>

#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <vector>

namespace pare::ui {

/// @brief A line from a source-frame point to a target-frame point.
struct MatchLine {
  Eigen::Vector3f source = Eigen::Vector3f::Zero();  ///< source frame (drawn under the pose)
  Eigen::Vector3f target = Eigen::Vector3f::Zero();  ///< target frame
  Rgb color{255, 255, 255};
};

/// @brief A colour bar at the right edge of the view: what a per-point colour ramp means.
struct ColorBar {
  QString title;              ///< with the unit: "distance to the other cloud [cm]"
  double min = 0.0;           ///< value of ramp.front(), in the title's unit
  double max = 1.0;           ///< value of ramp.back()
  std::vector<Rgb> ramp;      ///< the colours from min to max
  std::optional<Rgb> beyond;  ///< a swatch above the bar for values beyond max
  QString beyondLabel;        ///< its label
};

/// @brief Shows a source cloud (orange) and a target cloud (blue) in the target frame.
/// @note GUI thread only. Data is copied into VTK buffers; the caller keeps no link. The view
///       draws what it is given: SceneBinder decides what that is from a Session.
class CloudView : public VtkView {
  Q_OBJECT

public:
  static constexpr Rgb kSourceColor = palette::kSource;          ///< source points
  static constexpr Rgb kTargetColor = palette::kTarget;          ///< target points
  static constexpr Rgb kBackgroundColor = palette::kBackground;  ///< clear colour
  static constexpr float kDefaultPointSize = 2.0f;               ///< [px]

  explicit CloudView(QWidget* parent = nullptr);
  ~CloudView() override;

  /// @brief Replaces the source points (an empty cloud hides the layer). Keeps the view.
  void setSourceCloud(const PointCloud& cloud);
  /// @brief Replaces the target points (an empty cloud hides the layer). Keeps the view.
  void setTargetCloud(const PointCloud& cloud);
  /// @brief Per-point colours (one per point), or empty for the cloud colour.
  void setSourceColors(const std::vector<Rgb>& colors);
  void setTargetColors(const std::vector<Rgb>& colors);
  /// @brief Which points are drawn (one flag per point; empty = all). Hidden points are not
  ///        picked either.
  void setSourceMask(const std::vector<bool>& drawn);
  void setTargetMask(const std::vector<bool>& drawn);
  /// @brief Shows @p bar, or hides the colour bar (nullopt).
  void setColorBar(const std::optional<ColorBar>& bar);
  [[nodiscard]] const std::optional<ColorBar>& colorBar() const noexcept;
  /// @brief Draws the source under @p T_target_source (maps source points into the target frame).
  void setSourcePose(const Eigen::Isometry3d& T_target_source);
  [[nodiscard]] const Eigen::Isometry3d& sourcePose() const noexcept { return T_target_source_; }
  /// @brief Point size of the cloud layers [px] (superpoints are drawn 3 times larger).
  void setPointSize(float pixels);

  /// @brief Superpoints of both clouds (source ones follow the source pose).
  void setSuperpoints(const std::vector<Eigen::Vector3f>& source,
                      const std::vector<Eigen::Vector3f>& target);
  /// @brief The lines of LayerId::SuperpointMatches, PointMatches or HypothesisInliers (other
  ///        ids are ignored).
  void setMatchLines(LayerId layer, const std::vector<MatchLine>& lines);
  /// @brief Lines of @p layer shorter than @p metres are drawn as ticks of that length (an exact
  ///        match in overlay has no length); 0 draws them as they are.
  void setMinimumLineLength(LayerId layer, double metres);
  /// @brief Wanted visibility of a layer; a layer with nothing to draw stays hidden.
  void setLayerVisible(LayerId layer, bool visible);
  /// @brief True when the layer is drawn (wanted and not empty).
  [[nodiscard]] bool isLayerShown(LayerId layer) const;
  /// @brief Number of points (clouds, superpoints) or lines in a layer.
  [[nodiscard]] std::size_t layerSize(LayerId layer) const;

  /// @brief Overlay, or side by side: the source, under its pose, shifted along @p axis (0 x,
  ///        1 y, 2 z of the target frame; -1: to the right of the home view) until its box
  ///        starts past the target's box, with a gap of 0.15 × the larger extent of the two
  ///        along it: the boxes never overlap.
  void setViewMode(ViewMode mode, int axis = -1);
  [[nodiscard]] ViewMode viewMode() const noexcept { return mode_; }
  /// @brief The translation added to the source in side-by-side mode (zero in overlay).
  [[nodiscard]] Eigen::Vector3d sourceOffset() const;

  /// @brief The shown cloud point under widget position @p position: of the points whose drawn
  ///        square covers it, the one nearest the camera; else the point drawn nearest to it
  ///        within @p radiusPixels. Positions are in the cloud's own frame. Empty when no shown
  ///        point is that close.
  [[nodiscard]] std::optional<PickedPoint> pick(const QPoint& position, double radiusPixels = 6.0);
  /// @brief Where a point of the view frame (target frame, plus the side-by-side offset for
  ///        source points) is drawn, in widget pixels; empty behind the camera or clipped.
  [[nodiscard]] std::optional<QPointF> projectToWidget(const Eigen::Vector3d& viewPoint);
  /// @brief The source-to-view transform: the pose and the side-by-side offset.
  [[nodiscard]] Eigen::Isometry3d viewFromSource() const;
  /// @brief Markers of manual picks: large dots on both clouds, each with its pair's number
  ///        beside it, and a line per completed pair.
  void setPickMarkers(const std::vector<PointPair>& pairs,
                      const std::optional<PickedPoint>& pending);
  [[nodiscard]] std::size_t pickMarkerCount() const;
  /// @brief The numbers drawn beside the markers (pair k's two markers both read "k"; a pending
  ///        pick the next number), in marker order: source then target of each pair.
  [[nodiscard]] std::vector<QString> pickLabels() const;

  /// @brief While the camera moves (see VtkView::isInteracting()), each cloud draws at most
  ///        this many points, a regular subsample, so orbiting stays smooth on software OpenGL;
  ///        full detail returns when the motion ends. 0 = always full detail.
  void setLevelOfDetailBudget(std::size_t pointsPerCloud);
  [[nodiscard]] std::size_t levelOfDetailBudget() const noexcept { return lodBudget_; }
  /// @brief Cloud points drawn in the current frame (source + target, after level of detail).
  [[nodiscard]] std::size_t drawnPointCount() const;

  /// @brief Number of points currently shown in each layer.
  [[nodiscard]] std::size_t sourcePointCount() const noexcept;
  [[nodiscard]] std::size_t targetPointCount() const noexcept;

protected:
  void interactionChanged(bool interacting) override;

private:
  struct Layers;

  void applySourceTransform();
  /// The camera's view-frame to clip-space matrix for the widget's current aspect.
  [[nodiscard]] Eigen::Matrix4d viewToClip();

  std::unique_ptr<Layers> layers_;
  Eigen::Isometry3d T_target_source_ = Eigen::Isometry3d::Identity();
  ViewMode mode_ = ViewMode::Overlay;
  int axis_ = -1;
  std::size_t lodBudget_ = kDefaultLodBudget;

public:
  /// Per-cloud point budget while interacting (measured: see README, pare-workbench
  /// --bench-render).
  static constexpr std::size_t kDefaultLodBudget = 100000;
};

}  // namespace pare::ui
