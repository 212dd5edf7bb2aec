#include <pare/error.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/geometry/voxel_grid.hpp>
#include <pare/registration/pose_verification.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <omp.h>
#include <unordered_map>

#include "engines/fpfh_features.hpp"

namespace pare {
namespace {

/// At most @p n points, taken at an even stride (deterministic).
std::vector<Eigen::Vector3f> evenSample(const std::vector<Eigen::Vector3f>& points, std::size_t n) {
  if (points.size() <= n) return points;
  std::vector<Eigen::Vector3f> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(points[i * points.size() / n]);
  return out;
}

/// Nearest point within a fixed radius r: a hash grid of 2r cells, so the ball around a query
/// meets at most 2 x 2 x 2 cells. Much cheaper per query than a general kd-tree search, and
/// verification asks millions of them.
class RadiusGrid {
public:
  RadiusGrid(std::vector<Eigen::Vector3f> points, double radius)
      : points_(std::move(points)),
        radius_(static_cast<float>(radius)),
        inv_(1.0f / (2.0f * radius_)) {
    std::vector<std::pair<std::uint64_t, int>> keyed(points_.size());
    for (std::size_t i = 0; i < points_.size(); ++i)
      keyed[i] = {key(cellOf(points_[i])), static_cast<int>(i)};
    std::sort(keyed.begin(), keyed.end());
    order_.resize(keyed.size());
    for (std::size_t i = 0; i < keyed.size(); ++i) {
      order_[i] = keyed[i].second;
      auto& range = cells_[keyed[i].first];
      if (range.second == 0) range.first = static_cast<std::uint32_t>(i);
      range.second = static_cast<std::uint32_t>(i + 1);
    }
  }
  [[nodiscard]] const std::vector<Eigen::Vector3f>& points() const noexcept { return points_; }
  /// Index of the nearest point closer than the radius and its squared distance, or -1.
  [[nodiscard]] std::pair<int, float> nearest(const Eigen::Vector3f& q) const {
    const Eigen::Vector3f lo = q - Eigen::Vector3f::Constant(radius_);
    const Eigen::Array3i base = cellOf(lo);
    int best = -1;
    float bestD2 = radius_ * radius_;
    for (int dx = 0; dx < 2; ++dx)
      for (int dy = 0; dy < 2; ++dy)
        for (int dz = 0; dz < 2; ++dz) {
          const auto it = cells_.find(key(base + Eigen::Array3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
            const float d2 = (points_[static_cast<std::size_t>(order_[k])] - q).squaredNorm();
            if (d2 < bestD2) {
              bestD2 = d2;
              best = order_[k];
            }
          }
        }
    return {best, bestD2};
  }

private:
  [[nodiscard]] Eigen::Array3i cellOf(const Eigen::Vector3f& p) const {
    return (p.array() * inv_).floor().cast<int>();
  }
  [[nodiscard]] static std::uint64_t key(const Eigen::Array3i& c) {
    // 21 bits per axis: cells of 2 cm cover +-20 km.
    const auto part = [](int v) {
      return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v) & 0x1FFFFFu);
    };
    return part(c.x()) | (part(c.y()) << 21) | (part(c.z()) << 42);
  }

  std::vector<Eigen::Vector3f> points_;
  float radius_, inv_;
  std::vector<int> order_;
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;
};

/// One scale: the target's points, normals and tree, the source sample that drives ICP.
struct Level {
  std::vector<Eigen::Vector3f> source;
  RadiusGrid target;
  std::vector<Eigen::Vector3f> normals;
  double maxDistance;

  /// @p sourceVoxelised: the source at @p voxel.
  Level(const std::vector<Eigen::Vector3f>& sourceVoxelised, const PointCloud& tgt, double voxel,
        std::size_t maxSource, int threads)
      : source(evenSample(sourceVoxelised, maxSource)),
        target(gridSubsample(tgt.points, static_cast<float>(voxel)), voxel),
        maxDistance(voxel) {
    constexpr int kFallbackNeighbors = 10;
    normals = detail::estimateNormals(target.points(), static_cast<float>(2.0 * voxel), 30, threads,
                                      kFallbackNeighbors);
  }
};

/// Gauss-Newton point-to-plane steps from @p T (small-angle update, re-orthonormalised).
Eigen::Isometry3d pointToPlane(const Level& level, Eigen::Isometry3d T, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    std::size_t used = 0;
    for (const auto& p : level.source) {
      const Eigen::Vector3d q = T * p.cast<double>();
      const int idx = level.target.nearest(q.cast<float>()).first;
      if (idx < 0) continue;
      const Eigen::Vector3d n = level.normals[static_cast<std::size_t>(idx)].cast<double>();
      const double res =
          n.dot(q - level.target.points()[static_cast<std::size_t>(idx)].cast<double>());
      Eigen::Matrix<double, 6, 1> J;
      J << q.cross(n), n;
      H.noalias() += J * J.transpose();
      g.noalias() += J * res;
      ++used;
    }
    if (used < 6) break;
    const Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(g);
    if (!delta.allFinite()) break;
    const double angle = delta.head<3>().norm();
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    if (angle > 0.0)
      step.linear() = Eigen::AngleAxisd(angle, delta.head<3>() / angle).toRotationMatrix();
    step.translation() = delta.tail<3>();
    T = orthonormalized((step * T).matrix());
    if (angle < 1e-6 && delta.tail<3>().norm() < 1e-6 * level.maxDistance) break;
  }
  return T;
}

}  // namespace

PoseVerification verifyPoses(const PointCloud& source, const PointCloud& target,
                             const std::vector<Eigen::Isometry3d>& starts,
                             const PoseVerificationConfig& c, const ProgressFn& progressFn) {
  if (!(c.voxelSize > 0.0) || !(c.fineFactor > 0.0) || !std::isfinite(c.voxelSize))
    throw InvalidInput("pose verification: voxel size and fine factor must be > 0");
  PoseVerification out;
  ProgressScope progress(progressFn);
  const double fineVoxel = c.fineFactor * c.voxelSize;
  const Level coarse(gridSubsample(source.points, static_cast<float>(c.voxelSize)), target,
                     c.voxelSize, c.maxSourcePoints, c.numThreads);
  const auto fineSource = gridSubsample(source.points, static_cast<float>(fineVoxel));
  const Level fine(fineSource, target, fineVoxel, c.maxSourcePoints, c.numThreads);
  const auto fitSample = evenSample(fineSource, c.maxFitPoints);
  out.fitSampleSize = fitSample.size();
  out.fineDistance = fineVoxel;
  const int threads = c.numThreads > 0 ? c.numThreads : omp_get_max_threads();
  // Coarse stage for every start (independent, so in parallel), then the distinct results.
  std::vector<Eigen::Isometry3d> coarsePoses(starts.size());
  const long n = static_cast<long>(starts.size());
  bool cancelled = false;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long i = 0; i < n; ++i) {
    coarsePoses[static_cast<std::size_t>(i)] =
        pointToPlane(coarse, starts[static_cast<std::size_t>(i)], c.coarseIterations);
  }
  if (!progress.report(0.7f, "pose verification")) cancelled = true;
  std::vector<std::size_t> distinct;
  for (std::size_t i = 0; i < starts.size() && !cancelled; ++i) {
    const bool seen = std::any_of(distinct.begin(), distinct.end(), [&](std::size_t j) {
      return posesWithin(coarsePoses[j], coarsePoses[i], c.sameRotationDeg,
                         c.sameTranslationFactor * c.voxelSize);
    });
    if (!seen) distinct.push_back(i);
  }
  out.poses.resize(distinct.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long k = 0; k < static_cast<long>(distinct.size()); ++k) {
    VerifiedPose& v = out.poses[static_cast<std::size_t>(k)];
    v.start = distinct[static_cast<std::size_t>(k)];
    v.T_target_source = pointToPlane(fine, coarsePoses[v.start], c.fineIterations);
    double sum = 0.0;
    for (const auto& p : fitSample) {
      const auto [idx, d2] =
          fine.target.nearest((v.T_target_source * p.cast<double>()).cast<float>());
      if (idx < 0) continue;
      ++v.fit;
      sum += d2;
    }
    v.fitness = fitSample.empty()
                    ? 0.0
                    : static_cast<double>(v.fit) / static_cast<double>(fitSample.size());
    v.rmse = v.fit ? std::sqrt(sum / static_cast<double>(v.fit)) : 0.0;
  }
  if (cancelled || !progress.report(1.0f, "pose verification")) {
    out.cancelled = true;
    out.poses.clear();
    return out;
  }
  std::stable_sort(out.poses.begin(), out.poses.end(),
                   [](const VerifiedPose& a, const VerifiedPose& b) { return a.fit > b.fit; });
  return out;
}

}  // namespace pare
