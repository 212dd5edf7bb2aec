#include "cloud_actor.hpp"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>

#include <cstring>

namespace pare::ui::detail {

static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f must be packed xyz");

vtkSmartPointer<vtkPolyData> makePointPolyData(const std::vector<Eigen::Vector3f>& points) {
  const auto count = static_cast<vtkIdType>(points.size());
  auto coordinates = vtkSmartPointer<vtkFloatArray>::New();
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(count);
  if (count > 0) {
    std::memcpy(coordinates->GetPointer(0), points.data(), points.size() * sizeof(Eigen::Vector3f));
  }
  auto vtkPointsData = vtkSmartPointer<vtkPoints>::New();
  vtkPointsData->SetData(coordinates);

  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(vtkPointsData);
  setDrawnPoints(*data, {});
  return data;
}

void setDrawnPoints(vtkPolyData& data, const std::vector<bool>& keep) {
  const vtkIdType count = data.GetNumberOfPoints();
  const bool all = keep.size() != static_cast<std::size_t>(count);
  // One vertex cell per drawn point: offsets 0..n, connectivity the point ids.
  auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
  auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
  connectivity->Allocate(count);
  for (vtkIdType i = 0; i < count; ++i) {
    if (all || keep[static_cast<std::size_t>(i)]) connectivity->InsertNextValue(i);
  }
  const vtkIdType drawn = connectivity->GetNumberOfValues();
  offsets->SetNumberOfValues(drawn + 1);
  for (vtkIdType i = 0; i <= drawn; ++i) {
    offsets->SetValue(i, i);
  }
  auto vertices = vtkSmartPointer<vtkCellArray>::New();
  vertices->SetData(offsets, connectivity);
  data.SetVerts(vertices);
  data.Modified();
}

vtkSmartPointer<vtkActor> makePointActor(vtkPolyData* data, const Rgb& color, float pointSize) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(data);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  vtkProperty* property = actor->GetProperty();
  property->SetRepresentationToPoints();
  property->SetColor(color[0] / 255.0, color[1] / 255.0, color[2] / 255.0);
  property->SetPointSize(pointSize);
  property->LightingOff();
  return actor;
}

vtkSmartPointer<vtkMatrix4x4> toVtkMatrix(const Eigen::Isometry3d& T) {
  auto matrix = vtkSmartPointer<vtkMatrix4x4>::New();
  const Eigen::Matrix4d& m = T.matrix();
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 4; ++col) {
      matrix->SetElement(row, col, m(row, col));
    }
  }
  return matrix;
}

}  // namespace pare::ui::detail
