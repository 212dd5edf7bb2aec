#pragma once

#include <functional>
// Private: the PARE-Net network (backbone, transformer, point matching) and its inference pass.

#include <pare/learned/parenet.hpp>
#include <pare/progress.hpp>

#include <torch/torch.h>

#include <filesystem>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "backbone.hpp"
#include "geometric_transformer.hpp"
#include "hypothesis_proposer.hpp"
#include "point_matching.hpp"
#include "point_partition.hpp"
#include "superpoint_matching.hpp"

namespace pare::learned {

/// Everything one inference produces, stage by stage (tensors on CPU).
struct InferenceOutput {
  BackboneOutput backbone;
  Partition refPartition, srcPartition;
  TransformerOutput coarse;
  NodeCorrespondences nodeCorrespondences;
  torch::Tensor matchingScores;  ///< [P, K, K]
  ProposerOutput fine;
  std::vector<std::pair<std::string, double>> timings;  ///< seconds per stage
  bool cancelled = false;
};

/// The loss terms of one training step (spec §6.5) and what they were computed on.
struct TrainingLosses {
  torch::Tensor coarse, fine, rotation,
      total;  ///< scalars; total = coarse + fine + rotation (+ aux)
  /// Circle loss on the backbone's own coarse features (normalised riFeatsC), before the
  /// transformer: a training aid, not in the spec (weight 0 = off, the reference's loss).
  torch::Tensor coarseBackbone;
  int64_t numGtNodeCorrespondences = 0;  ///< §6.1 pairs with overlap > 0
  int64_t numPatchPairs = 0;             ///< GT pairs used for the fine losses (<= 128)
  double coarsePrecision = 0.0;  ///< predicted (inference-mode) node matches that are GT pairs
  double coarseBackbonePrecision =
      0.0;  ///< the same, matching the backbone's coarse features (aux on)
};

/// The network; child names ("backbone", "transformer", "point_matching") and all parameter
/// names equal the reference implementation's state-dict keys.
class ParenetNetImpl : public torch::nn::Module {
public:
  explicit ParenetNetImpl(const ParenetConfig& config);
  /// Inference from a preprocessed pyramid (spec §0b steps 3-10). Call under NoGradGuard, eval().
  /// @p onCoarse, when given, sees the output right after superpoint matching.
  InferenceOutput infer(const PyramidTensors& pyramid, ProgressScope& progress,
                        const std::function<void(const InferenceOutput&)>& onCoarse = {});
  /// One training forward (spec §6, train mode, grad enabled): the three losses of the pair
  /// whose ground truth maps src to ref (@p T_ref_src [4,4] float). The GT patch pairs (overlap
  /// > 0.1, at most 128) are drawn with @p rng (so a run is reproducible from its seed).
  /// @p backboneCoarseWeight > 0 adds that multiple of TrainingLosses::coarseBackbone to total.
  TrainingLosses trainingLosses(const PyramidTensors& pyramid, const torch::Tensor& T_ref_src,
                                std::mt19937_64& rng, double backboneCoarseWeight = 0.0);

  Backbone backbone{nullptr};
  GeometricTransformer transformer{nullptr};
  PointDualMatching point_matching{nullptr};  // NOLINT: reference key name
  ParenetConfig config;
};
TORCH_MODULE(ParenetNet);

}  // namespace pare::learned

namespace pare {
/// The opaque model handle of the public API.
class ParenetModel {
public:
  explicit ParenetModel(const ParenetConfig& config) : net(config) { net->eval(); }
  mutable learned::ParenetNet net;  ///< mutable: inference on a const model (under mutex)
  mutable std::mutex mutex;         ///< one forward at a time per model
  std::filesystem::path file;       ///< the file it was loaded from ("" when made or imported)
};
}  // namespace pare
