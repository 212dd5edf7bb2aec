#include "batch_plot.hpp"

#include <pare/widgets/batch_session.hpp>

#include <QMouseEvent>

#include <vtkAxis.h>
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

namespace {

struct Series {
  std::string name;
  std::vector<float> x;
  std::vector<float> y;
  std::array<unsigned char, 3> colour;
  std::vector<int> pairs;  ///< per point, the pair it stands for (cumulative plots)
};

/// Fraction of registered pairs per overlap bin of 0.1 (pairs whose overlap the set records).
Series rateByOverlap(const BatchSession& batch) {
  std::array<int, 10> all{};
  std::array<int, 10> ok{};
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const auto& m = batch.metrics(i);
    const double overlap = batch.set().pairs[i].overlap;
    if (!m || !m->hasGroundTruth || overlap < 0.0) continue;
    const auto bin = static_cast<std::size_t>(std::clamp(overlap * 10.0, 0.0, 9.0));
    ++all[bin];
    ok[bin] += m->ran && m->transformOk ? 1 : 0;
  }
  Series s{"registered", {}, {}, {40, 160, 70}, {}};
  for (std::size_t b = 0; b < all.size(); ++b) {
    if (all[b] == 0) continue;
    s.x.push_back(0.1f * static_cast<float>(b) + 0.05f);
    s.y.push_back(static_cast<float>(ok[b]) / static_cast<float>(all[b]));
  }
  return s;
}

/// Sorted errors against the fraction of pairs at or below them.
Series cumulative(const BatchSession& batch, bool rotation) {
  std::vector<std::pair<float, int>> values;
  std::size_t graded = 0;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const auto& m = batch.metrics(i);
    if (!m || !m->hasGroundTruth) continue;
    ++graded;
    if (m->ran)
      values.emplace_back(static_cast<float>(rotation ? m->re : m->te), static_cast<int>(i));
  }
  std::sort(values.begin(), values.end());
  Series s{rotation ? "RE" : "TE", {}, {}, {40, 90, 200}, {}};
  for (std::size_t k = 0; k < values.size(); ++k) {
    s.x.push_back(values[k].first);
    s.y.push_back(static_cast<float>(k + 1) / static_cast<float>(graded));
    s.pairs.push_back(values[k].second);
  }
  return s;
}

/// Per confidence level (0 low, 1 medium, 2 high): the fraction registered.
Series confidenceVsSuccess(const BatchSession& batch) {
  std::array<int, 3> all{};
  std::array<int, 3> ok{};
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const auto& m = batch.metrics(i);
    if (!m || !m->ran || !m->hasGroundTruth) continue;
    const int level = m->confidence == "high" ? 2 : m->confidence == "medium" ? 1 : 0;
    ++all[static_cast<std::size_t>(level)];
    ok[static_cast<std::size_t>(level)] += m->transformOk ? 1 : 0;
  }
  Series s{"registered", {}, {}, {200, 120, 30}, {}};
  for (std::size_t l = 0; l < all.size(); ++l) {
    if (all[l] == 0) continue;
    s.x.push_back(static_cast<float>(l));
    s.y.push_back(static_cast<float>(ok[l]) / static_cast<float>(all[l]));
  }
  return s;
}

}  // namespace

struct BatchPlot::Chart {
  vtkSmartPointer<vtkContextActor> actor = vtkSmartPointer<vtkContextActor>::New();
  vtkSmartPointer<vtkChartXY> chart = vtkSmartPointer<vtkChartXY>::New();
  vtkSmartPointer<vtkTable> table;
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
  Series s;
  const char* xTitle = "";
  switch (kind_) {
    case BatchPlotKind::RateByOverlap:
      s = rateByOverlap(batch_);
      xTitle = "overlap";
      break;
    case BatchPlotKind::CumulativeRe:
      s = cumulative(batch_, true);
      xTitle = "RE [deg]";
      break;
    case BatchPlotKind::CumulativeTe:
      s = cumulative(batch_, false);
      xTitle = "TE [m]";
      break;
    case BatchPlotKind::ConfidenceVsSuccess:
      s = confidenceVsSuccess(batch_);
      xTitle = "confidence (0 low, 1 medium, 2 high)";
      break;
  }
  vtkChartXY& chart = *chart_->chart;
  chart.ClearPlots();
  points_ = static_cast<int>(s.x.size());
  pairOf_ = s.pairs;
  data_.clear();
  for (std::size_t i = 0; i < s.x.size(); ++i) data_.emplace_back(s.x[i], s.y[i]);
  auto table = vtkSmartPointer<vtkTable>::New();
  auto x = vtkSmartPointer<vtkFloatArray>::New();
  x->SetName("x");
  auto y = vtkSmartPointer<vtkFloatArray>::New();
  y->SetName(s.name.c_str());
  table->AddColumn(x);
  table->AddColumn(y);
  table->SetNumberOfRows(static_cast<vtkIdType>(s.x.size()));
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    table->SetValue(static_cast<vtkIdType>(i), 0, s.x[i]);
    table->SetValue(static_cast<vtkIdType>(i), 1, s.y[i]);
  }
  chart_->table = table;
  if (!s.x.empty()) {
    vtkPlot* plot = chart.AddPlot(kind_ == BatchPlotKind::RateByOverlap ||
                                          kind_ == BatchPlotKind::ConfidenceVsSuccess
                                      ? vtkChart::BAR
                                      : vtkChart::LINE);
    plot->SetInputData(table, 0, 1);
    plot->SetColor(s.colour[0], s.colour[1], s.colour[2], 255);
    plot->SetWidth(3.0);
  }
  chart.GetAxis(vtkAxis::BOTTOM)->SetTitle(xTitle);
  chart.GetAxis(vtkAxis::LEFT)->SetTitle("fraction of pairs");
  chart.GetAxis(vtkAxis::LEFT)->SetBehavior(vtkAxis::FIXED);
  chart.GetAxis(vtkAxis::LEFT)->SetRange(0.0, 1.0);
  chart.SetTitle(s.x.empty() ? "no results to plot yet" : "");
  update();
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
  if (best >= 0) Q_EMIT pairClicked(pairOf_[static_cast<std::size_t>(best)]);
  event->accept();
}

// A plot does not orbit.
void BatchPlot::mouseMoveEvent(QMouseEvent* event) { event->accept(); }
void BatchPlot::mouseReleaseEvent(QMouseEvent* event) { event->accept(); }

}  // namespace pare::ui::detail
