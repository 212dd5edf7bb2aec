#include <pare/eval/batch_results.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace pare::eval {

namespace {

constexpr std::array<std::array<unsigned char, 3>, 2> kEngineColours{
    {{40, 90, 200}, {230, 130, 20}}};

BatchPlotData titled(std::string title, std::string file, std::string xTitle, std::string yTitle) {
  BatchPlotData d;
  d.title = std::move(title);
  d.file = std::move(file);
  d.xTitle = std::move(xTitle);
  d.yTitle = std::move(yTitle);
  return d;
}

bool graded(const std::optional<PairMetrics>& m) { return m && m->ran && m->hasGroundTruth; }

PlotSeries engineSeries(const BatchResults& r, std::size_t e) {
  PlotSeries s;
  s.name = r.engines[e];
  s.engine = e;
  std::copy(kEngineColours[e % 2].begin(), kEngineColours[e % 2].end(), s.rgb);
  return s;
}

BatchPlotData rateByOverlap(const BatchResults& r) {
  BatchPlotData d = titled("registration rate against overlap", "rate-vs-overlap", "overlap",
                           "fraction registered");
  for (std::size_t e = 0; e < r.engines.size(); ++e) {
    std::array<int, 10> all{};
    std::array<int, 10> ok{};
    for (std::size_t i = 0; i < r.size(); ++i) {
      const auto& m = r.metrics[e][i];
      const double overlap = r.set->pairs[i].overlap;
      if (!m || !m->hasGroundTruth || overlap < 0.0) continue;
      const auto bin = static_cast<std::size_t>(std::clamp(overlap * 10.0, 0.0, 9.0));
      ++all[bin];
      ok[bin] += graded(m) && m->transformOk ? 1 : 0;
    }
    PlotSeries s = engineSeries(r, e);
    for (std::size_t b = 0; b < all.size(); ++b) {
      if (all[b] == 0) continue;
      s.x.push_back(0.1 * static_cast<double>(b) + 0.05);
      s.y.push_back(static_cast<double>(ok[b]) / all[b]);
    }
    if (!s.x.empty()) d.series.push_back(std::move(s));
  }
  d.bars = true;
  if (d.series.empty()) d.empty = "no pair with ground truth and a recorded overlap has a result";
  return d;
}

BatchPlotData cumulative(const BatchResults& r, bool rotation) {
  BatchPlotData d = titled(rotation ? "cumulative rotation error" : "cumulative translation error",
                           rotation ? "cumulative-re" : "cumulative-te",
                           rotation ? "RE [deg]" : "TE [m]", "fraction of pairs at or below");
  double largest = 0.0;
  for (std::size_t e = 0; e < r.engines.size(); ++e) {
    std::vector<std::pair<double, int>> values;
    std::size_t gradedPairs = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const auto& m = r.metrics[e][i];
      if (!m || !m->hasGroundTruth) continue;
      ++gradedPairs;  // a pair that could not run counts, never reaching the line's top
      if (m->ran) values.emplace_back(rotation ? m->re : m->te, static_cast<int>(i));
    }
    std::sort(values.begin(), values.end());
    PlotSeries s = engineSeries(r, e);
    for (std::size_t k = 0; k < values.size(); ++k) {
      s.x.push_back(values[k].first);
      s.y.push_back(static_cast<double>(k + 1) / static_cast<double>(gradedPairs));
      s.pairs.push_back(values[k].second);
      largest = std::max(largest, values[k].first);
    }
    if (!s.x.empty()) d.series.push_back(std::move(s));
  }
  d.xMax = largest > 0.0 ? largest : 1.0;
  if (d.series.empty()) d.empty = "no pair with ground truth has a result";
  return d;
}

BatchPlotData confidenceVsSuccess(const BatchResults& r) {
  BatchPlotData d = titled("registration rate per confidence level", "confidence-vs-success",
                           "confidence (0 low, 1 medium, 2 high)", "fraction registered");
  for (std::size_t e = 0; e < r.engines.size(); ++e) {
    std::array<int, 3> all{};
    std::array<int, 3> ok{};
    for (std::size_t i = 0; i < r.size(); ++i) {
      const auto& m = r.metrics[e][i];
      if (!graded(m)) continue;
      const std::size_t level = m->confidence == "high" ? 2 : m->confidence == "medium" ? 1 : 0;
      ++all[level];
      ok[level] += m->transformOk ? 1 : 0;
    }
    PlotSeries s = engineSeries(r, e);
    for (std::size_t l = 0; l < all.size(); ++l) {
      if (all[l] == 0) continue;
      s.x.push_back(static_cast<double>(l));
      s.y.push_back(static_cast<double>(ok[l]) / all[l]);
    }
    if (!s.x.empty()) d.series.push_back(std::move(s));
  }
  d.xMin = -0.5;
  d.xMax = 2.5;
  d.bars = true;
  if (d.series.empty()) d.empty = "no pair with ground truth has a result";
  return d;
}

BatchPlotData engineVsEngine(const BatchResults& r) {
  const bool two = r.engines.size() >= 2;
  BatchPlotData d =
      titled("rotation error per pair, one engine against the other", "engine-vs-engine",
             two ? "RE [deg], " + r.engines[0] + " (clamped at 45)" : "RE [deg]",
             two ? "RE [deg], " + r.engines[1] : "RE [deg]");
  d.points = true;
  d.xMax = d.yMax = kEngineVsEngineMaxRe;
  if (!two) {
    d.empty = "needs a second engine (Compare with)";
    return d;
  }
  // Four groups, so the pairs where the engines part ways stand out.
  std::array<PlotSeries, 4> groups;
  const std::array<const char*, 4> names{"both registered", "only the first", "only the second",
                                         "neither"};
  const std::array<std::array<unsigned char, 3>, 4> colours{
      {{40, 160, 70}, {40, 90, 200}, {230, 130, 20}, {200, 40, 40}}};
  for (std::size_t g = 0; g < groups.size(); ++g) {
    groups[g].name = names[g];
    std::copy(colours[g].begin(), colours[g].end(), groups[g].rgb);
  }
  const auto re = [](const PairMetrics& m) {
    return m.ran ? std::min(m.re, kEngineVsEngineMaxRe) : kEngineVsEngineMaxRe;
  };
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto& a = r.metrics[0][i];
    const auto& b = r.metrics[1][i];
    if (!a || !b || !a->hasGroundTruth || !b->hasGroundTruth) continue;
    const bool okA = graded(a) && a->transformOk;
    const bool okB = graded(b) && b->transformOk;
    PlotSeries& s = groups[okA && okB ? 0 : okA ? 1 : okB ? 2 : 3];
    s.x.push_back(re(*a));
    s.y.push_back(re(*b));
    s.pairs.push_back(static_cast<int>(i));
  }
  for (PlotSeries& s : groups) {
    if (!s.x.empty()) d.series.push_back(std::move(s));
  }
  if (d.series.empty()) d.empty = "no pair with ground truth has results of both engines";
  return d;
}

}  // namespace

std::size_t BatchResults::addEngine(const std::string& name) {
  engines.push_back(name);
  metrics.emplace_back(size());
  poses.emplace_back(size());
  return engines.size() - 1;
}

std::string BatchResults::label(std::size_t i) const {
  if (!set || i >= set->pairs.size() || set->pairs[i].labels.empty()) return {};
  return set->pairs[i].labels.front();
}

bool failed(const std::optional<PairMetrics>& m) noexcept {
  return m && (!m->ran || (m->hasGroundTruth && !m->transformOk));
}

bool enginesDisagree(const BatchResults& r, std::size_t i, const MetricsConfig& config) {
  if (r.engines.size() < 2 || i >= r.size()) return false;
  const auto& a = r.metrics[0][i];
  const auto& b = r.metrics[1][i];
  if (!a || !b) return false;
  if (a->hasGroundTruth && b->hasGroundTruth) return failed(a) != failed(b);
  if (a->ran != b->ran) return true;
  const auto& Ta = r.poses[0][i];
  const auto& Tb = r.poses[1][i];
  if (!Ta || !Tb) return false;
  return rotationErrorDeg(Ta->rotation(), Tb->rotation()) >= config.reThresholdDeg ||
         (Ta->translation() - Tb->translation()).norm() >= config.teThreshold;
}

std::vector<ConfidenceRow> confidenceTable(const BatchResults& r, std::size_t engine) {
  std::vector<ConfidenceRow> rows;
  if (engine >= r.metrics.size()) return rows;
  for (const char* level : {"high", "medium", "low", "unknown"}) {
    ConfidenceRow row{level, 0, 0};
    for (const auto& m : r.metrics[engine]) {
      if (!graded(m)) continue;
      // A result without a level is "unknown" too.
      if ((m->confidence.empty() ? std::string("unknown") : m->confidence) != row.level) continue;
      ++row.pairs;
      row.registered += m->transformOk ? 1 : 0;
    }
    if (row.pairs > 0) rows.push_back(std::move(row));
  }
  return rows;
}

int countDisagreements(const BatchResults& results, const MetricsConfig& config) {
  int n = 0;
  for (std::size_t i = 0; i < results.size(); ++i) n += enginesDisagree(results, i, config) ? 1 : 0;
  return n;
}

BatchPlotData batchPlot(const BatchResults& results, BatchPlotKind kind) {
  switch (kind) {
    case BatchPlotKind::RateByOverlap:
      return rateByOverlap(results);
    case BatchPlotKind::CumulativeRe:
      return cumulative(results, true);
    case BatchPlotKind::CumulativeTe:
      return cumulative(results, false);
    case BatchPlotKind::ConfidenceVsSuccess:
      return confidenceVsSuccess(results);
    case BatchPlotKind::EngineVsEngine:
      return engineVsEngine(results);
  }
  return {};
}

}  // namespace pare::eval
