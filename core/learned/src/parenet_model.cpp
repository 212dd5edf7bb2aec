#include "parenet_model.hpp"

#include <chrono>

#include "losses.hpp"

namespace pare::learned {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Rows [begin, begin + n) of a stacked tensor.
torch::Tensor rows(const torch::Tensor& t, int64_t begin, int64_t n) {
  return t.narrow(0, begin, n);
}

/// Appends one zero row (the sentinel target of padded patch slots, spec §4.5).
torch::Tensor padded(const torch::Tensor& t) {
  std::vector<int64_t> shape(t.sizes().begin(), t.sizes().end());
  shape[0] = 1;
  return torch::cat({t, torch::zeros(shape, t.options())}, 0);
}

struct CloudView {
  torch::Tensor pointsL1, nodes, riFeatsF, mScores, equivFeats, riFeatsC;
};

CloudView cloudView(const PyramidTensors& p, const BackboneOutput& b, bool ref,
                    bool encoderFeatures) {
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

/// Rows of @p src (plus the zero padding row) gathered by patch indices [P, K] -> [P, K, ...].
torch::Tensor gatherPadded(const torch::Tensor& src, const torch::Tensor& indices) {
  std::vector<int64_t> shape = {indices.size(0), indices.size(1)};
  for (int64_t d = 1; d < src.dim(); ++d) shape.push_back(src.size(d));
  return padded(src).index_select(0, indices.reshape({-1})).reshape(shape);
}

/// Gathers the patches of the matched nodes with the zero padding row (spec §5.1).
Patches gatherPatches(const CloudView& v, const Partition& part, const torch::Tensor& nodeIdx) {
  Patches g;
  g.indices = part.nodeKnnIndices.index_select(0, nodeIdx);  // [P, K], sentinel = N1
  g.masks = part.nodeKnnMasks.index_select(0, nodeIdx);
  const auto take = [&g](const torch::Tensor& src) { return gatherPadded(src, g.indices); };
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

InferenceOutput ParenetNetImpl::infer(const PyramidTensors& pyramid, ProgressScope& progress,
                                      const std::function<void(const InferenceOutput&)>& onCoarse) {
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
  out.nodeCorrespondences =
      superpointMatching(out.coarse.refFeats, out.coarse.srcFeats, out.refPartition.nodeMasks,
                         out.srcPartition.nodeMasks, config.numCorrespondences);
  if (!stage("superpoint matching", t0, 0.82f)) return out;
  if (onCoarse) onCoarse(out);
  t0 = Clock::now();
  const Patches pr = gatherPatches(ref, out.refPartition, out.nodeCorrespondences.refIndices);
  const Patches ps = gatherPatches(src, out.srcPartition, out.nodeCorrespondences.srcIndices);
  out.matchingScores =
      point_matching->forward(pr.feats, ps.feats, pr.masks, ps.masks, pr.scores, ps.scores);
  if (!stage("point matching", t0, 0.88f)) return out;
  t0 = Clock::now();
  out.fine = proposeAndRefine(out.matchingScores, pr.points, ps.points, pr.masks, ps.masks,
                              pr.indices, ps.indices, pr.equiv, ps.equiv, config);
  stage("hypotheses", t0, 1.0f);
  return out;
}

TrainingLosses ParenetNetImpl::trainingLosses(const PyramidTensors& pyramid,
                                              const torch::Tensor& T_ref_src, std::mt19937_64& rng,
                                              double backboneCoarseWeight) {
  TrainingLosses L;
  const BackboneOutput b = backbone->forward(pyramid);
  // Training hands the RE-head features (F-tilde) to the rotation loss (spec §3.9, §6.4).
  const CloudView ref = cloudView(pyramid, b, true, false);
  const CloudView src = cloudView(pyramid, b, false, false);
  Partition rp, sp;
  {
    torch::NoGradGuard noGrad;
    rp = pointToNodePartition(ref.pointsL1, ref.nodes, config.numPointsInPatch);
    sp = pointToNodePartition(src.pointsL1, src.nodes, config.numPointsInPatch);
  }
  const TransformerOutput coarse =
      transformer->forward(ref.nodes, src.nodes, ref.riFeatsC, src.riFeatsC);
  const torch::Tensor T = T_ref_src.to(torch::kFloat32);
  GtNodeCorrespondences gt;
  {
    torch::NoGradGuard noGrad;
    const auto patchPoints = [](const CloudView& v, const Partition& p) {
      return gatherPadded(v.pointsL1, p.nodeKnnIndices);
    };
    gt = gtNodeCorrespondences(ref.nodes, src.nodes, patchPoints(ref, rp), patchPoints(src, sp),
                               rp.nodeKnnMasks, sp.nodeKnnMasks, rp.nodeMasks, sp.nodeMasks, T,
                               config.gtMatchingRadius);
  }
  L.numGtNodeCorrespondences = gt.indices.size(0);
  L.coarse = coarseCircleLoss(coarse.refFeats, coarse.srcFeats, gt, ref.nodes.size(0),
                              src.nodes.size(0), config);
  // Logging only: how many of the inference-mode node matches are GT pairs.
  const auto precision = [&](const torch::Tensor& refFeats, const torch::Tensor& srcFeats) {
    torch::NoGradGuard noGrad;
    const NodeCorrespondences pred =
        superpointMatching(refFeats.detach(), srcFeats.detach(), rp.nodeMasks, sp.nodeMasks,
                           config.numCorrespondences);
    if (pred.refIndices.numel() == 0 || gt.indices.size(0) == 0) return 0.0;
    const int64_t ns = src.nodes.size(0);
    const torch::Tensor gtKey = gt.indices.select(1, 0) * ns + gt.indices.select(1, 1);
    const torch::Tensor predKey = pred.refIndices * ns + pred.srcIndices;
    return torch::isin(predKey, gtKey).to(torch::kDouble).mean().item<double>();
  };
  L.coarsePrecision = precision(coarse.refFeats, coarse.srcFeats);
  if (backboneCoarseWeight > 0.0) {
    namespace F = torch::nn::functional;
    const auto unit = F::NormalizeFuncOptions().dim(1);
    const torch::Tensor r = F::normalize(ref.riFeatsC, unit), s = F::normalize(src.riFeatsC, unit);
    L.coarseBackbone = coarseCircleLoss(r, s, gt, ref.nodes.size(0), src.nodes.size(0), config);
    L.coarseBackbonePrecision = precision(r, s);
  } else {
    L.coarseBackbone = torch::zeros({}, L.coarse.options());
  }
  // GT patch pairs for the fine losses: overlap > threshold, at most numTrainingPatchPairs.
  std::vector<int64_t> chosen;
  {
    const torch::Tensor keep =
        torch::nonzero(gt.overlaps > config.gtOverlapThreshold).reshape({-1}).contiguous();
    const int64_t* k = keep.data_ptr<int64_t>();
    chosen.assign(k, k + keep.numel());
    if (static_cast<int64_t>(chosen.size()) > config.numGtCorrespondences) {
      std::shuffle(chosen.begin(), chosen.end(), rng);
      chosen.resize(static_cast<std::size_t>(config.numGtCorrespondences));
    }
  }
  L.numPatchPairs = static_cast<int64_t>(chosen.size());
  const auto zero = torch::zeros({}, L.coarse.options());
  if (chosen.empty()) {
    L.fine = zero;
    L.rotation = zero;
  } else {
    const torch::Tensor sel = torch::tensor(chosen, torch::kInt64);
    const torch::Tensor pairs = gt.indices.index_select(0, sel);
    const Patches pr = gatherPatches(ref, rp, pairs.select(1, 0).contiguous());
    const Patches ps = gatherPatches(src, sp, pairs.select(1, 1).contiguous());
    const torch::Tensor scores =
        point_matching->forward(pr.feats, ps.feats, pr.masks, ps.masks, pr.scores, ps.scores);
    PatchPairMaps maps;
    {
      torch::NoGradGuard noGrad;
      maps = patchPairMaps(pr.points, ps.points, pr.masks, ps.masks, T, config);
    }
    L.fine = pointMatchingLoss(scores, maps, pr.masks, ps.masks, pr.scores, ps.scores);
    L.rotation = rotationLoss(pr.equiv, ps.equiv, maps, T.narrow(0, 0, 3).narrow(1, 0, 3), config);
  }
  L.total = L.coarse + L.fine + L.rotation;
  if (backboneCoarseWeight > 0.0) L.total = L.total + backboneCoarseWeight * L.coarseBackbone;
  return L;
}

}  // namespace pare::learned
