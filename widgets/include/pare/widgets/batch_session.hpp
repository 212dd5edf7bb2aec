#pragma once
/// @file batch_session.hpp
/// @brief A set of pairs opened in the workbench (issue 28): its pairs, the result of each pair
///        for the current engine setup and optionally a second engine side by side (read from
///        the results stored beside the set, or run here), and a background run over the pairs
///        that have none, with progress and Cancel.

#include <pare/engines/catalogue.hpp>
#include <pare/eval/batch.hpp>
#include <pare/eval/batch_results.hpp>

#include <QObject>
#include <QString>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

namespace pare::ui {

/// @note GUI thread only; the run happens on a worker thread that hands each pair's result back
///       through the event loop. Memory: metrics per pair; full results (matches, hypotheses) are
///       read from the stored files when a pair is opened.
class BatchSession final : public QObject {
  Q_OBJECT

public:
  explicit BatchSession(QObject* parent = nullptr);
  ~BatchSession() override;

  /// @brief Opens @p path (pairs file or 3DMatch folder) and reads the stored results of
  ///        @p engine / @p settings. @throws IoError naming the file; nothing changes then.
  void open(const QString& path, const std::string& engine, const EngineSettings& settings);
  /// @brief Uses another engine setup: the stored results of that one are shown.
  void setEngine(const std::string& engine, const EngineSettings& settings);
  /// @brief A second engine run side by side with the first, with the same settings (e.g. fpfh
  ///        beside auto); "" (or the first engine's name) for none. Its stored results are read.
  void setSecondEngine(const std::string& engine);
  [[nodiscard]] const std::string& secondEngine() const noexcept { return secondEngine_; }
  [[nodiscard]] bool isOpen() const noexcept { return set_ != nullptr; }
  [[nodiscard]] const QString& path() const noexcept { return path_; }
  /// @brief The engine names (engine makeEngine() builds) of the setups: one, or two.
  [[nodiscard]] const std::vector<std::string>& engines() const noexcept {
    return results_.engines;
  }
  [[nodiscard]] const std::string& engine() const noexcept { return engine_; }
  [[nodiscard]] std::size_t size() const noexcept;
  [[nodiscard]] const eval::PairSet& set() const;
  /// @brief Everything shown: per engine, each pair's metrics and pose.
  [[nodiscard]] const eval::BatchResults& results() const noexcept { return results_; }
  /// @brief The metrics of pair @p index under engine @p engine (0 the first), when it has a
  ///        result (stored or run here).
  [[nodiscard]] const std::optional<eval::PairMetrics>& metrics(std::size_t index,
                                                                std::size_t engine = 0) const;
  /// @brief The pair's full result from the stored file (empty when none).
  [[nodiscard]] std::optional<RegistrationResult> storedResult(std::size_t index,
                                                               std::size_t engine = 0) const;
  /// @brief The label a pairs file gives the pair ("3DMatch", "3DLoMatch"), or "".
  [[nodiscard]] std::string label(std::size_t index) const;
  [[nodiscard]] eval::MetricsSummary summary(std::size_t engine = 0) const;

  /// @brief A pose fixed by hand in the pair view (accepted hypothesis, manual pairs, nudge, ICP)
  ///        for pair @p index; kept beside the set (corrected.json, for any engine setup).
  ///        @throws IoError when it cannot be stored.
  void setCorrected(std::size_t index, const Eigen::Isometry3d& T_target_source);
  void clearCorrected(std::size_t index);
  [[nodiscard]] std::optional<Eigen::Isometry3d> corrected(std::size_t index) const;
  /// @brief The pose of each pair: the corrected one, else the stored result's; empty for a pair
  ///        with neither.
  [[nodiscard]] std::vector<std::optional<Eigen::Isometry3d>> poses() const;

  enum class PoseFormat {
    Log,        ///< 3DMatch .log (needs fragment ids)
    PairsFile,  ///< the set's pairs file with the poses as T
    Csv,        ///< pair, source, target, corrected, the 16 values
  };
  /// @brief Writes every pair's pose (poses()) to @p file, whole or not at all. Pairs without a
  ///        pose are left out (Log, PairsFile) or get an empty row (Csv).
  /// @throws InvalidInput (a .log of pairs without fragment ids, no pose at all), IoError.
  void exportPoses(const std::filesystem::path& file, PoseFormat format) const;

  /// @brief Runs the engines over the pairs without a result, one pair after the other (both
  ///        engines on a pair before the next). False when nothing is open or a run is going on.
  bool run();
  /// @brief Asks the run to stop (between pairs and inside the engine); finished() follows.
  void cancel();
  [[nodiscard]] bool isRunning() const noexcept { return worker_.joinable(); }

Q_SIGNALS:
  void opened();
  /// @brief Pair @p index got a result (of either engine).
  void pairDone(int index);
  /// @brief @p done of @p total runs (pairs times engines) have results; @p etaSeconds left
  ///        (-1 while unknown).
  void progressed(int done, int total, double etaSeconds);
  /// @brief Pair @p index got or lost a corrected pose.
  void correctedChanged(int index);
  void finished(bool cancelled);

private:
  void loadStored();
  void loadCorrected();
  void storeCorrected() const;
  [[nodiscard]] std::filesystem::path correctedFile() const;
  void join();

  QString path_;
  std::shared_ptr<const eval::PairSet> set_;
  std::string engine_;        ///< the first setup's engine, as the caller named it
  std::string secondEngine_;  ///< "" for none
  EngineSettings settings_;
  eval::BatchResults results_;
  std::uint64_t generation_ = 0;  ///< counts loadStored(): a run's late results of an older one
                                  ///< are dropped
  std::map<std::size_t, Eigen::Isometry3d> corrected_;
  std::thread worker_;
  std::atomic<bool> cancel_{false};
};

}  // namespace pare::ui
