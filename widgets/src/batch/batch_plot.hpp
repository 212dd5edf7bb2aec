#pragma once
// Private: the Batch dock's plots, drawn with VTK's charts module (vtkChartXY) in a VtkView:
// registration rate against overlap, cumulative RE and TE, confidence against success.

#include <pare/widgets/vtk_view.hpp>

#include <memory>

namespace pare::ui {
class BatchSession;
}

namespace pare::ui::detail {

enum class BatchPlotKind { RateByOverlap, CumulativeRe, CumulativeTe, ConfidenceVsSuccess };

class BatchPlot final : public VtkView {
  Q_OBJECT

public:
  explicit BatchPlot(BatchSession& batch, QWidget* parent = nullptr);
  ~BatchPlot() override;

  void setKind(BatchPlotKind kind);
  [[nodiscard]] BatchPlotKind kind() const noexcept { return kind_; }
  /// @brief Points drawn in the current plot (for tests).
  [[nodiscard]] int pointCount() const noexcept { return points_; }
  /// @brief Rebuilds the plot from the session's results.
  void refresh();

private:
  struct Chart;
  BatchSession& batch_;
  std::unique_ptr<Chart> chart_;
  BatchPlotKind kind_ = BatchPlotKind::RateByOverlap;
  int points_ = 0;
};

}  // namespace pare::ui::detail
