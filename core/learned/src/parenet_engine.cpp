// ParenetEngine: preprocessing, network inference and the RegistrationResult contract.
#include <pare/error.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/geometry/voxel_grid.hpp>
#include <pare/registration/consensus.hpp>
#include <pare/registration/pose_verification.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "parenet_model.hpp"
#include "preprocessing.hpp"

namespace pare {
namespace {

using Clock = std::chrono::steady_clock;

/// The cloud at the network's input voxel, unless it is already that sparse (>= 95 % kept).
/// The grid starts at @p origin when one is given, else at the cloud's minimum.
std::vector<Eigen::Vector3f> networkInput(const PointCloud& cloud, const ParenetConfig& c,
                                          bool voxelize,
                                          const std::optional<Eigen::Vector3f>& origin) {
  if (!voxelize) return cloud.points;
  auto v = gridSubsample(cloud.points, static_cast<float>(c.initVoxelSize),
                         VoxelOrder::AscendingKey, origin);
  if (static_cast<double>(v.size()) >= 0.95 * static_cast<double>(cloud.size()))
    return cloud.points;
  return v;
}

std::vector<Eigen::Vector3f> toPoints(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kFloat32).contiguous();
  std::vector<Eigen::Vector3f> out(static_cast<std::size_t>(c.size(0)));
  const float* d = c.data_ptr<float>();
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  return out;
}

Eigen::Isometry3d toIsometry(const torch::Tensor& T) {
  const torch::Tensor c = T.to(torch::kFloat64).contiguous();
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) m(r, k) = c[r][k].item<double>();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = m.topLeftCorner<3, 3>();
  out.translation() = m.topRightCorner<3, 1>();
  return out;
}

void fillSuperpoints(const learned::PyramidTensors& p, RegistrationResult& r) {
  const int64_t n3r = p.lengths[3][0], n3s = p.lengths[3][1];
  r.targetSuperpoints = toPoints(p.points[3].narrow(0, 0, n3r));
  r.sourceSuperpoints = toPoints(p.points[3].narrow(0, n3r, n3s));
}

void fillSuperpointMatches(const learned::InferenceOutput& o, RegistrationResult& r) {
  r.superpointMatches.clear();
  const auto& nc = o.nodeCorrespondences;
  for (int64_t i = 0; i < nc.refIndices.size(0); ++i) {
    r.superpointMatches.push_back({static_cast<int>(nc.srcIndices[i].item<int64_t>()),
                                   static_cast<int>(nc.refIndices[i].item<int64_t>()),
                                   nc.scores[i].item<float>()});
  }
}

/// Hands the result so far to the input's partial-result callback.
void reportPartial(const RegistrationInput& input, const RegistrationResult& r, const char* stage) {
  if (!input.onPartialResult) return;
  RegistrationResult partial = r;
  partial.status = RegistrationStatus::TooFewMatches;
  partial.message = std::string("partial: ") + stage;
  input.onPartialResult(partial);
}

void fillMatches(const learned::InferenceOutput& o, const learned::PyramidTensors& p,
                 RegistrationResult& r) {
  fillSuperpoints(p, r);
  fillSuperpointMatches(o, r);
  const auto src = toPoints(o.fine.srcCorrPoints), tgt = toPoints(o.fine.refCorrPoints);
  const torch::Tensor scores = o.fine.corrScores.to(torch::kFloat32).contiguous();
  const torch::Tensor patch = o.fine.corrTriplets.select(1, 0).contiguous();
  for (std::size_t i = 0; i < src.size(); ++i) {
    r.pointMatches.push_back({src[i], tgt[i], scores.data_ptr<float>()[i],
                              static_cast<int>(patch.data_ptr<int64_t>()[i])});
  }
  const int64_t numVoters = o.fine.voterTriplets.size(0);
  const torch::Tensor ratio = o.fine.inlierRatio.to(torch::kFloat64).contiguous();
  for (int64_t i = 0; i < o.fine.hypotheses.size(0); ++i) {
    r.hypotheses.push_back({toIsometry(o.fine.hypotheses[i]),
                            static_cast<int>(std::lround(ratio.data_ptr<double>()[i] *
                                                         static_cast<double>(numVoters))),
                            {static_cast<int>(i)},
                            {}});
  }
  r.numHypothesesScored = r.hypotheses.size();
  r.winningHypothesis = static_cast<int>(o.fine.best);
}

void summarizeFit(const ParenetConfig& c, RegistrationResult& r) {
  const double tau2 = c.acceptanceRadius * c.acceptanceRadius;
  double sum = 0.0;
  std::size_t inliers = 0;
  for (const auto& m : r.pointMatches) {
    const double d2 =
        (r.T_target_source * m.source.cast<double>() - m.target.cast<double>()).squaredNorm();
    if (d2 < tau2) {
      ++inliers;
      sum += d2;
    }
  }
  r.numInliers = inliers;
  r.inlierRmse = inliers ? std::sqrt(sum / static_cast<double>(inliers)) : 0.0;
}

/// Two poses closer than this (rotation, and translation in input voxels) are one candidate.
constexpr double kDistinctDeg = 5.0;
constexpr double kDistinctVoxels = 4.0;

/// The hypothesis to show for a refined pose @p T: the hypothesis its start came from when there
/// is one (@p startHypothesis >= 0), else (the start was the LGR pose) the hypothesis nearest to
/// @p T among those within the distinct-pose limits; -1 when none is.
int hypothesisNear(const RegistrationResult& r, int startHypothesis, const Eigen::Isometry3d& T,
                   double v0) {
  if (startHypothesis >= 0) return startHypothesis;
  int nearest = -1;
  double nearestDeg = kDistinctDeg;
  for (std::size_t i = 0; i < r.hypotheses.size(); ++i) {
    const Eigen::Isometry3d& H = r.hypotheses[i].T_target_source;
    if (!posesWithin(H, T, kDistinctDeg, kDistinctVoxels * v0)) continue;
    const double deg = rotationAngleDeg(H.inverse() * T);
    if (nearest < 0 || deg < nearestDeg) {
      nearest = static_cast<int>(i);
      nearestDeg = deg;
    }
  }
  return nearest;
}

/// Hypothesis verification (ParenetEngineConfig::verifyWithIcp). Returns false when cancelled.
bool verifyWithIcp(const RegistrationInput& input, const ParenetConfig& c,
                   const ParenetEngineConfig& ec, const ProgressScope& progress,
                   RegistrationResult& r) {
  const auto t0 = Clock::now();
  const double v0 = c.initVoxelSize;
  // Starts: the LGR pose, then hypotheses by falling LGR support, skipping any as close to one
  // already taken as two distinct candidates may be (ICP would bring them to the same pose).
  std::vector<Eigen::Isometry3d> starts{r.T_target_source};
  std::vector<int> hypothesisOf{-1}, rankOf{-1};
  std::vector<int> order(r.hypotheses.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return r.hypotheses[static_cast<std::size_t>(a)].numInliers >
           r.hypotheses[static_cast<std::size_t>(b)].numInliers;
  });
  for (std::size_t k = 0; k < order.size() && static_cast<int>(starts.size()) < ec.verifyCandidates;
       ++k) {
    const Eigen::Isometry3d& T = r.hypotheses[static_cast<std::size_t>(order[k])].T_target_source;
    const bool known = std::any_of(starts.begin(), starts.end(), [&](const Eigen::Isometry3d& x) {
      return posesWithin(x, T, kDistinctDeg, kDistinctVoxels * v0);
    });
    if (known) continue;
    starts.push_back(T);
    hypothesisOf.push_back(order[k]);
    rankOf.push_back(static_cast<int>(k));
  }
  PoseVerificationConfig vc;
  vc.voxelSize = v0;
  vc.numThreads = ec.numThreads;
  const ProgressFn fn = [&progress](float f, const std::string& stage) {
    return progress.sub(0.0f, 1.0f).report(f, stage);
  };
  const PoseVerification v = verifyPoses(*input.source, *input.target, starts, vc, fn);
  r.timings.push_back(
      {"icp verification", std::chrono::duration<double>(Clock::now() - t0).count()});
  if (v.cancelled) return false;
  if (v.poses.empty() || v.poses.front().fit < 3) {
    r.notes.push_back("ICP verification: no pose has 3 or more source points within " +
                      std::to_string(v.fineDistance) + " m of the target; the LGR pose is kept");
    return true;
  }
  const VerifiedPose& best = v.poses.front();
  r.T_target_source = best.T_target_source;
  r.fitness = best.fitness;
  // The runner-up: the best-fitting pose clearly different from the chosen one (as far apart as
  // two starts must be), not a neighbour that ICP left a fraction of a degree away.
  const auto runnerUp =
      std::find_if(v.poses.begin() + 1, v.poses.end(), [&](const VerifiedPose& x) {
        return !posesWithin(x.T_target_source, best.T_target_source, kDistinctDeg,
                            kDistinctVoxels * v0);
      });
  r.fitCheck = PoseFitCheck{best.fitness, runnerUp == v.poses.end() ? 0.0 : runnerUp->fitness,
                            v.poses.size(), v.fineDistance, -1};
  if (runnerUp != v.poses.end()) {
    r.fitCheck->runnerUpHypothesis =
        hypothesisNear(r, hypothesisOf[runnerUp->start], runnerUp->T_target_source, v0);
  }
  const int h = hypothesisOf[best.start];
  if (h >= 0) r.winningHypothesis = h;
  char rival[64];
  if (runnerUp == v.poses.end())
    std::snprintf(rival, sizeof rival, "no clearly different pose fits");
  else
    std::snprintf(rival, sizeof rival, "the best clearly different pose %.1f %%",
                  100.0 * runnerUp->fitness);
  char note[320];
  std::snprintf(note, sizeof note,
                "ICP verification: %zu distinct poses from %zu starts; the best fit (%.1f %% of "
                "the source within "
                "%.3g m; %s) refines %s",
                v.poses.size(), starts.size(), 100.0 * best.fitness, v.fineDistance, rival,
                h < 0 ? "the LGR pose"
                      : ("hypothesis " + std::to_string(h) + " (rank " +
                         std::to_string(rankOf[best.start] + 1) + " by LGR inliers)")
                            .c_str());
  r.notes.emplace_back(note);
  return true;
}

/// Grid origins of placement @p k: none (the reference's) for k = 0, else each cloud's minimum
/// corner lowered by the placement's shift on every axis.
learned::GridOrigins gridOrigins(const RegistrationInput& input, const ParenetConfig& c, int k) {
  if (k == 0) return {};
  const auto shift =
      static_cast<float>(ParenetEngineConfig::kGridShiftsInVoxels[k] * c.initVoxelSize);
  const auto lowered = [shift](const PointCloud& cloud) {
    return Eigen::Vector3f(computeBounds(cloud.points).min - Eigen::Vector3f::Constant(shift));
  };
  return {lowered(*input.target), lowered(*input.source)};
}

/// Adds the timings of @p from to @p into stage by stage (stages in the order first met).
void addTimings(const std::vector<StageTiming>& from, std::vector<StageTiming>& into) {
  for (const StageTiming& t : from) {
    auto it = std::find_if(into.begin(), into.end(),
                           [&t](const StageTiming& x) { return x.stage == t.stage; });
    if (it == into.end())
      into.push_back(t);
    else
      it->seconds += t.seconds;
  }
}

}  // namespace

ParenetEngine::ParenetEngine(std::shared_ptr<const ParenetModel> model, ParenetEngineConfig config)
    : model_(std::move(model)), config_(config) {
  if (!model_) throw InvalidInput("PARE-Net engine needs a model");
  const int maxK = ParenetEngineConfig::kMaxGridPlacements;
  if (config_.gridPlacements < 1 || config_.gridPlacements > maxK) {
    throw InvalidInput("grid placements must be between 1 and " + std::to_string(maxK) + ", got " +
                       std::to_string(config_.gridPlacements));
  }
  if (config_.firstGridPlacement < 0 ||
      config_.firstGridPlacement + config_.gridPlacements > maxK) {
    throw InvalidInput("grid placements " + std::to_string(config_.firstGridPlacement) + " to " +
                       std::to_string(config_.firstGridPlacement + config_.gridPlacements - 1) +
                       " do not exist (0 to " + std::to_string(maxK - 1) + ")");
  }
  if (!(config_.consensusRadius > 0.0) || !std::isfinite(config_.consensusRadius)) {
    throw InvalidInput("consensus radius must be a positive number of metres");
  }
  configureTorchThreads(config_.numThreads);
}

namespace {

/// How the runs so far agree: the pooled pick, how many runs reach its pose (as close as two
/// distinct candidates may be) and the best pooled support of a clearly different run pose.
struct Agreement {
  PooledSupport pooled;
  std::size_t best = 0;
  int agreeing = 0;
  std::size_t rival = 0;
  std::vector<bool> same;  ///< per run: reaches the pick's pose
};

Agreement agreement(const std::vector<RegistrationResult>& runs, double radius, double v0) {
  Agreement a;
  a.pooled = pooledSupport(runs, radius);
  a.best = static_cast<std::size_t>(
      std::max(a.pooled.best, 0));  // no pose at all: the first run says why
  const Eigen::Isometry3d& T = runs[a.best].T_target_source;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const bool ok = runs[k].status == RegistrationStatus::Ok;
    a.same.push_back(ok &&
                     posesWithin(runs[k].T_target_source, T, kDistinctDeg, kDistinctVoxels * v0));
    a.agreeing += a.same.back();
    if (ok && !a.same.back()) a.rival = std::max(a.rival, a.pooled.support[k]);
  }
  return a;
}

}  // namespace

RegistrationResult ParenetEngine::run(const RegistrationInput& input,
                                      const ProgressFn& progressFn) const {
  validateInput(input);
  const int K = config_.gridPlacements;
  ProgressScope progress(progressFn);
  const int first = config_.firstGridPlacement;
  if (K == 1) {
    RegistrationResult r = runPlacement(input, progress, first);
    if (first > 0) r.notes.push_back("grid placement " + std::to_string(first) + " alone");
    return r;
  }
  const double v0 = model_->net->config.initVoxelSize;
  std::optional<Agreement> early;  // set when the runs so far already decide
  std::vector<RegistrationResult> runs;
  std::vector<int> placementOf;  // runs skip a placement whose grids leave too few superpoints
  std::vector<std::string> skipped;
  for (int i = 0; i < K; ++i) {
    const int k = first + i;
    RegistrationInput placementInput = input;
    if (i > 0)
      placementInput.onPartialResult = nullptr;  // partial results show the first placement only
    const float from = static_cast<float>(i) / static_cast<float>(K),
                to = static_cast<float>(i + 1) / static_cast<float>(K);
    try {
      runs.push_back(runPlacement(placementInput, progress.sub(from, to), k));
      placementOf.push_back(k);
    } catch (const InvalidInput& e) {
      if (i == 0) throw;  // the first placement's verdict on the input stands
      skipped.push_back("placement " + std::to_string(k) + ": " + e.what());
      continue;
    }
    if (runs.back().status == RegistrationStatus::Cancelled) return runs.back();
    if (config_.earlyExitMargin > 0.0 && runs.size() >= 2 && i + 1 < K) {
      Agreement a = agreement(runs, config_.consensusRadius, v0);
      const double lead = static_cast<double>(a.pooled.support[a.best]);
      if (a.agreeing >= 2 && lead >= config_.earlyExitMargin * static_cast<double>(a.rival) &&
          lead > 0.0) {
        early = std::move(a);
        break;
      }
    }
  }
  // Pool the point matches of every run; each run's pose is scored by the pooled matches it fits.
  const auto tPick = Clock::now();
  const Agreement a = early ? *early : agreement(runs, config_.consensusRadius, v0);
  const PooledSupport& pooled = a.pooled;
  const std::size_t best = a.best;
  const std::vector<std::size_t>& support = pooled.support;
  RegistrationResult r = runs[best];
  // Every run's support, and how many agree with the winner.
  std::string perRun;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const bool ok = runs[k].status == RegistrationStatus::Ok;
    perRun += (k ? ", " : "") + std::to_string(placementOf[k]) + ": " +
              (ok ? std::to_string(support[k]) + (a.same[k] ? "*" : "") : std::string("no pose"));
  }
  const int agreeing = a.agreeing;
  const std::size_t rival = a.rival;
  const int winner = placementOf[best];
  char where[96] = "the reference's grids";
  if (winner > 0) {
    std::snprintf(where, sizeof where,
                  "grids shared by all levels, %.3g m below the minimum corners",
                  ParenetEngineConfig::kGridShiftsInVoxels[winner] * v0);
  }
  char note[480];
  std::snprintf(
      note, sizeof note,
      "grid consensus over %zu placements: placement %d (%s) wins with %zu of %zu pooled point "
      "matches "
      "within %.3g m; %d of %zu placements reach its pose; the best clearly different pose has %zu",
      runs.size(), winner, where, support[best], pooled.pooled, config_.consensusRadius, agreeing,
      runs.size(), rival);
  r.notes.emplace_back(note);
  if (early) {
    char lead[96] = "and no clearly different pose";
    if (rival > 0) {
      std::snprintf(lead, sizeof lead,
                    "with %.3g times the pooled support of any clearly different pose",
                    static_cast<double>(support[best]) / static_cast<double>(rival));
    }
    std::snprintf(note, sizeof note,
                  "grid consensus stopped after %zu of %d placements: %d agree, %s (%.3g asked)",
                  runs.size(), K, agreeing, lead, config_.earlyExitMargin);
    r.notes.emplace_back(note);
  }
  r.sizes.emplace_back("grid placements run", runs.size());
  r.notes.push_back("grid consensus support per placement (* = the chosen pose): " + perRun);
  for (const std::string& s : skipped) r.notes.push_back("grid consensus skipped " + s);
  r.timings.clear();
  for (const RegistrationResult& run : runs) addTimings(run.timings, r.timings);
  // Stages summed over the runs, plus the pick itself: the total stays the wall time.
  r.timings.push_back(
      {"grid consensus", std::chrono::duration<double>(Clock::now() - tPick).count()});
  return r;
}

RegistrationResult ParenetEngine::runPlacement(const RegistrationInput& input,
                                               ProgressScope progress, int placement) const {
  const ParenetConfig& c = model_->net->config;
  RegistrationResult r;
  r.engine = name();
  r.notes.push_back(
      "model " + (model_->file.empty() ? std::string("(not from a file)") : model_->file.string()) +
      ", config " + c.name);
  auto t0 = Clock::now();
  const learned::GridOrigins origins = gridOrigins(input, c, placement);
  const auto src = networkInput(*input.source, c, config_.voxelizeInput, origins.src);
  const auto ref = networkInput(*input.target, c, config_.voxelizeInput, origins.ref);
  if (!progress.report(0.02f, "preprocessing")) {
    r.status = RegistrationStatus::Cancelled;
    return r;
  }
  const learned::PyramidTensors pyramid = learned::buildPyramid(
      ref, src, c,
      config_.referenceKnnOrder ? learned::KnnOrder::ReferenceHeap : learned::KnnOrder::Fast,
      origins);
  r.timings.push_back({"preprocessing", std::chrono::duration<double>(Clock::now() - t0).count()});
  // The geometric embedding needs more superpoints than its angle neighbours (angle_k): say what
  // that means for the data instead of failing deep inside the network.
  const struct {
    const char* which;
    int index;  // into pyramid.lengths[level]: target 0, source 1
    const PointCloud& cloud;
  } clouds[] = {{"source", 1, *input.source}, {"target", 0, *input.target}};
  for (const auto& [which, index, cloud] : clouds) {
    const long nodes = pyramid.lengths[3][index];
    if (nodes <= c.angleK) {
      const CloudStats stats = cloudStats(cloud);
      char text[400];
      std::snprintf(text, sizeof text,
                    "the %s cloud (%.2f x %.2f x %.2f m) gives only %ld superpoints at PARE-Net's "
                    "%g m input voxel "
                    "(model config %s), at least %d are needed: this model is for room-scale "
                    "scans; for other "
                    "scales use the FPFH engine (--engine fpfh), which adapts its voxel",
                    which, stats.extent.x(), stats.extent.y(), stats.extent.z(), nodes,
                    c.initVoxelSize, c.name.c_str(), c.angleK + 1);
      throw InvalidInput(text);
    }
  }
  for (std::size_t l = 0; l < 4; ++l) {
    r.sizes.push_back({"L" + std::to_string(l) + " source points",
                       static_cast<std::size_t>(pyramid.lengths[l][1])});
    r.sizes.push_back({"L" + std::to_string(l) + " target points",
                       static_cast<std::size_t>(pyramid.lengths[l][0])});
  }
  fillSuperpoints(pyramid, r);
  reportPartial(input, r, "superpoints");
  ProgressScope netProgress = progress.sub(0.1f, config_.verifyWithIcp ? 0.9f : 1.0f);
  learned::InferenceOutput out;
  {
    const std::lock_guard<std::mutex> lock(model_->mutex);
    torch::NoGradGuard noGrad;
    model_->net->eval();
    out = model_->net->infer(pyramid, netProgress, [&](const learned::InferenceOutput& coarse) {
      fillSuperpointMatches(coarse, r);
      reportPartial(input, r, "superpoint matching");
    });
  }
  for (const auto& [stage, seconds] : out.timings) r.timings.push_back({stage, seconds});
  if (out.cancelled) {
    r.status = RegistrationStatus::Cancelled;
    return r;
  }
  fillMatches(out, pyramid, r);
  if (r.hypotheses.empty()) {
    r.status = RegistrationStatus::TooFewMatches;
    r.message = "no dense correspondence survived matching";
    return r;
  }
  r.T_target_source = toIsometry(out.fine.estimatedTransform);
  if (config_.verifyWithIcp && !verifyWithIcp(input, c, config_, progress.sub(0.9f, 1.0f), r)) {
    r.status = RegistrationStatus::Cancelled;
    return r;
  }
  summarizeFit(c, r);
  // As FPFH and ICP: a pose that fewer than 3 of the point matches agree with is no estimate.
  if (r.numInliers < 3) {
    r.status = RegistrationStatus::TooFewMatches;
    r.message = "only " + std::to_string(r.numInliers) + " of the " +
                std::to_string(r.pointMatches.size()) +
                " point matches agree with the pose (3 are needed): no trustworthy transform";
    return r;
  }
  r.status = RegistrationStatus::Ok;
  return r;
}

}  // namespace pare
