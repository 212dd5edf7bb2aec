#include <pare/error.hpp>
#include <pare/geometry/overlap.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/geometry/voxel_grid.hpp>
#include <pare/sim/self_supervised.hpp>
#include <pare/sim/sim_random.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pare::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d randomUnit(SimRng& rng) {
  Eigen::Vector3d v(rng.normal(), rng.normal(), rng.normal());
  return v.norm() > 1e-12 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitZ();
}

/// Camera pose T_scan_view (z forward) at a random viewpoint aimed near @p centroid.
Eigen::Isometry3d randomView(const Eigen::Vector3d& centroid, const SelfSupervisedConfig& cfg,
                             SimRng& rng) {
  const Eigen::Vector3d eye =
      cfg.scanOrigin + randomUnit(rng) * cfg.viewpointRadius * std::cbrt(rng.uniform());
  Eigen::Vector3d f = centroid - eye;
  f = f.norm() > 1e-9 ? Eigen::Vector3d(f.normalized()) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis = f.cross(randomUnit(rng)).normalized();
  // Uniform direction within the cone: cos(angle) uniform in [cos(cone), 1].
  const double c = 1.0 - rng.uniform() * (1.0 - std::cos(cfg.viewConeDeg * kDeg));
  f = Eigen::AngleAxisd(std::acos(c), axis) * f;
  const Eigen::Vector3d helper =
      std::abs(f.y()) < 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d x = helper.cross(f).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = f.cross(x);
  T.linear().col(2) = f;
  T.translation() = eye;
  return T;
}

/// Indices of the points of @p scan a camera at T_scan_view sees (frustum + z-buffer).
std::vector<std::size_t> visiblePoints(const std::vector<Eigen::Vector3f>& scan,
                                       const Eigen::Isometry3d& T_scan_view,
                                       const SelfSupervisedConfig& cfg) {
  const double tx = std::tan(0.5 * cfg.fovHorizontalDeg * kDeg);
  const double ty = std::tan(0.5 * cfg.fovVerticalDeg * kDeg);
  const int w = std::max(8, cfg.zBufferWidth);
  const int h = std::max(6, static_cast<int>(std::lround(w * ty / tx)));
  const double f = 0.5 * w / tx;
  const Eigen::Isometry3f T_view_scan = T_scan_view.inverse().cast<float>();
  std::vector<float> zbuf(static_cast<std::size_t>(w * h), std::numeric_limits<float>::infinity());
  std::vector<int> pixel(scan.size(), -1);
  std::vector<float> depth(scan.size(), 0.0f);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3f q = T_view_scan * scan[i];
    if (q.z() < cfg.minDepth || q.z() > cfg.maxDepth) continue;
    const int u = static_cast<int>(std::floor(f * q.x() / q.z() + 0.5 * w));
    const int v = static_cast<int>(std::floor(f * q.y() / q.z() + 0.5 * h));
    if (u < 0 || v < 0 || u >= w || v >= h) continue;
    pixel[i] = v * w + u;
    depth[i] = q.z();
    float& z = zbuf[static_cast<std::size_t>(pixel[i])];
    z = std::min(z, q.z());
  }
  std::vector<std::size_t> visible;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (pixel[i] < 0) continue;
    const int u = pixel[i] % w;
    const int v = pixel[i] / w;
    float front = std::numeric_limits<float>::infinity();
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        if (u + du < 0 || v + dv < 0 || u + du >= w || v + dv >= h) continue;
        front = std::min(front, zbuf[static_cast<std::size_t>((v + dv) * w + u + du)]);
      }
    }
    if (depth[i] <= front + cfg.visibilityTolerance + 0.01f * front) visible.push_back(i);
  }
  return visible;
}

/// One view: visible points, random subset, jitter, in the view frame, voxelised.
PointCloud makeView(const std::vector<Eigen::Vector3f>& scan, const Eigen::Isometry3d& T_scan_view,
                    const SelfSupervisedConfig& cfg, SimRng& rng) {
  const Eigen::Isometry3f T_view_scan = T_scan_view.inverse().cast<float>();
  std::vector<Eigen::Vector3f> points;
  for (const std::size_t i : visiblePoints(scan, T_scan_view, cfg)) {
    if (!rng.chance(cfg.keepFraction)) continue;
    const Eigen::Vector3f jitter(static_cast<float>(rng.normal()), static_cast<float>(rng.normal()),
                                 static_cast<float>(rng.normal()));
    points.push_back(T_view_scan * scan[i] + cfg.noise * jitter);
  }
  PointCloud view;
  if (!points.empty()) view.points = gridSubsample(points, cfg.voxelSize);
  return view;
}

void validate(const PointCloud& scan, int count, const SelfSupervisedConfig& cfg) {
  if (scan.size() < 100)
    throw InvalidInput("makeSelfSupervisedPairs: the scan needs at least 100 points");
  if (count < 0) throw InvalidInput("makeSelfSupervisedPairs: negative pair count");
  if (!(cfg.voxelSize > 0.0f) || !(cfg.overlapRadius > 0.0f) || !(cfg.maxDepth > cfg.minDepth) ||
      !(cfg.fovHorizontalDeg > 0.0f && cfg.fovHorizontalDeg < 180.0f) ||
      !(cfg.fovVerticalDeg > 0.0f && cfg.fovVerticalDeg < 180.0f)) {
    throw InvalidInput(
        "makeSelfSupervisedPairs: bad settings (voxel size, radius, depth range or field of view)");
  }
}

}  // namespace

std::vector<SelfSupervisedPair> makeSelfSupervisedPairs(const PointCloud& scan, int count,
                                                        const SelfSupervisedConfig& cfg,
                                                        std::uint64_t seed) {
  validate(scan, count, cfg);
  SimRng rng(seed);
  const Eigen::Vector3d center = centroid(scan.points);
  std::vector<SelfSupervisedPair> pairs;
  for (int attempt = 0; static_cast<int>(pairs.size()) < count && attempt < count * cfg.maxAttempts;
       ++attempt) {
    const Eigen::Isometry3d T_scan_target = randomView(center, cfg, rng);
    const Eigen::Isometry3d T_scan_view = randomView(center, cfg, rng);
    SelfSupervisedPair pair;
    pair.target = makeView(scan.points, T_scan_target, cfg, rng);
    PointCloud source = makeView(scan.points, T_scan_view, cfg, rng);
    if (static_cast<int>(pair.target.size()) < cfg.minPoints ||
        static_cast<int>(source.size()) < cfg.minPoints)
      continue;
    // Extra motion M of the source: p_source = M * p_view.
    Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
    M.linear() = Eigen::AngleAxisd(rng.uniform() * cfg.maxRotationDeg * kDeg, randomUnit(rng))
                     .toRotationMatrix();
    M.translation() = randomUnit(rng) * cfg.maxTranslation * rng.uniform();
    pair.source = transformed(source, M);
    pair.T_target_source = T_scan_target.inverse() * T_scan_view * M.inverse();
    pair.overlap = overlapRatio(pair.source.points, pair.target.points, pair.T_target_source,
                                cfg.overlapRadius);
    if (pair.overlap >= cfg.minOverlap && pair.overlap <= cfg.maxOverlap)
      pairs.push_back(std::move(pair));
  }
  return pairs;
}

}  // namespace pare::sim
