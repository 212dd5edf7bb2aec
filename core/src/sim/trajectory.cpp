#include <pare/error.hpp>
#include <pare/sim/trajectory.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace pare::sim {
namespace {

using V2 = Eigen::Vector2f;
constexpr double kDeg = M_PI / 180.0;
constexpr double kPauseLength = 0.6;  // [m] a pause to look around lasts as long as this walk

/// Occupancy of the walkable floor on a 10 cm grid.
class FreeSpace {
public:
  FreeSpace(const Room& room, float wallMargin, float obstacleMargin) {
    for (const V2& v : room.outline) {
      lo_ = lo_.cwiseMin(v);
      hi_ = hi_.cwiseMax(v);
    }
    nx_ = static_cast<int>((hi_.x() - lo_.x()) / kCell) + 1;
    ny_ = static_cast<int>((hi_.y() - lo_.y()) / kCell) + 1;
    free_.assign(static_cast<std::size_t>(nx_ * ny_), 0);
    for (int j = 0; j < ny_; ++j) {
      for (int i = 0; i < nx_; ++i) {
        const V2 p = cellCenter(i, j);
        bool ok = room.contains(p) && room.wallDistance(p) >= wallMargin;
        for (std::size_t k = 0; ok && k < room.obstacles.size(); ++k) {
          ok =
              !footprintsOverlap(Footprint{p, V2::Zero(), 0.0f}, room.obstacles[k], obstacleMargin);
        }
        if (ok) {
          free_[static_cast<std::size_t>(j * nx_ + i)] = 1;
          cells_.push_back(j * nx_ + i);
        }
      }
    }
  }
  [[nodiscard]] bool isFree(const V2& p) const {
    const int i = static_cast<int>(std::floor((p.x() - lo_.x()) / kCell));
    const int j = static_cast<int>(std::floor((p.y() - lo_.y()) / kCell));
    return i >= 0 && j >= 0 && i < nx_ && j < ny_ && free_[static_cast<std::size_t>(j * nx_ + i)];
  }
  [[nodiscard]] std::size_t numFree() const { return cells_.size(); }
  /// Shortest 8-connected walk from @p from to a free cell reachable within [minDist, maxDist]
  /// of walking (or the farthest reachable one): the best of 8 random candidates, scored by the
  /// distance to the nearest @p visited point (explore). Every 3rd cell centre, then the goal.
  /// Empty when nothing else is reachable.
  [[nodiscard]] std::vector<V2> route(const V2& from, float minDist, float maxDist,
                                      const std::vector<V2>& visited, SimRng& rng) const;
  [[nodiscard]] V2 randomFree(SimRng& rng) const {
    const int c = cells_[static_cast<std::size_t>(rng.index(static_cast<int>(cells_.size())))];
    return cellCenter(c % nx_, c / nx_);
  }

private:
  static constexpr float kCell = 0.1f;
  [[nodiscard]] int cellOf(const V2& p) const {
    const int i = std::clamp(static_cast<int>(std::floor((p.x() - lo_.x()) / kCell)), 0, nx_ - 1);
    const int j = std::clamp(static_cast<int>(std::floor((p.y() - lo_.y()) / kCell)), 0, ny_ - 1);
    return j * nx_ + i;
  }
  [[nodiscard]] V2 cellCenter(int i, int j) const {
    return lo_ + V2((static_cast<float>(i) + 0.5f) * kCell, (static_cast<float>(j) + 0.5f) * kCell);
  }
  V2 lo_ = V2::Constant(1e30f), hi_ = V2::Constant(-1e30f);
  int nx_ = 0, ny_ = 0;
  std::vector<unsigned char> free_;
  std::vector<int> cells_;
};

std::vector<V2> FreeSpace::route(const V2& from, float minDist, float maxDist,
                                 const std::vector<V2>& visited, SimRng& rng) const {
  const int start = cellOf(from);
  std::vector<float> dist(free_.size(), -1.0f);
  std::vector<int> parent(free_.size(), -1);
  std::vector<int> queue = {start};
  dist[static_cast<std::size_t>(start)] = 0.0f;
  for (std::size_t q = 0; q < queue.size(); ++q) {  // breadth-first: few hundred cells
    const int c = queue[q];
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int i = c % nx_ + di;
        const int j = c / nx_ + dj;
        if ((di == 0 && dj == 0) || i < 0 || j < 0 || i >= nx_ || j >= ny_) continue;
        const int n = j * nx_ + i;
        if (!free_[static_cast<std::size_t>(n)] || dist[static_cast<std::size_t>(n)] >= 0.0f)
          continue;
        dist[static_cast<std::size_t>(n)] =
            dist[static_cast<std::size_t>(c)] + kCell * ((di != 0 && dj != 0) ? 1.414f : 1.0f);
        parent[static_cast<std::size_t>(n)] = c;
        queue.push_back(n);
      }
    }
  }
  std::vector<int> goals;
  for (const int c : queue) {
    const float d = dist[static_cast<std::size_t>(c)];
    if (d >= minDist && d <= maxDist) goals.push_back(c);
  }
  int goal = queue.back();
  float bestScore = -1.0f;
  for (int k = 0; k < 8 && !goals.empty(); ++k) {
    const int c = goals[static_cast<std::size_t>(rng.index(static_cast<int>(goals.size())))];
    const V2 p = cellCenter(c % nx_, c / nx_);
    float score = 1e30f;
    for (const V2& v : visited) score = std::min(score, (v - p).norm());
    if (score > bestScore) {
      bestScore = score;
      goal = c;
    }
  }
  if (goal == start) return {};
  std::vector<int> cells;
  for (int c = goal; c != start; c = parent[static_cast<std::size_t>(c)]) cells.push_back(c);
  std::reverse(cells.begin(), cells.end());
  std::vector<V2> out;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (k % 3 == 2 || k + 1 == cells.size())
      out.push_back(cellCenter(cells[k] % nx_, cells[k] / nx_));
  }
  return out;
}

struct Waypoint {
  V2 position;
  double height = 1.4, yaw = 0.0, pitch = 0.0;
};

/// Aims at a random look target at least minLookDistance away: the first of up to 12 random
/// targets needing a turn below ~100 degrees, else the one needing the smallest turn.
void chooseGaze(const Room& room, const TrajectoryConfig& cfg, double previousYaw, Waypoint& w,
                SimRng& rng) {
  double bestYaw = previousYaw + rng.uniform(-0.8, 0.8);
  double bestPitch = 0.0;
  double bestTurn = 1e9;
  for (int attempt = 0; attempt < 12 && !room.lookTargets.empty() && bestTurn > 1.75; ++attempt) {
    const Eigen::Vector3f& t = room.lookTargets[static_cast<std::size_t>(
        rng.index(static_cast<int>(room.lookTargets.size())))];
    const V2 d = t.head<2>() - w.position;
    if (d.norm() < cfg.minLookDistance) continue;
    double yaw = std::atan2(d.y(), d.x());
    yaw += 2.0 * M_PI * std::round((previousYaw - yaw) / (2.0 * M_PI));  // unwrap
    if (std::abs(yaw - previousYaw) >= bestTurn) continue;
    bestTurn = std::abs(yaw - previousYaw);
    bestYaw = yaw;
    bestPitch = std::atan2(t.z() - w.height, d.norm());
  }
  w.yaw = bestYaw;
  w.pitch = std::clamp(bestPitch + rng.uniform(-0.1, 0.1), cfg.minPitchDeg * kDeg,
                       cfg.maxPitchDeg * kDeg);
}

/// Legs between random reachable goals (1-4 m of walking), with the gaze turning from one
/// aim to the next along each leg; sometimes a pause to look around.
std::vector<Waypoint> walk(const Room& room, const FreeSpace& space, double length,
                           const TrajectoryConfig& cfg, SimRng& rng) {
  const double baseHeight =
      rng.uniform(std::max(cfg.minHeight, 1.15f), std::min(cfg.maxHeight, 1.65f));
  std::vector<Waypoint> path;
  Waypoint w;
  w.position = space.randomFree(rng);
  w.height = baseHeight;
  chooseGaze(room, cfg, rng.uniform(-M_PI, M_PI), w, rng);
  path.push_back(w);
  double total = 0.0;
  std::vector<V2> visited = {w.position};
  while (total < length) {
    const Waypoint from = path.back();
    const std::vector<V2> route =
        rng.chance(0.15) ? std::vector<V2>{} : space.route(from.position, 1.0f, 5.0f, visited, rng);
    visited.insert(visited.end(), route.begin(), route.end());
    Waypoint to = from;
    if (!route.empty()) to.position = route.back();
    to.height = std::clamp(baseHeight + rng.uniform(-0.2, 0.2), double(cfg.minHeight),
                           double(cfg.maxHeight));
    chooseGaze(room, cfg, from.yaw, to, rng);
    if (route.empty()) {  // pause and turn: takes the time of a short walk
      path.push_back(to);
      total += kPauseLength;
      continue;
    }
    double leg = 0.0;
    for (std::size_t k = 0; k < route.size(); ++k)
      leg += (route[k] - (k ? route[k - 1] : from.position)).norm();
    double s = 0.0;
    for (std::size_t k = 0; k < route.size(); ++k) {
      s += (route[k] - (k ? route[k - 1] : from.position)).norm();
      const double a = s / std::max(leg, 1e-6);
      Waypoint mid = to;
      mid.position = route[k];
      mid.height = from.height + a * (to.height - from.height);
      mid.yaw = from.yaw + a * (to.yaw - from.yaw);
      mid.pitch = from.pitch + a * (to.pitch - from.pitch);
      path.push_back(mid);
    }
    total += leg;
  }
  return path;
}

/// Gaussian smoothing of a per-frame signal, edges clamped.
std::vector<double> smooth(const std::vector<double>& x, double sigma) {
  if (sigma <= 0.0) return x;
  const int r = static_cast<int>(std::ceil(3.0 * sigma));
  const int n = static_cast<int>(x.size());
  std::vector<double> out(x.size());
  for (int i = 0; i < n; ++i) {
    double sum = 0.0, wsum = 0.0;
    for (int k = -r; k <= r; ++k) {
      const double w = std::exp(-0.5 * k * k / (sigma * sigma));
      sum += w * x[static_cast<std::size_t>(std::clamp(i + k, 0, n - 1))];
      wsum += w;
    }
    out[static_cast<std::size_t>(i)] = sum / wsum;
  }
  return out;
}

/// Sum of three random sinusoids with periods of 15-90 frames, peak amplitude about @p amplitude.
class Shake {
public:
  Shake(double amplitude, SimRng& rng) {
    for (auto& c : comps_)
      c = {amplitude / 2.0 * rng.uniform(0.5, 1.0), 2.0 * M_PI / rng.uniform(15.0, 90.0),
           rng.uniform(0.0, 2.0 * M_PI)};
  }
  [[nodiscard]] double at(double t) const {
    double v = 0.0;
    for (const auto& c : comps_) v += c[0] * std::sin(c[1] * t + c[2]);
    return v;
  }

private:
  std::array<std::array<double, 3>, 3> comps_{};
};

}  // namespace

Eigen::Isometry3d cameraPose(const Eigen::Vector3d& position, double yaw, double pitch,
                             double roll) {
  const Eigen::Vector3d f(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                          std::sin(pitch));
  const Eigen::Vector3d r0 = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d d0 = f.cross(r0);
  const Eigen::Vector3d r = std::cos(roll) * r0 + std::sin(roll) * d0;
  const Eigen::Vector3d d = f.cross(r);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = r;
  T.linear().col(1) = d;
  T.linear().col(2) = f;
  T.translation() = position;
  return T;
}

namespace {

using Channels = std::array<std::vector<double>, 5>;  // x, y, height, yaw, pitch per frame

/// Per-frame samples along the waypoint polyline at constant speed, linearly interpolated.
Channels sampleChannels(const std::vector<Waypoint>& path, int numFrames) {
  std::vector<double> segLen(path.size() - 1);
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = (path[i + 1].position - path[i].position).norm();
    segLen[i] = len > 0.05 ? len : kPauseLength;
    total += segLen[i];
  }
  Channels ch;
  for (auto& c : ch) c.resize(static_cast<std::size_t>(numFrames));
  std::size_t seg = 0;
  double segStart = 0.0;
  for (int f = 0; f < numFrames; ++f) {
    const double s = std::min(total, total * f / std::max(1, numFrames - 1));
    while (seg + 1 < segLen.size() && s > segStart + segLen[seg]) segStart += segLen[seg++];
    const double a = std::clamp((s - segStart) / segLen[seg], 0.0, 1.0);
    const Waypoint& p = path[seg];
    const Waypoint& q = path[seg + 1];
    const auto lerp = [a](double u, double v) { return u + a * (v - u); };
    const auto i = static_cast<std::size_t>(f);
    ch[0][i] = lerp(p.position.x(), q.position.x());
    ch[1][i] = lerp(p.position.y(), q.position.y());
    ch[2][i] = lerp(p.height, q.height);
    ch[3][i] = lerp(p.yaw, q.yaw);
    ch[4][i] = lerp(p.pitch, q.pitch);
  }
  return ch;
}

/// Smoothed channels plus handheld shake, as camera poses.
std::vector<Eigen::Isometry3d> composePoses(const Channels& ch, const TrajectoryConfig& cfg,
                                            SimRng& rng) {
  const double tr = cfg.jitterTranslation;
  const double rot = cfg.jitterDeg * kDeg;
  const std::array<Shake, 7> shake = {Shake(tr, rng),
                                      Shake(tr, rng),
                                      Shake(tr, rng),
                                      Shake(rot, rng),
                                      Shake(rot, rng),
                                      Shake(rot, rng),
                                      Shake(2.0 * cfg.maxRollDeg * kDeg, rng)};
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(ch[0].size());
  for (std::size_t i = 0; i < ch[0].size(); ++i) {
    const double t = static_cast<double>(i);
    const Eigen::Vector3d pos(ch[0][i] + shake[0].at(t), ch[1][i] + shake[1].at(t),
                              ch[2][i] + shake[2].at(t));
    const double roll = shake[6].at(0.2 * t) + shake[5].at(t);
    poses.push_back(cameraPose(pos, ch[3][i] + shake[3].at(t), ch[4][i] + shake[4].at(t), roll));
  }
  return poses;
}

}  // namespace

std::vector<Eigen::Isometry3d> generateTrajectory(const Room& room, int numFrames,
                                                  const TrajectoryConfig& cfg, SimRng& rng) {
  if (numFrames <= 0) return {};
  float wallMargin = cfg.wallMargin;
  float obstacleMargin = cfg.obstacleMargin;
  FreeSpace space(room, wallMargin, obstacleMargin);
  while (space.numFree() < 20 && wallMargin > 0.1f) {  // crowded room: walk closer to things
    wallMargin *= 0.7f;
    obstacleMargin *= 0.7f;
    space = FreeSpace(room, wallMargin, obstacleMargin);
  }
  if (space.numFree() == 0) space = FreeSpace(room, 0.05f, 0.0f);
  if (space.numFree() == 0) throw InvalidInput("generateTrajectory: the room has no free floor");
  const std::vector<Waypoint> path = walk(room, space, cfg.speed * numFrames, cfg, rng);
  Channels ch = sampleChannels(path, numFrames);
  for (auto& c : ch) c = smooth(c, cfg.smoothingFrames);
  return composePoses(ch, cfg, rng);
}

}  // namespace pare::sim
