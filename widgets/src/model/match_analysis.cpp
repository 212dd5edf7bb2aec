#include <pare/geometry/kdtree.hpp>
#include <pare/widgets/model/match_analysis.hpp>
#include <pare/widgets/palette.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pare::ui {

namespace {

std::uint8_t channel(double v) noexcept {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
}

Rgb mix(const Rgb& a, const Rgb& b, double t) noexcept {
  return {channel(a[0] + (b[0] - a[0]) * t), channel(a[1] + (b[1] - a[1]) * t),
          channel(a[2] + (b[2] - a[2]) * t)};
}

}  // namespace

std::vector<bool> classifyMatches(const std::vector<PointMatch>& matches,
                                  const Eigen::Isometry3d& T_target_source, double radius) {
  std::vector<bool> inlier(matches.size(), false);
  const double radiusSq = radius * radius;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const Eigen::Vector3d mapped = T_target_source * matches[i].source.cast<double>();
    inlier[i] = (mapped - matches[i].target.cast<double>()).squaredNorm() < radiusSq;
  }
  return inlier;
}

std::size_t countTrue(const std::vector<bool>& flags) noexcept {
  return static_cast<std::size_t>(std::count(flags.begin(), flags.end(), true));
}

Rgb rampColor(double t) noexcept {
  constexpr Rgb kLow{40, 60, 200};
  constexpr Rgb kMid{40, 200, 120};
  constexpr Rgb kHigh{250, 230, 40};
  const double u = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0);
  return u < 0.5 ? mix(kLow, kMid, 2.0 * u) : mix(kMid, kHigh, 2.0 * u - 1.0);
}

std::vector<float> nearestDistances(const std::vector<Eigen::Vector3f>& points,
                                    const Eigen::Isometry3d& T_other_points, const KdTree& other) {
  if (other.size() == 0) {
    return std::vector<float>(points.size(), std::numeric_limits<float>::infinity());
  }
  const Eigen::Isometry3f T = T_other_points.cast<float>();
  std::vector<Eigen::Vector3f> mapped(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    mapped[i] = T * points[i];
  }
  const KnnTable nearest = other.knnBatch(mapped, 1);
  std::vector<float> distances(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    distances[i] = std::sqrt(nearest.sqDistance(i, 0));
  }
  return distances;
}

Rgb distanceRampColor(double t) noexcept {
  constexpr Rgb kNear{30, 200, 70};
  constexpr Rgb kMid{245, 225, 40};
  constexpr Rgb kFar{215, 70, 20};  // not the outlier lines' red
  const double u = std::isnan(t) ? 1.0 : std::clamp(t, 0.0, 1.0);
  return u < 0.5 ? mix(kNear, kMid, 2.0 * u) : mix(kMid, kFar, 2.0 * u - 1.0);
}

Rgb distanceColor(float distance, double radius) noexcept {
  if (!(static_cast<double>(distance) < radius)) {
    return palette::kBeyondRadius;
  }
  return distanceRampColor(radius > 0.0 ? distance / radius : 1.0);
}

std::vector<Rgb> distanceColors(const std::vector<float>& distances, double radius) {
  std::vector<Rgb> colors(distances.size());
  for (std::size_t i = 0; i < distances.size(); ++i) {
    colors[i] = distanceColor(distances[i], radius);
  }
  return colors;
}

std::vector<bool> withinRadius(const std::vector<float>& distances, double radius) {
  std::vector<bool> within(distances.size());
  for (std::size_t i = 0; i < distances.size(); ++i) {
    within[i] = static_cast<double>(distances[i]) < radius;
  }
  return within;
}

std::vector<std::size_t> shownMatches(const std::vector<PointMatch>& matches,
                                      const std::vector<bool>& inlier, const ViewConfig& config) {
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (config.matchFilter == MatchFilter::InliersOnly && !inlier[i]) continue;
    if (config.matchFilter == MatchFilter::OutliersOnly && inlier[i]) continue;
    if (static_cast<double>(matches[i].score) < config.minMatchScore) continue;
    kept.push_back(i);
  }
  const auto byScore = [&matches](std::size_t a, std::size_t b) {
    return matches[a].score > matches[b].score || (matches[a].score == matches[b].score && a < b);
  };
  if (config.matchLimit > 0 && kept.size() > static_cast<std::size_t>(config.matchLimit)) {
    const auto limit = static_cast<std::ptrdiff_t>(config.matchLimit);
    std::nth_element(kept.begin(), kept.begin() + limit - 1, kept.end(), byScore);
    kept.resize(static_cast<std::size_t>(limit));
  }
  std::sort(kept.begin(), kept.end(), [&](std::size_t a, std::size_t b) {
    return inlier[a] != inlier[b] ? inlier[b] : byScore(a, b);
  });
  return kept;
}

void Range::include(double v) noexcept {
  if (empty()) {
    min = max = v;
    return;
  }
  min = std::min(min, v);
  max = std::max(max, v);
}

double Range::normalized(double v) const noexcept {
  if (empty() || max - min <= 0.0) {
    return 0.5;
  }
  return std::clamp((v - min) / (max - min), 0.0, 1.0);
}

Range axisRange(const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& T, int axis) {
  return heightRange(points, T, Eigen::Vector3d::Unit(std::clamp(axis, 0, 2)));
}

Range heightRange(const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& T,
                  const Eigen::Vector3d& up) {
  Range range;
  for (const auto& p : points) {
    range.include(up.dot(T * p.cast<double>()));
  }
  return range;
}

std::vector<Rgb> pointColors(const PointCloud& cloud, const ColorRequest& request) {
  std::vector<Rgb> colors(cloud.size(), request.cloudColor);
  if (request.mode == ColorMode::Height) {
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const double h = request.up.dot(request.T_view_cloud * cloud.points[i].cast<double>());
      colors[i] = rampColor(request.heights.normalized(h));
    }
  } else if (request.mode == ColorMode::Intensity && cloud.hasIntensity()) {
    Range range;
    for (const float v : cloud.intensity) {
      range.include(v);
    }
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const double scale = 0.25 + 0.75 * range.normalized(cloud.intensity[i]);
      colors[i] = mix({0, 0, 0}, request.cloudColor, scale);
    }
  } else if (request.mode == ColorMode::Own && cloud.hasColors()) {
    colors = cloud.colors;
  }
  return colors;
}

}  // namespace pare::ui
