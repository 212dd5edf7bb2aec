#include "parenet_model.hpp"

#include <chrono>

namespace pare::learned {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Rows [begin, begin + n) of a stacked tensor.
torch::Tensor rows(const torch::Tensor& t, int64_t begin, int64_t n) { return t.narrow(0, begin, n); }

/// Appends one zero row (the sentinel target of padded patch slots, spec §4.5).
torch::Tensor padded(const torch::Tensor& t) {
  std::vector<int64_t> shape(t.sizes().begin(), t.sizes().end());
  shape[0] = 1;
  return torch::cat({t, torch::zeros(shape, t.options())}, 0);
}

struct CloudView {
  torch::Tensor pointsL1, nodes, riFeatsF, mScores, equivFeats, riFeatsC;
};

CloudView cloudView(const PyramidTensors& p, const BackboneOutput& b, bool ref, bool encoderFeatures) {
  const int64_t n1 = p.lengths[1][ref ? 0 : 1], o1 = ref ? 0 : p.lengths[1][0];
  const int64_t n3 = p.lengths[3][ref ? 0 : 1], o3 = ref ? 0 : p.lengths[3][0];
  CloudView v;
  v.pointsL1 = rows(p.points[1], o1, n1);
  v.nodes = rows(p.points[3], o3, n3);
  v.riFeatsF = rows(b.riFeatsF, o1, n1);
  v.mScores = rows(b.mScores, o1, n1);
  v.equivFeats = rows(encoderFeatures ? b.featsL1 : b.reFeatsF, o1, n1);
  v.riFeatsC = rows(b.riFeatsC, o3, n3);
  return v;
}

struct Patches {
  torch::Tensor indices, masks, points, feats, scores, equiv;
};

/// Gathers the patches of the matched nodes with the zero padding row (spec §5.1).
Patches gatherPatches(const CloudView& v, const Partition& part, const torch::Tensor& nodeIdx) {
  Patches g;
  g.indices = part.nodeKnnIndices.index_select(0, nodeIdx);  // [P, K], sentinel = N1
  g.masks = part.nodeKnnMasks.index_select(0, nodeIdx);
  const auto flat = g.indices.reshape({-1});
  const auto shape = [&](const torch::Tensor& src) {
    std::vector<int64_t> s = {g.indices.size(0), g.indices.size(1)};
    for (int64_t d = 1; d < src.dim(); ++d) s.push_back(src.size(d));
    return s;
  };
  const auto take = [&](const torch::Tensor& src) {
    const torch::Tensor p = padded(src);
    return p.index_select(0, flat).reshape(shape(p));
  };
  g.points = take(v.pointsL1);
  g.feats = take(v.riFeatsF);
  g.scores = take(v.mScores);
  g.equiv = take(v.equivFeats);
  return g;
}

}  // namespace

ParenetNetImpl::ParenetNetImpl(const ParenetConfig& cfg) : config(cfg) {
  backbone = register_module("backbone", Backbone(cfg));
  transformer = register_module("transformer", GeometricTransformer(cfg));
  point_matching = register_module("point_matching", PointDualMatching(3 * cfg.fineChannels()));
}

InferenceOutput ParenetNetImpl::infer(const PyramidTensors& pyramid, ProgressScope& progress) {
  InferenceOutput out;
  const auto stage = [&](const char* name, Clock::time_point t0, float done) {
    out.timings.emplace_back(name, secondsSince(t0));
    if (!progress.report(done, name)) out.cancelled = true;
    return !out.cancelled;
  };
  auto t0 = Clock::now();
  out.backbone = backbone->forward(pyramid);
  if (!stage("backbone", t0, 0.6f)) return out;
  t0 = Clock::now();
  const bool enc = config.encoderFeaturesForHypotheses;
  const CloudView ref = cloudView(pyramid, out.backbone, true, enc);
  const CloudView src = cloudView(pyramid, out.backbone, false, enc);
  out.refPartition = pointToNodePartition(ref.pointsL1, ref.nodes, config.numPointsInPatch);
  out.srcPartition = pointToNodePartition(src.pointsL1, src.nodes, config.numPointsInPatch);
  if (!stage("partition", t0, 0.62f)) return out;
  t0 = Clock::now();
  out.coarse = transformer->forward(ref.nodes, src.nodes, ref.riFeatsC, src.riFeatsC);
  if (!stage("transformer", t0, 0.8f)) return out;
  t0 = Clock::now();
  out.nodeCorrespondences = superpointMatching(out.coarse.refFeats, out.coarse.srcFeats, out.refPartition.nodeMasks,
                                               out.srcPartition.nodeMasks, config.numCorrespondences);
  if (!stage("superpoint matching", t0, 0.82f)) return out;
  t0 = Clock::now();
  const Patches pr = gatherPatches(ref, out.refPartition, out.nodeCorrespondences.refIndices);
  const Patches ps = gatherPatches(src, out.srcPartition, out.nodeCorrespondences.srcIndices);
  out.matchingScores = point_matching->forward(pr.feats, ps.feats, pr.masks, ps.masks, pr.scores, ps.scores);
  if (!stage("point matching", t0, 0.88f)) return out;
  t0 = Clock::now();
  out.fine = proposeAndRefine(out.matchingScores, pr.points, ps.points, pr.masks, ps.masks, pr.indices, ps.indices,
                              pr.equiv, ps.equiv, config);
  stage("hypotheses", t0, 1.0f);
  return out;
}

}  // namespace pare::learned
