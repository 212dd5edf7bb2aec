#include "line_layer.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <cstring>

namespace pare::ui::detail {

namespace {

vtkSmartPointer<vtkUnsignedCharArray> colorArray(std::size_t count) {
  auto colors = vtkSmartPointer<vtkUnsignedCharArray>::New();
  colors->SetName("colors");
  colors->SetNumberOfComponents(3);
  colors->SetNumberOfTuples(static_cast<vtkIdType>(count));
  return colors;
}

}  // namespace

LineLayer::LineLayer(vtkRenderer& renderer, float lineWidth) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(vtkSmartPointer<vtkPolyData>::New());
  mapper->SetScalarModeToUseCellData();
  mapper->SetColorModeToDirectScalars();
  mapper->ScalarVisibilityOn();
  actor_ = vtkSmartPointer<vtkActor>::New();
  actor_->SetMapper(mapper);
  vtkProperty* property = actor_->GetProperty();
  property->SetLineWidth(lineWidth);
  property->LightingOff();
  actor_->VisibilityOff();
  renderer.AddActor(actor_);
}

void LineLayer::setSegments(std::vector<ColoredSegment> segments) {
  segments_ = std::move(segments);
  rebuild();
}

void LineLayer::setSourceTransform(const Eigen::Isometry3d& T_view_source) {
  T_view_source_ = T_view_source;
  rebuild();
}

void LineLayer::setMinimumLength(double metres) {
  if (metres == minimumLength_) return;
  minimumLength_ = metres;
  rebuild();
}

void LineLayer::setVisible(bool visible) {
  wanted_ = visible;
  actor_->SetVisibility(wanted_ && size() > 0 ? 1 : 0);
}

bool LineLayer::isVisible() const { return actor_->GetVisibility() != 0; }

void LineLayer::rebuild() {
  const auto count = static_cast<vtkIdType>(segments_.size());
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(2 * count);
  auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
  auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
  offsets->SetNumberOfValues(count + 1);
  connectivity->SetNumberOfValues(2 * count);
  auto colors = colorArray(segments_.size());
  for (vtkIdType i = 0; i < count; ++i) {
    const ColoredSegment& s = segments_[static_cast<std::size_t>(i)];
    Eigen::Vector3d a = T_view_source_ * s.source.cast<double>();
    Eigen::Vector3d b = s.target.cast<double>();
    if (const double length = (a - b).norm(); length < minimumLength_) {
      const Eigen::Vector3d along =
          length > 0.0 ? Eigen::Vector3d((a - b) / length) : Eigen::Vector3d::UnitX();
      const Eigen::Vector3d centre = b;
      a = centre + 0.5 * minimumLength_ * along;
      b = centre - 0.5 * minimumLength_ * along;
    }
    points->SetPoint(2 * i, a.x(), a.y(), a.z());
    points->SetPoint(2 * i + 1, b.x(), b.y(), b.z());
    offsets->SetValue(i, 2 * i);
    connectivity->SetValue(2 * i, 2 * i);
    connectivity->SetValue(2 * i + 1, 2 * i + 1);
    colors->SetTypedTuple(i, s.color.data());
  }
  offsets->SetValue(count, 2 * count);
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  lines->SetData(offsets, connectivity);
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetLines(lines);
  data->GetCellData()->SetScalars(colors);
  actor_->GetMapper()->SetInputDataObject(data);
  actor_->SetVisibility(wanted_ && count > 0 ? 1 : 0);
}

void setPointColors(vtkActor& actor, vtkPolyData& data, const std::vector<Rgb>& colors) {
  auto* mapper = actor.GetMapper();
  const auto count = static_cast<std::size_t>(data.GetNumberOfPoints());
  if (colors.empty() || colors.size() != count) {
    data.GetPointData()->SetScalars(nullptr);
    mapper->ScalarVisibilityOff();
    return;
  }
  auto array = colorArray(count);
  static_assert(sizeof(Rgb) == 3, "Rgb must be packed");
  std::memcpy(array->GetPointer(0), colors.data(), count * sizeof(Rgb));
  data.GetPointData()->SetScalars(array);
  mapper->SetScalarModeToUsePointData();
  mapper->SetColorModeToDirectScalars();
  mapper->ScalarVisibilityOn();
  data.Modified();
}

}  // namespace pare::ui::detail
