#pragma once
/// @file batch_results.hpp
/// @brief The results of one or two engine setups over a set of pairs, and what the batch
///        table, its plots and the report derive from them (issue 28): failures, disagreement
///        between the engines, the plotted series. One place, so the window and the headless
///        report cannot tell different stories.

#include <pare/eval/batch.hpp>
#include <pare/eval/metrics.hpp>

#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pare::eval {

struct BatchResults {
  std::shared_ptr<const PairSet> set;
  std::vector<std::string> engines;  ///< the setups' engine names: one, or two side by side
  /// [engine][pair]: the metrics of the pair's result, when it has one.
  std::vector<std::vector<std::optional<PairMetrics>>> metrics;
  /// [engine][pair]: the pose of the pair's result, when it ran.
  std::vector<std::vector<std::optional<Eigen::Isometry3d>>> poses;

  [[nodiscard]] std::size_t size() const noexcept { return set ? set->pairs.size() : 0; }
  /// @brief Adds an engine with no results yet; returns its index.
  std::size_t addEngine(const std::string& name);
  /// @brief The label the pairs file gives pair @p i ("3DMatch", "3DLoMatch"), or "".
  [[nodiscard]] std::string label(std::size_t i) const;
};

/// @brief The pair could not run, or ran and missed the ground truth's thresholds.
[[nodiscard]] bool failed(const std::optional<PairMetrics>& metrics) noexcept;

/// @brief Both engines have a result for pair @p i and they tell different stories: with ground
///        truth one registered and the other did not; without, their poses are further apart
///        than the registration thresholds (RE, TE of @p config). False with one engine.
[[nodiscard]] bool enginesDisagree(const BatchResults& results, std::size_t i,
                                   const MetricsConfig& config);
/// @brief The pairs enginesDisagree() holds for.
[[nodiscard]] int countDisagreements(const BatchResults& results, const MetricsConfig& config);

/// @brief One confidence level of an engine's graded pairs: how many, how many registered.
struct ConfidenceRow {
  std::string level;  ///< "high", "medium", "low", "unknown"
  int pairs = 0;
  int registered = 0;
};

/// @brief Per confidence level (high first) the graded pairs of engine @p engine and how many of
///        them registered: whether the confidence can be trusted. Levels without pairs are left
///        out.
[[nodiscard]] std::vector<ConfidenceRow> confidenceTable(const BatchResults& results,
                                                         std::size_t engine);

enum class BatchPlotKind {
  RateByOverlap,        ///< registered fraction per overlap bin of 0.1, per engine
  CumulativeRe,         ///< fraction of pairs at or below each RE, per engine
  CumulativeTe,         ///< the same for TE
  ConfidenceVsSuccess,  ///< registered fraction per confidence level, per engine
  EngineVsEngine,       ///< per pair, RE of engine 1 against RE of engine 2 (clamped)
};
inline constexpr int kBatchPlotKinds = 5;

/// @brief One plotted series; for per-pair plots each point's pair index in the set.
struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  std::vector<int> pairs;  ///< empty for binned plots
  /// The engine whose results the series shows (engine against engine: 0, the first).
  std::size_t engine = 0;
  unsigned char rgb[3] = {40, 90, 200};
};

struct BatchPlotData {
  std::string title;  ///< what the plot shows, with a unit
  std::string file;   ///< a file name stem for it ("rate-vs-overlap")
  std::string xTitle;
  std::string yTitle;
  double xMin = 0.0;
  double xMax = 1.0;
  double yMin = 0.0;
  double yMax = 1.0;
  bool bars = false;    ///< bars (binned) rather than lines / points
  bool points = false;  ///< points only (EngineVsEngine)
  std::vector<PlotSeries> series;
  std::string empty;  ///< why nothing is plotted, when nothing is
};

/// @brief The RE [deg] at which EngineVsEngine clamps (every failure is drawn at the edge).
inline constexpr double kEngineVsEngineMaxRe = 45.0;

[[nodiscard]] BatchPlotData batchPlot(const BatchResults& results, BatchPlotKind kind);

}  // namespace pare::eval
