#pragma once
// Private: VTK props for point clouds.

#include <pare/point_cloud.hpp>

#include <Eigen/Geometry>
#include <vtkActor.h>
#include <vtkMatrix4x4.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <vector>

namespace pare::ui::detail {

/// Points plus one vertex cell per point (no glyph filter), ready for a vtkPolyDataMapper.
[[nodiscard]] vtkSmartPointer<vtkPolyData> makePointPolyData(
    const std::vector<Eigen::Vector3f>& points);

/// Draws only the points i with keep[i] (all of them for an empty @p keep): the vertex cells
/// change, the points and their indices stay.
void setDrawnPoints(vtkPolyData& data, const std::vector<bool>& keep);

/// An unlit actor drawing @p data as square points of one colour.
[[nodiscard]] vtkSmartPointer<vtkActor> makePointActor(vtkPolyData* data, const Rgb& color,
                                                       float pointSize);

/// Copies a rigid transform into a VTK matrix (row-major, p' = M p).
[[nodiscard]] vtkSmartPointer<vtkMatrix4x4> toVtkMatrix(const Eigen::Isometry3d& T);

}  // namespace pare::ui::detail
