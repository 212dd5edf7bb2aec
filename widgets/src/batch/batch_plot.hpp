#pragma once
// Private: the Batch dock's plots (eval::batchPlot(): rate against overlap, cumulative RE and
// TE, confidence against success, engine against engine), drawn with VTK's charts module
// (vtkChartXY) in a VtkView.

#include <pare/eval/batch_results.hpp>
#include <pare/widgets/vtk_view.hpp>

#include <QPointF>

#include <memory>
#include <optional>
#include <vector>

namespace pare::ui {
class BatchSession;
}

namespace pare::ui::detail {

using eval::BatchPlotKind;

class BatchPlot final : public VtkView {
  Q_OBJECT

public:
  explicit BatchPlot(BatchSession& batch, QWidget* parent = nullptr);
  ~BatchPlot() override;

  void setKind(BatchPlotKind kind);
  [[nodiscard]] BatchPlotKind kind() const noexcept { return kind_; }
  /// @brief Points drawn in the current plot, over all its series (for tests).
  [[nodiscard]] int pointCount() const noexcept { return points_; }
  /// @brief Series drawn in the current plot.
  [[nodiscard]] int seriesCount() const noexcept { return seriesCount_; }
  /// @brief Rebuilds the plot from the session's results.
  void refresh();
  /// @brief Where per-pair point @p k (over the series in order) is drawn (widget pixels).
  [[nodiscard]] std::optional<QPointF> pointPosition(int k) const;
  /// @brief The pair per-pair point @p k stands for, or -1.
  [[nodiscard]] int pairOf(int k) const;
  /// @brief The engine whose result per-pair point @p k shows (0 the first), or -1.
  [[nodiscard]] int engineOf(int k) const;

Q_SIGNALS:
  /// @brief A click on a per-pair point (cumulative, engine against engine): its pair's index,
  ///        and the engine of the point's series (0 the first); in engine against engine 0,
  ///        or 1 for a right or Shift+click.
  void pairClicked(int index, int engine);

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
  int seriesCount_ = 0;
  std::vector<int> pairOf_;    ///< per per-pair point, the pair it is
  std::vector<int> engineOf_;  ///< and the engine of its series
  std::vector<QPointF> data_;  ///< those points in data units
};

}  // namespace pare::ui::detail
