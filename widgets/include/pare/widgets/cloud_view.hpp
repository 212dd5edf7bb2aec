#pragma once
/// @file cloud_view.hpp
/// @brief The 3D view of a registration pair: source and target clouds as coloured points, the
///        source drawn under the current alignment T_target_source.

#include <pare/point_cloud.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <Eigen/Geometry>

#include <memory>

namespace pare::ui {

/// @brief Shows a source cloud (orange) and a target cloud (blue) in the target frame.
/// @note GUI thread only. The clouds are copied into VTK buffers; the caller keeps no link.
class CloudView : public VtkView {
  Q_OBJECT

public:
  static constexpr Rgb kSourceColor{255, 160, 0};     ///< source points
  static constexpr Rgb kTargetColor{0, 110, 255};     ///< target points
  static constexpr Rgb kBackgroundColor{30, 30, 36};  ///< clear colour
  static constexpr float kDefaultPointSize = 2.0f;    ///< [px]

  explicit CloudView(QWidget* parent = nullptr);
  ~CloudView() override;

  /// @brief Replaces the source points (an empty cloud hides the layer). Keeps the view.
  void setSourceCloud(const PointCloud& cloud);
  /// @brief Replaces the target points (an empty cloud hides the layer). Keeps the view.
  void setTargetCloud(const PointCloud& cloud);
  /// @brief Draws the source under @p T_target_source (maps source points into the target frame).
  void setSourcePose(const Eigen::Isometry3d& T_target_source);
  [[nodiscard]] const Eigen::Isometry3d& sourcePose() const noexcept { return T_target_source_; }
  /// @brief Point size of both layers [px].
  void setPointSize(float pixels);
  /// @brief Number of points currently shown in each layer.
  [[nodiscard]] std::size_t sourcePointCount() const noexcept;
  [[nodiscard]] std::size_t targetPointCount() const noexcept;

private:
  struct Layers;
  std::unique_ptr<Layers> layers_;
  Eigen::Isometry3d T_target_source_ = Eigen::Isometry3d::Identity();
};

}  // namespace pare::ui
