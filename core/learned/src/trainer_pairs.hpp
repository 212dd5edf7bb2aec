#pragma once
// The trainer's pairs: the training set read and cached, and one pair's part of a step (sample,
// augmentation, pyramid, forward, backward). Private to pare_learned.

#include <pare/io/pairs_file.hpp>
#include <pare/learned/trainer.hpp>
#include <pare/train/augmentation.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "parenet_model.hpp"

namespace pare::trainer_detail {

using Clock = std::chrono::steady_clock;
inline double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The pairs files of @p data (a folder stands for its pairs.txt), without the pairs whose
/// recorded overlap is below @p minOverlap. @throws pare::InvalidInput when none is left.
std::vector<io::PairEntry> readTrainingPairs(const std::vector<std::filesystem::path>& data,
                                             double minOverlap);

/// Training pairs, loaded on first use and kept (voxelised at the network's input voxel).
class PairSource {
public:
  PairSource(std::vector<io::PairEntry> entries, double voxel, double overlapRadius);

  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] const io::PairEntry& entry(std::size_t i) const { return entries_[i]; }

  struct Stored {
    train::TrainingSample sample;
    train::OverlapMasks masks;
    double overlap = 0.0;
  };

  /// Loads pair i on first use; safe to call from several threads (each pair loads once).
  const Stored& get(std::size_t i);
  /// The size in bytes of the two files of the pair trainOnePair() first draws with @p seed (0
  /// when they cannot be read): a cheap estimate of how long the pair trains, known before it
  /// is loaded.
  [[nodiscard]] std::uintmax_t expectedCost(std::uint64_t seed) const;

private:
  [[nodiscard]] std::vector<Eigen::Vector3f> load(const std::filesystem::path& file) const;

  std::vector<io::PairEntry> entries_;
  double voxel_, radius_;
  std::vector<std::unique_ptr<Stored>> cache_;
  std::unique_ptr<std::once_flag[]> loaded_;
};

/// One pair's part of a training step: its losses and counts, and whether it backpropagated.
struct PairOutcome {
  double coarse = 0.0, fine = 0.0, rotation = 0.0, total = 0.0, coarseBackbone = 0.0;
  double coarsePrecision = 0.0, coarseBackbonePrecision = 0.0;
  long gtNodeCorrespondences = 0, patchPairs = 0, refPoints = 0, srcPoints = 0;
  double dataSeconds = 0.0, forwardSeconds = 0.0, backwardSeconds = 0.0;
  bool backpropagated = false;
  std::string message;  ///< a skipped pair's reason
};

/// One pair of a training step on @p model: draws a training pair and its augmentation with a
/// generator seeded by @p seed, runs forward and backward, and adds the loss scaled by @p share
/// to the model's gradients. Runs on a worker thread: touches nothing but the model, its
/// arguments and the (thread-safe) pair source.
PairOutcome trainOnePair(ParenetModel& model, PairSource& data, std::uint64_t seed,
                         const ParenetConfig& netConfig, const TrainerConfig& config, double share);

}  // namespace pare::trainer_detail
