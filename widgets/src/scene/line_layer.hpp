#pragma once
// Private: VTK props for match lines (one colour per line) and per-point colours.

#include <pare/point_cloud.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vtkActor.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <vector>

class vtkRenderer;

namespace pare::ui::detail {

/// A line segment from a source-frame point to a target-frame point, in one colour.
struct ColoredSegment {
  Eigen::Vector3f source;
  Eigen::Vector3f target;
  Rgb color;
};

/// One set of line segments. The source ends are mapped by a transform (the displayed pose,
/// plus the side-by-side offset) every time it changes; the target ends stay put.
class LineLayer {
public:
  LineLayer(vtkRenderer& renderer, float lineWidth);

  void setSegments(std::vector<ColoredSegment> segments);
  /// Rebuilds the geometry with the source ends mapped by @p T_view_source.
  void setSourceTransform(const Eigen::Isometry3d& T_view_source);
  /// Segments shorter than @p metres are drawn as a tick of that length through their target end
  /// (along the segment, else along x), so a near-exact match stays visible. 0 = as they are.
  void setMinimumLength(double metres);
  void setVisible(bool visible);
  [[nodiscard]] bool isVisible() const;
  [[nodiscard]] std::size_t size() const noexcept { return segments_.size(); }

private:
  void rebuild();

  vtkSmartPointer<vtkActor> actor_;
  std::vector<ColoredSegment> segments_;
  Eigen::Isometry3d T_view_source_ = Eigen::Isometry3d::Identity();
  bool wanted_ = false;
  double minimumLength_ = 0.0;
};

/// Sets per-point RGB colours on @p data (drawn by @p actor's mapper); empty clears them so the
/// actor's own colour is used.
void setPointColors(vtkActor& actor, vtkPolyData& data, const std::vector<Rgb>& colors);

}  // namespace pare::ui::detail
