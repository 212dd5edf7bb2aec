// The auto engine: both global engines, one verification of their pooled candidates.
#include <pare/error.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/learned/auto_engine.hpp>
#include <pare/registration/input_check.hpp>
#include <pare/registration/pose_verification.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace pare {
namespace {

using Clock = std::chrono::steady_clock;

/// Two candidates closer than this (rotation, translation in input voxels) are one start; the
/// same limits make a runner-up "clearly different" (as in the PARE-Net engine's verification).
constexpr double kDistinctDeg = 5.0;
constexpr double kDistinctVoxels = 4.0;

struct Start {
  Eigen::Isometry3d T;
  const char* engine;
  int hypothesis;  ///< index into that engine's hypotheses, -1: the engine's own pose
};

/// The engine's pose, then its hypotheses by falling support, skipping near-duplicates of any
/// start already taken; at most @p count from this engine.
void addStarts(const RegistrationResult& r, const char* engine, int count, double v0,
               std::vector<Start>& starts) {
  if (r.status != RegistrationStatus::Ok && r.status != RegistrationStatus::NotConverged &&
      r.hypotheses.empty())
    return;
  const auto known = [&](const Eigen::Isometry3d& T) {
    return std::any_of(starts.begin(), starts.end(), [&](const Start& s) {
      return posesWithin(s.T, T, kDistinctDeg, kDistinctVoxels * v0);
    });
  };
  int taken = 0;
  if (r.status == RegistrationStatus::Ok || r.status == RegistrationStatus::NotConverged) {
    if (!known(r.T_target_source)) {
      starts.push_back({r.T_target_source, engine, -1});
      ++taken;
    }
  }
  std::vector<int> order(r.hypotheses.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return r.hypotheses[static_cast<std::size_t>(a)].numInliers >
           r.hypotheses[static_cast<std::size_t>(b)].numInliers;
  });
  for (std::size_t k = 0; k < order.size() && taken < count; ++k) {
    const Eigen::Isometry3d& T = r.hypotheses[static_cast<std::size_t>(order[k])].T_target_source;
    if (known(T)) continue;
    starts.push_back({T, engine, order[k]});
    ++taken;
  }
}

/// Appends @p from's matches and hypotheses (tagged with @p engine, match indices shifted) to @p
/// into.
void pool(const RegistrationResult& from, const char* engine, RegistrationResult& into) {
  const int offset = static_cast<int>(into.pointMatches.size());
  into.pointMatches.insert(into.pointMatches.end(), from.pointMatches.begin(),
                           from.pointMatches.end());
  for (Hypothesis h : from.hypotheses) {
    for (int& m : h.fromMatches) m += offset;
    h.engine = engine;
    into.hypotheses.push_back(std::move(h));
  }
  into.numHypothesesScored += from.numHypothesesScored;
  for (const StageTiming& t : from.timings)
    into.timings.push_back({std::string(engine) + " " + t.stage, t.seconds});
  for (const std::string& n : from.notes) into.notes.push_back(std::string(engine) + ": " + n);
}

std::string describe(const Start& s) {
  if (s.hypothesis < 0) return std::string(s.engine) + "'s pose";
  return std::string(s.engine) + " hypothesis " + std::to_string(s.hypothesis);
}

}  // namespace

AutoEngineConfig::AutoEngineConfig() {
  fpfh.refineWithIcp = false;
  fpfh.adaptVoxel = true;
  parenet.gridPlacements = 1;
  parenet.verifyWithIcp = false;
}

AutoEngine::AutoEngine(std::shared_ptr<const ParenetModel> model, AutoEngineConfig config)
    : model_(std::move(model)), config_(std::move(config)) {
  if (!model_) throw InvalidInput("the auto engine needs a PARE-Net model");
  if (config_.startsPerEngine < 1)
    throw InvalidInput("the auto engine needs at least one start per engine");
}

RegistrationResult AutoEngine::run(const RegistrationInput& input,
                                   const ProgressFn& progressFn) const {
  validateInput(input);
  ProgressScope progress(progressFn);
  const ParenetConfig& c = networkConfig();
  const double v0 = c.initVoxelSize;

  // Outside room scale the model sees too few superpoints to match, or so many that it is slow
  // and was never trained there: FPFH alone, as its own engine would run.
  if (const std::string why = parenetScaleProblem(
          c, *input.source, *input.target, config_.fewestSuperpoints, config_.mostSuperpoints);
      !why.empty()) {
    FpfhRansacConfig alone = config_.fpfh;
    alone.refineWithIcp = true;
    RegistrationResult r = FpfhRansacEngine(alone).run(input, progressFn);
    r.notes.insert(r.notes.begin(), "auto: FPFH alone: " + why);
    r.engine = name();
    for (Hypothesis& h : r.hypotheses) h.engine = "fpfh";
    return r;
  }

  RegistrationResult out;
  out.engine = name();
  const RegistrationResult fpfh =
      FpfhRansacEngine(config_.fpfh).run(input, [&progress](float f, const std::string& s) {
        return progress.sub(0.0f, 0.2f).report(f, "fpfh " + s);
      });
  if (fpfh.status == RegistrationStatus::Cancelled) {
    out.status = RegistrationStatus::Cancelled;
    return out;
  }
  const RegistrationResult net =
      ParenetEngine(model_, config_.parenet).run(input, [&progress](float f, const std::string& s) {
        return progress.sub(0.2f, 0.85f).report(f, "parenet " + s);
      });
  if (net.status == RegistrationStatus::Cancelled) {
    out.status = RegistrationStatus::Cancelled;
    return out;
  }
  // PARE-Net first: its superpoints and matches are what the views show for a learned run.
  out.sourceSuperpoints = net.sourceSuperpoints;
  out.targetSuperpoints = net.targetSuperpoints;
  out.superpointMatches = net.superpointMatches;
  pool(net, "parenet", out);
  const int fpfhHypothesisOffset = static_cast<int>(out.hypotheses.size());
  pool(fpfh, "fpfh", out);
  out.sizes = net.sizes;

  std::vector<Start> starts;
  addStarts(net, "parenet", config_.startsPerEngine, v0, starts);
  addStarts(fpfh, "fpfh", config_.startsPerEngine, v0, starts);
  if (starts.empty()) {
    out.status = RegistrationStatus::TooFewMatches;
    out.message = "neither engine found a pose (parenet: " + std::string(toString(net.status)) +
                  ", fpfh: " + toString(fpfh.status) + ")";
    return out;
  }
  const auto t0 = Clock::now();
  std::vector<Eigen::Isometry3d> poses;
  for (const Start& s : starts) poses.push_back(s.T);
  PoseVerificationConfig vc;
  vc.voxelSize = v0;
  vc.numThreads = config_.parenet.numThreads;
  const PoseVerification v = verifyPoses(*input.source, *input.target, poses, vc,
                                         [&progress](float f, const std::string& s) {
                                           return progress.sub(0.85f, 1.0f).report(f, s);
                                         });
  out.timings.push_back({"verification", std::chrono::duration<double>(Clock::now() - t0).count()});
  if (v.cancelled) {
    out.status = RegistrationStatus::Cancelled;
    return out;
  }
  if (v.poses.empty() || v.poses.front().fit < 3) {
    out.status = RegistrationStatus::TooFewMatches;
    out.message = "no candidate pose puts 3 or more source points within " +
                  std::to_string(v.fineDistance) + " m of the target";
    return out;
  }
  // The pick: of the refined candidates, the one most FPFH feature matches support (within the
  // FPFH inlier distance at the model's voxel); ties go to the better fit. On 18 real validation
  // rows this beat the fit alone (17 against 14, unrotated), which prefers a slid pose of low
  // overlap pairs, and PARE-Net's matches or both engines' (14-15): FPFH's matches are sparse but
  // rarely consistent with a wrong pose, PARE-Net's cluster around its own pick.
  const double supportRadius2 = std::pow(config_.fpfh.distanceFactor * v0, 2);
  std::vector<std::size_t> support;
  for (const VerifiedPose& x : v.poses) {
    std::size_t n = 0;
    for (const PointMatch& m : fpfh.pointMatches) {
      if ((x.T_target_source * m.source.cast<double>() - m.target.cast<double>()).squaredNorm() <
          supportRadius2)
        ++n;
    }
    support.push_back(n);
  }
  std::size_t chosen = 0;  // poses are best fit first, so ">" keeps the better fit on a tie
  for (std::size_t i = 1; i < v.poses.size(); ++i) {
    if (support[i] > support[chosen]) chosen = i;
  }
  // Within one engine, its own pose outranks its other hypotheses unless they are clearly better
  // supported: the engine chose it on evidence (all its matches) the support count does not see.
  const auto own = [&](std::size_t i) { return starts[v.poses[i].start].hypothesis < 0; };
  if (config_.ownPoseMargin > 1.0 && !own(chosen)) {
    for (std::size_t i = 0; i < v.poses.size(); ++i) {
      if (own(i) &&
          std::string(starts[v.poses[i].start].engine) == starts[v.poses[chosen].start].engine &&
          static_cast<double>(support[chosen]) <=
              config_.ownPoseMargin * static_cast<double>(support[i])) {
        chosen = i;
        break;
      }
    }
  }
  const VerifiedPose& best = v.poses[chosen];
  const Start& won = starts[best.start];
  out.T_target_source = best.T_target_source;
  out.fitness = best.fitness;
  const auto runnerUp = std::find_if(v.poses.begin(), v.poses.end(), [&](const VerifiedPose& x) {
    return !posesWithin(x.T_target_source, best.T_target_source, kDistinctDeg,
                        kDistinctVoxels * v0);
  });
  const auto hypothesisIndex = [&](const Start& s) {
    if (s.hypothesis < 0) return -1;
    return s.hypothesis + (std::string(s.engine) == "fpfh" ? fpfhHypothesisOffset : 0);
  };
  out.fitCheck = PoseFitCheck{
      best.fitness, runnerUp == v.poses.end() ? 0.0 : runnerUp->fitness, v.poses.size(),
      v.fineDistance, runnerUp == v.poses.end() ? -1 : hypothesisIndex(starts[runnerUp->start])};
  // The margin of the pick: the most support any clearly different candidate has.
  std::size_t rivalSupport = 0;
  for (std::size_t i = 0; i < v.poses.size(); ++i) {
    if (!posesWithin(v.poses[i].T_target_source, best.T_target_source, kDistinctDeg,
                     kDistinctVoxels * v0)) {
      rivalSupport = std::max(rivalSupport, support[i]);
    }
  }
  out.pick = EnginePick{won.engine,
                        runnerUp == v.poses.end() ? std::string() : starts[runnerUp->start].engine,
                        support[chosen], rivalSupport};
  out.winningHypothesis = hypothesisIndex(won);
  // Inliers: pooled matches the pose explains, within the model's acceptance radius.
  const double tau2 = c.acceptanceRadius * c.acceptanceRadius;
  double sum = 0.0;
  for (const PointMatch& m : out.pointMatches) {
    const double d2 =
        (out.T_target_source * m.source.cast<double>() - m.target.cast<double>()).squaredNorm();
    if (d2 < tau2) {
      ++out.numInliers;
      sum += d2;
    }
  }
  out.inlierRmse = out.numInliers ? std::sqrt(sum / static_cast<double>(out.numInliers)) : 0.0;
  // Whether an engine's own pose already was the chosen one (within the distinct-pose limits).
  const auto agrees = [&](const RegistrationResult& r) {
    const bool has =
        r.status == RegistrationStatus::Ok || r.status == RegistrationStatus::NotConverged;
    return has &&
           posesWithin(r.T_target_source, best.T_target_source, kDistinctDeg, kDistinctVoxels * v0);
  };
  char note[500];
  std::snprintf(
      note, sizeof note,
      "auto: %s's candidate won: the chosen pose refines %s: %zu of fpfh's %zu feature matches "
      "support it "
      "(a clearly different candidate: at most %zu), and it fits %.1f %% of the source within %.3g "
      "m; %s; "
      "%zu distinct poses from %zu starts (parenet's own pose %s, fpfh's %s)",
      won.engine, describe(won).c_str(), support[chosen], fpfh.pointMatches.size(), rivalSupport,
      100.0 * best.fitness, v.fineDistance,
      runnerUp == v.poses.end()
          ? "no clearly different pose fits"
          : ("the best clearly different pose (" + describe(starts[runnerUp->start]) + ") fits " +
             std::to_string(static_cast<int>(100.0 * runnerUp->fitness + 0.5)) + " %")
                .c_str(),
      v.poses.size(), starts.size(), agrees(net) ? "agrees" : "differs",
      agrees(fpfh) ? "agrees" : "differs");
  out.notes.insert(out.notes.begin(), note);
  out.status = RegistrationStatus::Ok;
  return out;
}

}  // namespace pare
