#include <pare/error.hpp>
#include <pare/geometry/kdtree.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/train/augmentation.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace pare::train {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;

/// Uniform in [0, 1) from the top 53 bits (numpy's random_sample uses the same construction).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Unbiased index in [0, m), m >= 1: reject the incomplete top block of the 64-bit range.
std::size_t uniformIndex(std::mt19937_64& rng, std::uint64_t m) {
  const std::uint64_t bound = (std::numeric_limits<std::uint64_t>::max() / m) * m;
  std::uint64_t x = rng();
  while (x >= bound) x = rng();
  return static_cast<std::size_t>(x % m);
}

void requireRadius(double radius, const char* what) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw InvalidInput(std::string(what) + ": radius must be finite and > 0, got " +
                       std::to_string(radius));
  }
}

void requireNonEmpty(const TrainingSample& s, const char* what) {
  if (s.ref.empty() || s.src.empty()) {
    throw InvalidInput(std::string(what) + ": ref has " + std::to_string(s.ref.size()) +
                       " points and src " + std::to_string(s.src.size()) +
                       "; both clouds need >= 1 point");
  }
}

std::vector<Eigen::Vector3f> transformedPoints(const std::vector<Eigen::Vector3f>& points,
                                               const Eigen::Isometry3d& T) {
  std::vector<Eigen::Vector3f> out(points);
  transformInPlace(out, T);
  return out;
}

/// Overlap ratio without argument checks; 0 when a cloud is empty.
double overlapUnchecked(const TrainingSample& s, double radius) {
  if (s.ref.empty() || s.src.empty()) return 0.0;
  const KdTree srcTree(transformedPoints(s.src, s.T_ref_src));
  const auto r2 = static_cast<float>(radius * radius);
  long hits = 0;
  const long n = static_cast<long>(s.ref.size());
#pragma omp parallel for reduction(+ : hits) schedule(static)
  for (long i = 0; i < n; ++i) {
    if (srcTree.nearest(s.ref[static_cast<std::size_t>(i)]).second < r2) ++hits;
  }
  return static_cast<double>(hits) / static_cast<double>(n);
}

/// 1 where the nearest point of @p tree is strictly within sqrt(r2).
std::vector<std::uint8_t> nearestWithin(const std::vector<Eigen::Vector3f>& queries,
                                        const KdTree& tree, float r2) {
  std::vector<std::uint8_t> mask(queries.size(), 0);
  const long n = static_cast<long>(queries.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    mask[k] = tree.nearest(queries[k]).second < r2 ? 1 : 0;
  }
  return mask;
}

template <typename T>
std::vector<T> gather(const std::vector<T>& values, const std::vector<std::size_t>& indices) {
  std::vector<T> out;
  out.reserve(indices.size());
  for (const std::size_t i : indices) out.push_back(values[i]);
  return out;
}

bool allFinite(const std::vector<Eigen::Vector3f>& points) {
  return std::all_of(points.begin(), points.end(), [](const auto& p) { return p.allFinite(); });
}

void checkMaskSize(std::size_t maskSize, std::size_t cloudSize, const char* cloud) {
  if (maskSize != cloudSize) {
    throw InvalidInput(std::string("augmentSample: ") + cloud + " overlap mask has " +
                       std::to_string(maskSize) + " entries but the stored " + cloud +
                       " cloud has " + std::to_string(cloudSize) + " points");
  }
}

/// Throws on everything augmentSample() cannot work with.
void checkInputs(const TrainingSample& stored, const OverlapMasks& masks, bool willCrop,
                 const AugmentConfig& config) {
  const auto problems = validate(config);
  if (!problems.empty()) throw InvalidInput("augmentSample: invalid config: " + problems.front());
  requireNonEmpty(stored, "augmentSample");
  if (!allFinite(stored.ref) || !allFinite(stored.src)) {
    throw InvalidInput("augmentSample: the stored clouds contain a NaN/Inf coordinate");
  }
  if (!isRigid(stored.T_ref_src.matrix())) {
    throw InvalidInput("augmentSample: T_ref_src is not a rigid transform (orthonormal, det +1)");
  }
  const bool haveMasks = !masks.ref.empty() || !masks.src.empty();
  if (willCrop && !haveMasks) {
    throw InvalidInput(
        "augmentSample: this pair will be cropped (crop on, stored overlap above "
        "cropMinStoredOverlap) but no overlap masks were given");
  }
  if (haveMasks) {
    checkMaskSize(masks.ref.size(), stored.ref.size(), "ref");
    checkMaskSize(masks.src.size(), stored.src.size(), "src");
  }
}

/// Step 2 of §7.2: rotate exactly one cloud and update T accordingly.
void rotateOneSide(TrainingSample& s, std::mt19937_64& rng) {
  Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
  A.linear() = randomTrainingRotation(rng);
  if (uniform01(rng) > 0.5) {
    transformInPlace(s.ref, A);  // ref ← R_a ref: T ← R_a T (R ← R_a R, t ← R_a t)
    s.T_ref_src = A * s.T_ref_src;
  } else {
    transformInPlace(s.src, A);  // src ← R_a src: T ← T R_aᵀ
    s.T_ref_src = s.T_ref_src * A.inverse();
  }
}

/// Step 3 of §7.2: independent U(-w/2, w/2) per coordinate, point by point, x then y then z.
void addUniformNoise(std::vector<Eigen::Vector3f>& points, double width, std::mt19937_64& rng) {
  for (auto& p : points) {
    Eigen::Vector3d q = p.cast<double>();
    for (int a = 0; a < 3; ++a) q[a] += (uniform01(rng) - 0.5) * width;
    p = q.cast<float>();
  }
}

/// One RandomCrop (§7.4) of @p points / @p mask in place.
void randomCrop(std::vector<Eigen::Vector3f>& points, std::vector<std::uint8_t>& mask,
                double keepRatio, std::mt19937_64& rng) {
  const Eigen::Vector3d u = randomUnitVector(rng);
  const auto kept = cropAlongDirection(points, mask, u, keepRatio);
  points = gather(points, kept);
  mask = gather(mask, kept);
}

}  // namespace

std::vector<std::string> validate(const AugmentConfig& c) {
  std::vector<std::string> problems;
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(c.noiseWidth) || c.noiseWidth < 0.0) {
    problems.push_back("noiseWidth must be finite and >= 0, got " + std::to_string(c.noiseWidth));
  }
  if (!(c.cropKeepRatio > 0.0 && c.cropKeepRatio <= 1.0)) {
    problems.push_back("cropKeepRatio must be in (0, 1], got " + std::to_string(c.cropKeepRatio));
  }
  if (!finite(c.cropMinStoredOverlap)) problems.push_back("cropMinStoredOverlap must be finite");
  if (!finite(c.overlapRadius) || !(c.overlapRadius > 0.0)) {
    problems.push_back("overlapRadius must be finite and > 0, got " +
                       std::to_string(c.overlapRadius));
  }
  if (!finite(c.minOverlapAfterCrop)) problems.push_back("minOverlapAfterCrop must be finite");
  return problems;
}

Eigen::Matrix3d eulerZYX(double a, double b, double c) {
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(c, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return Rx * Ry * Rz;
}

Eigen::Matrix3d randomTrainingRotation(std::mt19937_64& rng) {
  const double a = uniform01(rng) * kTwoPi;
  const double b = uniform01(rng) * kTwoPi;
  const double c = uniform01(rng) * kTwoPi;
  return eulerZYX(a, b, c);
}

Eigen::Matrix3d rotatedBenchmarkRotation(std::mt19937_64& rng) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  while (v.squaredNorm() == 0.0) {  // a zero vector has probability ~2^-159; redraw it
    for (int k = 0; k < 3; ++k) v[k] = uniform01(rng) - 0.5;
  }
  const Eigen::Vector3d axis = v / v.norm() + Eigen::Vector3d::Constant(1e-8);
  const double theta = M_PI * uniform01(rng);
  const Eigen::Vector3d euler = axis * theta;  // the quirk: Euler angles, not axis-angle
  return eulerZYX(euler[0], euler[1], euler[2]);
}

Eigen::Vector3d randomUnitVector(std::mt19937_64& rng) {
  const double phi = uniform01(rng) * kTwoPi;
  const double cosTheta = -1.0 + 2.0 * uniform01(rng);
  const double sinTheta = std::sin(std::acos(cosTheta));
  return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

std::vector<std::size_t> pointLimitIndices(std::size_t n, std::size_t limit, std::mt19937_64& rng) {
  std::vector<std::size_t> perm(n);
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  if (limit == 0 || n <= limit) return perm;
  for (std::size_t i = 0; i < limit; ++i) {  // partial Fisher-Yates: a uniform ordered subset
    const std::size_t j = i + uniformIndex(rng, static_cast<std::uint64_t>(n - i));
    std::swap(perm[i], perm[j]);
  }
  perm.resize(limit);
  return perm;
}

double percentileLinear(std::vector<double> values, double q) {
  if (values.empty()) throw InvalidInput("percentileLinear: no values");
  if (!(q >= 0.0 && q <= 100.0)) {
    throw InvalidInput("percentileLinear: q must be in [0, 100], got " + std::to_string(q));
  }
  const double h = static_cast<double>(values.size() - 1) * (q / 100.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  std::nth_element(values.begin(), values.begin() + static_cast<long>(lo), values.end());
  const double a = values[lo];
  const double b =
      hi == lo ? a : *std::min_element(values.begin() + static_cast<long>(lo) + 1, values.end());
  const double t = h - static_cast<double>(lo);
  // numpy's lerp: from the nearer end, so t == 1 gives b exactly.
  return t >= 0.5 ? b - (b - a) * (1.0 - t) : a + (b - a) * t;
}

std::vector<std::size_t> cropAlongDirection(const std::vector<Eigen::Vector3f>& points,
                                            const std::vector<std::uint8_t>& overlapMask,
                                            const Eigen::Vector3d& direction, double keepRatio) {
  if (points.empty()) throw InvalidInput("cropAlongDirection: empty cloud");
  if (overlapMask.size() != points.size()) {
    throw InvalidInput("cropAlongDirection: mask has " + std::to_string(overlapMask.size()) +
                       " entries for " + std::to_string(points.size()) + " points");
  }
  if (!(keepRatio > 0.0 && keepRatio <= 1.0)) {
    throw InvalidInput("cropAlongDirection: keepRatio must be in (0, 1], got " +
                       std::to_string(keepRatio));
  }
  const Eigen::Vector3d c = centroid(points);
  std::vector<double> delta(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    delta[i] = (points[i].cast<double>() - c).dot(direction);
  }
  const double lowCut = percentileLinear(delta, (1.0 - keepRatio) * 100.0);
  const double highCut = percentileLinear(delta, keepRatio * 100.0);
  std::vector<std::size_t> a, b;
  std::size_t overlapA = 0, overlapB = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (delta[i] > lowCut) {
      a.push_back(i);
      overlapA += overlapMask[i] != 0 ? 1 : 0;
    }
    if (delta[i] < highCut) {
      b.push_back(i);
      overlapB += overlapMask[i] != 0 ? 1 : 0;
    }
  }
  return overlapA < overlapB ? a : b;
}

OverlapMasks computeOverlapMasks(const TrainingSample& s, double radius) {
  requireNonEmpty(s, "computeOverlapMasks");
  requireRadius(radius, "computeOverlapMasks");
  const auto r2 = static_cast<float>(radius * radius);
  const std::vector<Eigen::Vector3f> srcInRef = transformedPoints(s.src, s.T_ref_src);
  OverlapMasks masks;
  masks.ref = nearestWithin(s.ref, KdTree(srcInRef), r2);
  masks.src = nearestWithin(srcInRef, KdTree(s.ref), r2);
  return masks;
}

double overlapRatio(const TrainingSample& s, double radius) {
  requireNonEmpty(s, "overlapRatio");
  requireRadius(radius, "overlapRatio");
  return overlapUnchecked(s, radius);
}

std::optional<TrainingSample> augmentSample(const TrainingSample& stored, const OverlapMasks& masks,
                                            double storedOverlap, const AugmentConfig& config,
                                            std::mt19937_64& rng) {
  const bool willCrop = config.crop && storedOverlap > config.cropMinStoredOverlap;
  checkInputs(stored, masks, willCrop, config);

  // §7.2.1 / §2.1: point limit, ref first; the masks follow the kept indices.
  const auto refKeep = pointLimitIndices(stored.ref.size(), config.pointLimit, rng);
  const auto srcKeep = pointLimitIndices(stored.src.size(), config.pointLimit, rng);
  TrainingSample s{gather(stored.ref, refKeep), gather(stored.src, srcKeep), stored.T_ref_src};

  if (config.rotate) rotateOneSide(s, rng);  // §7.2.2
  if (config.noiseWidth > 0.0) {             // §7.2.3
    addUniformNoise(s.ref, config.noiseWidth, rng);
    addUniformNoise(s.src, config.noiseWidth, rng);
  }
  if (!willCrop) return s;

  // §7.2.4 / §7.4: crop ref, then src; the transform is unchanged.
  std::vector<std::uint8_t> refMask = gather(masks.ref, refKeep);
  std::vector<std::uint8_t> srcMask = gather(masks.src, srcKeep);
  randomCrop(s.ref, refMask, config.cropKeepRatio, rng);
  randomCrop(s.src, srcMask, config.cropKeepRatio, rng);
  if (s.ref.empty() || s.src.empty()) return std::nullopt;
  if (overlapUnchecked(s, config.overlapRadius) < config.minOverlapAfterCrop) return std::nullopt;
  return s;
}

}  // namespace pare::train
