#include "engines/correspondence_ransac.hpp"

#include <pare/geometry/procrustes.hpp>

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <random>

namespace pare::detail {
namespace {

constexpr int kBlockIterations = 1000;  // iterations per deterministic RNG block
constexpr int kBlocksPerBatch = 8;      // blocks evaluated between stop checks (fixed: determinism)

struct Scored {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  int inliers = 0;
  double sqErrorSum = 0.0;
  std::array<int, 3> sample{};
  long order = 0;  // global iteration number: the final tie-breaker
};

bool better(const Scored& a, const Scored& b) {
  if (a.inliers != b.inliers) return a.inliers > b.inliers;
  if (a.sqErrorSum != b.sqErrorSum) return a.sqErrorSum < b.sqErrorSum;
  return a.order < b.order;
}

bool edgesAgree(const std::vector<Eigen::Vector3f>& s, const std::vector<Eigen::Vector3f>& t,
                const std::array<int, 3>& k, double ratio) {
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      const auto ia = static_cast<std::size_t>(k[static_cast<std::size_t>(a)]);
      const auto ib = static_cast<std::size_t>(k[static_cast<std::size_t>(b)]);
      const double ls = (s[ia] - s[ib]).norm();
      const double lt = (t[ia] - t[ib]).norm();
      if (ls < ratio * lt || lt < ratio * ls) return false;
    }
  }
  return true;
}

/// Scores T over all correspondences.
void score(const std::vector<Eigen::Vector3f>& s, const std::vector<Eigen::Vector3f>& t,
           double d2max, Scored& h) {
  const Eigen::Matrix3f R = h.T.linear().cast<float>();
  const Eigen::Vector3f tr = h.T.translation().cast<float>();
  int inliers = 0;
  double sum = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const float d2 = (R * s[i] + tr - t[i]).squaredNorm();
    if (d2 < d2max) {
      ++inliers;
      sum += d2;
    }
  }
  h.inliers = inliers;
  h.sqErrorSum = sum;
}

/// One block of iterations with its own generator: returns its best hypotheses (up to keep).
std::vector<Scored> runBlock(const std::vector<Eigen::Vector3f>& s,
                             const std::vector<Eigen::Vector3f>& t, const RansacSettings& cfg,
                             long block, std::size_t keep, std::size_t& scored) {
  std::seed_seq seq{static_cast<std::uint32_t>(cfg.seed),
                    static_cast<std::uint32_t>(cfg.seed >> 32), static_cast<std::uint32_t>(block),
                    0x5eedu};
  std::mt19937 rng(seq);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(s.size()) - 1);
  const double d2max = cfg.inlierDistance * cfg.inlierDistance;
  std::vector<Scored> best;
  for (int it = 0; it < kBlockIterations; ++it) {
    Scored h;
    h.sample = {pick(rng), pick(rng), pick(rng)};
    h.order = block * kBlockIterations + it;
    const auto& k = h.sample;
    if (k[0] == k[1] || k[0] == k[2] || k[1] == k[2] || !edgesAgree(s, t, k, cfg.edgeLengthRatio)) {
      continue;
    }
    Eigen::Matrix3Xd ps(3, 3), pt(3, 3);
    for (int c = 0; c < 3; ++c) {
      ps.col(c) = s[static_cast<std::size_t>(k[static_cast<std::size_t>(c)])].cast<double>();
      pt.col(c) = t[static_cast<std::size_t>(k[static_cast<std::size_t>(c)])].cast<double>();
    }
    h.T = kabsch(ps, pt);
    // The sample itself must agree with its own transform (Open3D's distance checker).
    if (((h.T * ps) - pt).colwise().squaredNorm().maxCoeff() >= d2max) continue;
    score(s, t, d2max, h);
    ++scored;
    best.push_back(h);
    if (best.size() > 2 * keep + 16) {
      std::nth_element(best.begin(), best.begin() + static_cast<long>(keep), best.end(), better);
      best.resize(keep);
    }
  }
  std::sort(best.begin(), best.end(), better);
  if (best.size() > keep) best.resize(keep);
  return best;
}

long requiredIterations(int inliers, std::size_t n, double confidence) {
  const double ratio = static_cast<double>(inliers) / static_cast<double>(n);
  const double p3 = ratio * ratio * ratio;
  if (p3 <= 0.0) return -1;
  if (p3 >= 1.0) return 1;
  return static_cast<long>(std::ceil(std::log(1.0 - confidence) / std::log(1.0 - p3)));
}

}  // namespace

RansacOutcome runCorrespondenceRansac(const std::vector<Eigen::Vector3f>& s,
                                      const std::vector<Eigen::Vector3f>& t,
                                      const RansacSettings& cfg, ProgressScope& progress) {
  RansacOutcome out;
  if (s.size() < 3) return out;
  const auto keep = static_cast<std::size_t>(std::max(1, cfg.maxRecordedHypotheses));
  const long maxBlocks = std::max(
      1L, (static_cast<long>(cfg.maxIterations) + kBlockIterations - 1) / kBlockIterations);
  long needed = static_cast<long>(cfg.maxIterations);
  std::vector<Scored> pool;
  const int threads = cfg.numThreads > 0 ? cfg.numThreads : omp_get_max_threads();
  long block = 0;
  while (block < maxBlocks && block * kBlockIterations < needed) {
    const long batch = std::min<long>(kBlocksPerBatch, maxBlocks - block);
    std::vector<std::vector<Scored>> results(static_cast<std::size_t>(batch));
    std::vector<std::size_t> scored(static_cast<std::size_t>(batch), 0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long b = 0; b < batch; ++b) {
      results[static_cast<std::size_t>(b)] =
          runBlock(s, t, cfg, block + b, keep, scored[static_cast<std::size_t>(b)]);
    }
    for (long b = 0; b < batch; ++b) {  // merge in block order: deterministic
      auto& r = results[static_cast<std::size_t>(b)];
      pool.insert(pool.end(), r.begin(), r.end());
      out.numScored += scored[static_cast<std::size_t>(b)];
    }
    std::sort(pool.begin(), pool.end(), better);
    if (pool.size() > keep) pool.resize(keep);
    block += batch;
    if (!pool.empty()) {
      const long req = requiredIterations(pool.front().inliers, s.size(), cfg.confidence);
      if (req > 0) needed = std::min<long>(needed, req);
    }
    const double done =
        static_cast<double>(block * kBlockIterations) / static_cast<double>(std::max(1L, needed));
    if (!progress.report(static_cast<float>(std::min(1.0, done)), "ransac")) {
      out.cancelled = true;
      break;
    }
  }
  out.iterations = static_cast<int>(std::min<long>(block * kBlockIterations, cfg.maxIterations));
  for (const auto& h : pool) {
    out.hypotheses.push_back(
        Hypothesis{h.T, h.inliers, {h.sample[0], h.sample[1], h.sample[2]}, {}});
  }
  if (!pool.empty()) {
    out.T_target_source = pool.front().T;
    out.numInliers = pool.front().inliers;
    out.inlierRmse =
        pool.front().inliers > 0 ? std::sqrt(pool.front().sqErrorSum / pool.front().inliers) : 0.0;
  }
  return out;
}

std::vector<int> correspondenceInliers(const std::vector<Eigen::Vector3f>& s,
                                       const std::vector<Eigen::Vector3f>& t,
                                       const Eigen::Isometry3d& T, double distance, double* rmse) {
  std::vector<int> inliers;
  double sum = 0.0;
  const double d2max = distance * distance;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double d2 = (T * s[i].cast<double>() - t[i].cast<double>()).squaredNorm();
    if (d2 < d2max) {
      inliers.push_back(static_cast<int>(i));
      sum += d2;
    }
  }
  if (rmse) *rmse = inliers.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(inliers.size()));
  return inliers;
}

Eigen::Isometry3d refineOnInliers(const std::vector<Eigen::Vector3f>& s,
                                  const std::vector<Eigen::Vector3f>& t, const Eigen::Isometry3d& T,
                                  double distance, int rounds) {
  Eigen::Isometry3d current = T;
  std::size_t previous = 0;
  for (int r = 0; r < rounds; ++r) {
    const auto inliers = correspondenceInliers(s, t, current, distance);
    if (inliers.size() < 3 || inliers.size() <= previous) break;
    previous = inliers.size();
    std::vector<Eigen::Vector3f> a, b;
    for (int i : inliers) {
      a.push_back(s[static_cast<std::size_t>(i)]);
      b.push_back(t[static_cast<std::size_t>(i)]);
    }
    current = weightedProcrustes(a, b);
  }
  return current;
}

}  // namespace pare::detail
