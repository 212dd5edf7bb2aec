#include "batch_plot.hpp"

#include <pare/widgets/batch_session.hpp>

#include <QMouseEvent>

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkFloatArray.h>
#include <vtkPlot.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "../vtk_scene.hpp"

namespace pare::ui::detail {

struct BatchPlot::Chart {
  vtkSmartPointer<vtkContextActor> actor = vtkSmartPointer<vtkContextActor>::New();
  vtkSmartPointer<vtkChartXY> chart = vtkSmartPointer<vtkChartXY>::New();
  std::vector<vtkSmartPointer<vtkTable>> tables;  ///< the plots' data, kept alive
};

BatchPlot::BatchPlot(BatchSession& batch, QWidget* parent)
    : VtkView(parent), batch_(batch), chart_(std::make_unique<Chart>()) {
  scene().renderer->SetBackground(1.0, 1.0, 1.0);
  chart_->actor->GetScene()->AddItem(chart_->chart);
  scene().renderer->AddActor(chart_->actor);
  connect(&batch, &BatchSession::opened, this, &BatchPlot::refresh);
  connect(&batch, &BatchSession::pairDone, this, &BatchPlot::refresh);
  refresh();
}

BatchPlot::~BatchPlot() = default;

void BatchPlot::setKind(BatchPlotKind kind) {
  kind_ = kind;
  refresh();
}

void BatchPlot::refresh() {
  const eval::BatchPlotData d = eval::batchPlot(batch_.results(), kind_);
  vtkChartXY& chart = *chart_->chart;
  chart.ClearPlots();
  chart_->tables.clear();
  points_ = 0;
  seriesCount_ = static_cast<int>(d.series.size());
  pairOf_.clear();
  engineOf_.clear();
  data_.clear();
  for (const eval::PlotSeries& s : d.series) {
    auto table = vtkSmartPointer<vtkTable>::New();
    auto x = vtkSmartPointer<vtkFloatArray>::New();
    x->SetName("x");
    auto y = vtkSmartPointer<vtkFloatArray>::New();
    y->SetName(s.name.c_str());  // the legend's entry
    table->AddColumn(x);
    table->AddColumn(y);
    table->SetNumberOfRows(static_cast<vtkIdType>(s.x.size()));
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      table->SetValue(static_cast<vtkIdType>(i), 0, s.x[i]);
      table->SetValue(static_cast<vtkIdType>(i), 1, s.y[i]);
      if (!s.pairs.empty()) {
        pairOf_.push_back(s.pairs[i]);
        engineOf_.push_back(static_cast<int>(s.engine));
        data_.emplace_back(s.x[i], s.y[i]);
      }
    }
    points_ += static_cast<int>(s.x.size());
    // A line needs two points; one is drawn as a point.
    const bool dots = d.points || s.x.size() < 2;
    vtkPlot* plot = chart.AddPlot(d.bars ? vtkChart::BAR
                                  : dots ? vtkChart::POINTS
                                         : vtkChart::LINE);
    plot->SetInputData(table, 0, 1);
    plot->SetColor(s.rgb[0], s.rgb[1], s.rgb[2], 255);
    plot->SetWidth(d.points ? 6.0f : 3.0f);
    chart_->tables.push_back(table);
  }
  chart.SetShowLegend(d.series.size() > 1);
  chart.GetLegend()->SetInline(false);  // beside the plot area: over it, it hides bars
  vtkAxis* bottom = chart.GetAxis(vtkAxis::BOTTOM);
  vtkAxis* left = chart.GetAxis(vtkAxis::LEFT);
  bottom->SetTitle(d.xTitle);
  left->SetTitle(d.yTitle);
  left->SetBehavior(vtkAxis::FIXED);
  left->SetRange(d.yMin, d.yMax);
  if (d.points || d.bars) {
    bottom->SetBehavior(vtkAxis::FIXED);
    bottom->SetRange(d.xMin, d.xMax);
  } else {
    bottom->SetBehavior(vtkAxis::AUTO);
  }
  chart.SetTitle(d.series.empty() ? d.empty : std::string());
  setToolTip(pairOf_.empty() ? QString()
             : kind_ == BatchPlotKind::EngineVsEngine
                 ? QStringLiteral("Click a pair's point to open the first engine's result; "
                                  "right-click or Shift+click for the second engine's")
                 : QStringLiteral("Click a pair's point to open its result"));
  update();
}

int BatchPlot::pairOf(int k) const {
  return k >= 0 && static_cast<std::size_t>(k) < pairOf_.size()
             ? pairOf_[static_cast<std::size_t>(k)]
             : -1;
}

int BatchPlot::engineOf(int k) const {
  return k >= 0 && static_cast<std::size_t>(k) < engineOf_.size()
             ? engineOf_[static_cast<std::size_t>(k)]
             : -1;
}

std::optional<QPointF> BatchPlot::pointPosition(int k) const {
  if (k < 0 || static_cast<std::size_t>(k) >= pairOf_.size()) return std::nullopt;
  vtkChartXY& chart = *chart_->chart;
  vtkAxis* x = chart.GetAxis(vtkAxis::BOTTOM);
  vtkAxis* y = chart.GetAxis(vtkAxis::LEFT);
  // The axes' ends in scene pixels (origin bottom left), and their data ranges.
  const float* x0 = x->GetPoint1();
  const float* x1 = x->GetPoint2();
  const float* y0 = y->GetPoint1();
  const float* y1 = y->GetPoint2();
  const double xSpan = x->GetMaximum() - x->GetMinimum();
  const double ySpan = y->GetMaximum() - y->GetMinimum();
  if (xSpan <= 0.0 || ySpan <= 0.0) return std::nullopt;
  const QPointF& p = data_[static_cast<std::size_t>(k)];
  const double sx = x0[0] + (p.x() - x->GetMinimum()) / xSpan * (x1[0] - x0[0]);
  const double sy = y0[1] + (p.y() - y->GetMinimum()) / ySpan * (y1[1] - y0[1]);
  const double scale = devicePixelRatioF();
  return QPointF(sx / scale, height() - sy / scale);
}

void BatchPlot::mousePressEvent(QMouseEvent* event) {
  int best = -1;
  double bestDistance = 8.0;  // pixels
  for (int k = 0; k < static_cast<int>(pairOf_.size()); ++k) {
    if (const auto at = pointPosition(k)) {
      const QPointF d = *at - event->position();
      const double distance = std::hypot(d.x(), d.y());
      if (distance < bestDistance) {
        bestDistance = distance;
        best = k;
      }
    }
  }
  if (best >= 0) {
    const auto at = static_cast<std::size_t>(best);
    // A point of engine against engine is both engines' result: a plain click opens the first's,
    // a right or Shift+click the second's.
    const bool second =
        kind_ == BatchPlotKind::EngineVsEngine &&
        (event->button() == Qt::RightButton || event->modifiers().testFlag(Qt::ShiftModifier));
    Q_EMIT pairClicked(pairOf_[at], second ? 1 : engineOf_[at]);
  }
  event->accept();
}

// A plot does not orbit.
void BatchPlot::mouseMoveEvent(QMouseEvent* event) { event->accept(); }
void BatchPlot::mouseReleaseEvent(QMouseEvent* event) { event->accept(); }

}  // namespace pare::ui::detail
