#pragma once
// Private: the Batch dock's plots, drawn with VTK's charts module (vtkChartXY) in a VtkView:
// registration rate against overlap, cumulative RE and TE, confidence against success.

#include <pare/widgets/vtk_view.hpp>

#include <QPointF>

#include <memory>
#include <optional>
#include <vector>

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
  /// @brief Where point @p k of a cumulative plot is drawn (widget pixels), when it is.
  [[nodiscard]] std::optional<QPointF> pointPosition(int k) const;

Q_SIGNALS:
  /// @brief A click on a point of a cumulative plot: its pair's index in the set.
  void pairClicked(int index);

protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

private:
  struct Chart;
  BatchSession& batch_;
  std::unique_ptr<Chart> chart_;
  BatchPlotKind kind_ = BatchPlotKind::RateByOverlap;
  int points_ = 0;
  std::vector<int> pairOf_;    ///< per point of a cumulative plot, the pair it is
  std::vector<QPointF> data_;  ///< the points in data units
};

}  // namespace pare::ui::detail
