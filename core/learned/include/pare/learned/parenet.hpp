#pragma once
/// @file parenet.hpp
/// @brief PARE-Net models (load, save, import reference weights, inspect) and the learned
///        registration engine. No torch type appears here: the model is an opaque handle.

#include <pare/learned/parenet_config.hpp>
#include <pare/registration/engine.hpp>
#include <pare/registration/input_check.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace pare {

class ParenetModel;  ///< opaque: owns the LibTorch modules (defined in core/learned/src)

/// @brief A model with the reference default initialisation, seeded (no training).
[[nodiscard]] std::shared_ptr<ParenetModel> makeParenetModel(const ParenetConfig& config,
                                                             std::uint64_t seed = 7351);

/// @brief Loads weights saved by saveParenetModel(). The config is read from the file.
/// @throws pare::ModelLoadError naming the file: missing, not a PARE Workbench model, wrong
///         format version, corrupt data, tensors that do not match the stored config.
[[nodiscard]] std::shared_ptr<ParenetModel> loadParenetModel(const std::filesystem::path& file);

/// @brief True when @p file is one of our model files (any format version, damaged or not):
///        it carries our format tag.
[[nodiscard]] bool isParenetModelFile(const std::filesystem::path& file);

/// @brief Saves config and weights (our format, versioned, with a checksum), atomically.
void saveParenetModel(const ParenetModel& model, const std::filesystem::path& file);

/// @brief Imports weights in the reference implementation's state-dict key naming: either a
///        folder with `weights/index.json` + one .npy per key (the parity fixtures' layout) or a
///        folder of `<key>.npy` files, or a PyTorch checkpoint (`.pth`/`.pth.tar`/`.pt`, a state
///        dict or a dict holding one under "model"/"state_dict").
/// @throws pare::ModelLoadError on a missing key, an unexpected key, or a shape mismatch.
[[nodiscard]] std::shared_ptr<ParenetModel> importReferenceWeights(
    const std::filesystem::path& source, const ParenetConfig& config);

[[nodiscard]] const ParenetConfig& modelConfig(const ParenetModel& model);

struct ModuleParameterCount {
  std::string module;  ///< e.g. "backbone.encoder2_1"
  std::int64_t count = 0;
};
/// @brief Trainable parameters per module (BN statistics are buffers and not counted).
[[nodiscard]] std::vector<ModuleParameterCount> parameterCounts(const ParenetModel& model);
[[nodiscard]] std::int64_t totalParameterCount(const ParenetModel& model);

/// @brief Sets the torch intra-op thread count (0 = all cores) and, once per process, the
///        allocator tuning for large tensors and a single-threaded BLAS (torch's threads call
///        it; a second thread pool inside the BLAS only oversubscribes the cores). The engine
///        and the trainer call it. Returns the thread count now in effect.
int configureTorchThreads(int numThreads);

/// @brief What a PARE-Net run on a pair will cost, predicted before it runs.
struct ParenetRunEstimate {
  PyramidCounts source;
  PyramidCounts target;
  /// Predicted peak resident memory of the run [bytes]: a fixed part (libraries, model,
  /// buffers) plus the coarse attention, which grows with the square of the superpoint counts.
  /// Fitted to `pare bench` on the demo pair tiled 1-8x (28k-223k input points: 373-1240 MB,
  /// within 2 %).
  double peakMemoryBytes = 0.0;
};
[[nodiscard]] ParenetRunEstimate estimateParenetRun(const ParenetConfig& config,
                                                    const PointCloud& source,
                                                    const PointCloud& target);

/// @brief Why PARE-Net with @p config should not run on this pair, or "": a cloud gives fewer than
///        @p fewestSuperpoints or more than @p mostSuperpoints superpoints, or its points lie
///        more than 4 input voxels apart (median). The default engines then run FPFH instead.
[[nodiscard]] std::string parenetScaleProblem(const ParenetConfig& config, const PointCloud& source,
                                              const PointCloud& target,
                                              std::size_t fewestSuperpoints,
                                              std::size_t mostSuperpoints);

/// @brief Settings of the learned engine around the network.
struct ParenetEngineConfig {
  bool voxelizeInput = true;  ///< voxelise each cloud at v0 unless it already is (>= 95 % kept)
  /// Build the k-NN tables by replaying the reference's brute-force heap search (bit-identical
  /// to the official preprocessing, ties included; O(n²), parity checks and small clouds) instead
  /// of the kd-tree (same neighbours up to the order of equally distant points).
  bool referenceKnnOrder = false;
  int numThreads = 0;  ///< 0 = all cores
  /// Hypothesis verification (ours, not in the paper): the LGR pose and the best distinct
  /// hypotheses (by LGR inliers) are each refined by point-to-plane ICP at the input voxel v0,
  /// the distinct results again at 0.4 v0, and the pose that then fits most source points
  /// within 0.4 v0 wins. Off = the reference's LGR pose, as the paper evaluates it.
  bool verifyWithIcp = true;
  int verifyCandidates = 16;  ///< poses refined: the LGR pose + up to this many - 1 hypotheses
  /// Grid-placement consensus (ours, not in the paper). The pyramid's grids start at each
  /// cloud's minimum corner (spec §2.2), and where they fall can decide a pair: a learned model
  /// may register it in one placement and slide in the next. With K > 1 the whole run (network
  /// and verification) is repeated for K placements: the reference's, then grids that start
  /// kGridShiftsInVoxels[k] input voxels below each cloud's minimum on every axis and are shared
  /// by all levels. The point matches of all runs (in the clouds' own frames whatever the
  /// placement) are pooled, and the run whose pose has the most pooled matches within
  /// consensusRadius wins; its result is returned with a note of every run's support.
  /// 1 = the reference alone (the parity tests and the trainer's validation run that way).
  /// Costs up to K times one run (earlyExitMargin stops it sooner). Default 8: the shipped 5 cm
  /// model registers one real pair in 3 of 9 placements alone, and all seven real pairs, turned
  /// or not, with the consensus of 8 (resources/models/MODEL_CARD.md).
  int gridPlacements = 8;
  /// The placements run are firstGridPlacement ... firstGridPlacement + gridPlacements - 1
  /// (e.g. 3 with 1 placement: that placement alone, to inspect it).
  int firstGridPlacement = 0;
  double consensusRadius = 0.1;  ///< [m] a pooled match supports a pose within this distance
  /// Early exit of the consensus: after each placement from the second on, stop when at least
  /// two runs reach the pooled pick's pose and it has at least this many times the pooled
  /// support of any clearly different run pose. 0 runs all gridPlacements.
  double earlyExitMargin = 2.0;
  static constexpr int kMaxGridPlacements = 8;
  /// Shift of placement k (k >= 1), in input voxels; the first four are spread over the
  /// coarsest cell (8 voxels), the rest fill in between.
  static constexpr double kGridShiftsInVoxels[kMaxGridPlacements] = {0.0, 2.6, 4.6, 7.0,
                                                                     2.2, 3.4, 5.8, 8.2};
};

/// @brief PARE-Net registration on the Engine interface. Fills superpoints, superpoint matches,
///        point matches (the output set H), every hypothesis with its inlier count, the winner,
///        the refined transform and per-stage timings.
/// @note Runs under NoGradGuard in eval mode. Ground truth is never an input.
class ParenetEngine final : public Engine {
public:
  explicit ParenetEngine(std::shared_ptr<const ParenetModel> model,
                         ParenetEngineConfig config = {});
  [[nodiscard]] std::string name() const override { return "parenet"; }
  /// The network's configuration (the model file's).
  [[nodiscard]] const ParenetConfig& networkConfig() const { return modelConfig(*model_); }
  [[nodiscard]] RegistrationResult run(const RegistrationInput& input,
                                       const ProgressFn& progress = {}) const override;

private:
  /// One run of the network (and the verification) with the grids of placement @p placement.
  [[nodiscard]] RegistrationResult runPlacement(const RegistrationInput& input,
                                                ProgressScope progress, int placement) const;
  std::shared_ptr<const ParenetModel> model_;
  ParenetEngineConfig config_;
};

}  // namespace pare
