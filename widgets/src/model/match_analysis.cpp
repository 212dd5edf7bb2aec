#include <pare/widgets/model/match_analysis.hpp>

#include <algorithm>
#include <cmath>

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
  Range range;
  const int a = std::clamp(axis, 0, 2);
  for (const auto& p : points) {
    range.include((T * p.cast<double>())[a]);
  }
  return range;
}

std::vector<Rgb> pointColors(const PointCloud& cloud, const ColorRequest& request) {
  std::vector<Rgb> colors(cloud.size(), request.cloudColor);
  if (request.mode == ColorMode::Height) {
    const int a = std::clamp(request.axis, 0, 2);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const double h = (request.T_view_cloud * cloud.points[i].cast<double>())[a];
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
