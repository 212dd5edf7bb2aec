#include <pare/error.hpp>
#include <pare/sim/depth_sensor.hpp>
#include <pare/sim/sim_random.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pare::sim {
namespace {

constexpr float kDeg = static_cast<float>(M_PI / 180.0);

/// Noise-free render: depth along the optical axis, |cos| of the incidence angle, primitive.
struct CleanImage {
  std::vector<float> z;
  std::vector<float> cosIncidence;
  std::vector<int> primitive;
};

CleanImage castRays(const RayScene& scene, const Eigen::Isometry3d& T_world_camera,
                    const DepthCamera& cam, const std::vector<Eigen::Vector3f>& rays,
                    float maxDepth) {
  CleanImage img;
  img.z.assign(rays.size(), 0.0f);
  img.cosIncidence.assign(rays.size(), 0.0f);
  img.primitive.assign(rays.size(), -1);
  const Eigen::Matrix3f R = T_world_camera.linear().cast<float>();
  const Eigen::Vector3f o = T_world_camera.translation().cast<float>();
#pragma omp parallel for schedule(dynamic, 2)
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const auto i = static_cast<std::size_t>(v * cam.width + u);
      const Eigen::Vector3f& dc = rays[i];
      const Eigen::Vector3f d = R * dc;
      const RayHit hit = scene.intersect(o, d, 1e-3f, 1.05f * maxDepth / dc.z());
      if (!hit.hit()) continue;
      img.z[i] = hit.t * dc.z();
      img.cosIncidence[i] = std::abs(hit.normal.dot(d));
      img.primitive[i] = hit.primitive;
    }
  }
  return img;
}

/// Pixels the projector (at +baseline along camera x) cannot illuminate: scanning each row from
/// the projector side, a pixel whose projector column is not left of every column seen so far is
/// occluded.
std::vector<unsigned char> projectorShadow(const CleanImage& img, const DepthCamera& cam,
                                           float baseline) {
  std::vector<unsigned char> shadow(img.z.size(), 0);
  if (baseline <= 0.0f) return shadow;
  const float fb = static_cast<float>(cam.fx) * baseline;
  for (int v = 0; v < cam.height; ++v) {
    float minColumn = std::numeric_limits<float>::infinity();
    for (int u = cam.width - 1; u >= 0; --u) {
      const auto i = static_cast<std::size_t>(v * cam.width + u);
      if (img.z[i] <= 0.0f) continue;
      const float column = static_cast<float>(u) - fb / img.z[i];
      if (column > minColumn)
        shadow[i] = 1;
      else
        minColumn = column;
    }
  }
  return shadow;
}

bool isEdge(const CleanImage& img, const DepthCamera& cam, const SensorConfig& s, int u, int v) {
  const float z = img.z[static_cast<std::size_t>(v * cam.width + u)];
  const float jump = s.edgeJumpBase + s.edgeJumpRel * z;
  const std::array<std::array<int, 2>, 4> nbs = {{{u - 1, v}, {u + 1, v}, {u, v - 1}, {u, v + 1}}};
  for (const auto& nb : nbs) {
    if (nb[0] < 0 || nb[1] < 0 || nb[0] >= cam.width || nb[1] >= cam.height) continue;
    const float zn = img.z[static_cast<std::size_t>(nb[1] * cam.width + nb[0])];
    if (zn <= 0.0f || std::abs(zn - z) > jump) return true;
  }
  return false;
}

/// Whether pixel (u, v) returns anything (range, incidence, edges, shadow, dropout).
bool returns(const CleanImage& img, const std::vector<unsigned char>& shadow, const RayScene& scene,
             const DepthCamera& cam, const SensorConfig& s, int u, int v, SimRng& rng) {
  const auto i = static_cast<std::size_t>(v * cam.width + u);
  const float z = img.z[i];
  if (z < s.minDepth || z > s.maxDepth || shadow[i]) return false;
  const float c = img.cosIncidence[i];
  if (c < std::cos(s.maxIncidenceDeg * kDeg)) return false;
  if (c < std::cos(s.grazingStartDeg * kDeg)) {
    const float theta = std::acos(c);
    const float a =
        (theta - s.grazingStartDeg * kDeg) / ((s.maxIncidenceDeg - s.grazingStartDeg) * kDeg);
    if (rng.chance(a * a)) return false;
  }
  if (rng.chance(s.dropout)) return false;
  const float material = scene.primitives()[static_cast<std::size_t>(img.primitive[i])].dropout;
  if (material > 0.0f && rng.chance(material)) return false;
  return !(isEdge(img, cam, s, u, v) && rng.chance(s.edgeDropout));
}

/// Measured depth for a returning pixel: distortion, axial noise, disparity quantisation.
float measuredDepth(float z, float cosIncidence, float distortion, const SensorConfig& s,
                    SimRng& rng) {
  float sigma = s.noiseBase + s.noiseQuadratic * (z - s.noiseZ0) * (z - s.noiseZ0);
  if (cosIncidence < 0.77f) {  // theta > 40 deg: the incidence term starts to matter
    const float theta = std::acos(cosIncidence);
    const float grazing = theta / (0.5f * static_cast<float>(M_PI) - theta);
    sigma += 0.0001f / std::sqrt(z) * grazing * grazing;
  }
  float zm = z * (1.0f + distortion) + sigma * static_cast<float>(rng.normal());
  if (s.disparityStep > 0.0f && zm > 0.0f) {
    const float level = std::max(1.0f, std::round(1.0f / (zm * s.disparityStep)));
    zm = 1.0f / (level * s.disparityStep);
  }
  return zm;
}

}  // namespace

DepthSensor::DepthSensor(const DepthCamera& camera, const SensorConfig& config,
                         std::uint64_t sensorSeed)
    : camera_(camera), config_(config) {
  if (camera.width < 2 || camera.height < 2 || !(camera.fx > 0.0) || !(camera.fy > 0.0)) {
    throw InvalidInput(
        "DepthSensor: the camera needs at least 2 x 2 pixels and positive focal lengths");
  }
  // The fixed low-frequency relative depth error: four random plane waves over the image,
  // scaled so that the rms is about 0.7 * distortion and peaks near 1.5 * distortion.
  SimRng rng(sensorSeed);
  std::array<std::array<double, 3>, 4> waves{};
  for (auto& w : waves) {
    w = {rng.uniform(-1.5, 1.5) * 2.0 * M_PI / camera.width,
         rng.uniform(-1.5, 1.5) * 2.0 * M_PI / camera.height, rng.uniform(0.0, 2.0 * M_PI)};
  }
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      rays_.push_back(Eigen::Vector3f(static_cast<float>((u - camera.cx) / camera.fx),
                                      static_cast<float>((v - camera.cy) / camera.fy), 1.0f)
                          .normalized());
      double s = 0.0;
      for (const auto& w : waves) s += std::sin(w[0] * u + w[1] * v + w[2]);
      distortion_.push_back(static_cast<float>(0.5 * config.distortion * s));
    }
  }
}

DepthFrame DepthSensor::render(const RayScene& scene, const Eigen::Isometry3d& T_world_camera,
                               std::uint64_t frameSeed) const {
  const DepthCamera& cam = camera_;
  const SensorConfig& s = config_;
  const CleanImage img = castRays(scene, T_world_camera, cam, rays_, s.maxDepth);
  const std::vector<unsigned char> shadow = projectorShadow(img, cam, s.projectorBaseline);
  DepthFrame frame;
  frame.width = cam.width;
  frame.height = cam.height;
  frame.trueDepth = img.z;
  frame.depth.assign(img.z.size(), 0.0f);
  std::vector<std::vector<Eigen::Vector3f>> rowPoints(static_cast<std::size_t>(cam.height));
  std::vector<std::vector<Eigen::Vector3f>> rowTruth(static_cast<std::size_t>(cam.height));
#pragma omp parallel for schedule(static)
  for (int v = 0; v < cam.height; ++v) {
    SimRng rng(mixSeed(frameSeed, static_cast<std::uint64_t>(v)));
    for (int u = 0; u < cam.width; ++u) {
      if (!returns(img, shadow, scene, cam, s, u, v, rng)) continue;
      const auto i = static_cast<std::size_t>(v * cam.width + u);
      const float z = img.z[i];
      const float zm = measuredDepth(z, img.cosIncidence[i], distortion_[i], s, rng);
      frame.depth[i] = zm;
      const double um = u + s.lateralNoisePx * rng.normal();
      const double vm = v + s.lateralNoisePx * rng.normal();
      rowPoints[static_cast<std::size_t>(v)].emplace_back(
          static_cast<float>((um - cam.cx) / cam.fx) * zm,
          static_cast<float>((vm - cam.cy) / cam.fy) * zm, zm);
      rowTruth[static_cast<std::size_t>(v)].emplace_back(
          static_cast<float>((u - cam.cx) / cam.fx) * z,
          static_cast<float>((v - cam.cy) / cam.fy) * z, z);
    }
  }
  for (std::size_t v = 0; v < rowPoints.size(); ++v) {
    frame.points.insert(frame.points.end(), rowPoints[v].begin(), rowPoints[v].end());
    frame.truePoints.insert(frame.truePoints.end(), rowTruth[v].begin(), rowTruth[v].end());
  }
  return frame;
}

}  // namespace pare::sim
