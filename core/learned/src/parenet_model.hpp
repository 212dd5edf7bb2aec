#pragma once
// Private: the PARE-Net network (backbone, transformer, point matching) and its inference pass.

#include <pare/learned/parenet.hpp>
#include <pare/progress.hpp>

#include "backbone.hpp"
#include "geometric_transformer.hpp"
#include "hypothesis_proposer.hpp"
#include "point_matching.hpp"
#include "point_partition.hpp"
#include "superpoint_matching.hpp"

#include <torch/torch.h>

#include <mutex>
#include <string>
#include <vector>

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

/// The network; child names ("backbone", "transformer", "point_matching") and all parameter
/// names equal the reference implementation's state-dict keys.
class ParenetNetImpl : public torch::nn::Module {
public:
  explicit ParenetNetImpl(const ParenetConfig& config);
  /// Inference from a preprocessed pyramid (spec §0b steps 3-10). Call under NoGradGuard, eval().
  InferenceOutput infer(const PyramidTensors& pyramid, ProgressScope& progress);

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
  mutable std::mutex mutex;  ///< one forward at a time per model
};
}  // namespace pare
