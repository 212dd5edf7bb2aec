#pragma once
/// @file augmentation.hpp
/// @brief 3DMatch training-sample augmentation of PARE-Net (parenet-spec.md §2.1, §7.2, §7.4,
///        §7.5): point limit, random rotation of one cloud, uniform noise, RandomCrop, resample
///        test. Pure Eigen + std.
///
/// @note Determinism: every random draw comes from the one std::mt19937_64 passed in, through
///       portable transforms (never std::*_distribution, whose algorithms differ between standard
///       libraries): a uniform in [0, 1) is `(rng() >> 11) * 2^-53`; an index in [0, m) is an
///       unbiased rejection draw from rng(). The same seed gives the same sample everywhere.
///       Functions are reentrant; a generator must not be shared between threads.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace pare::train {

/// @brief One training pair; clouds in metres, T_ref_src maps src into the ref frame
///        (p_ref = T_ref_src * p_src, spec §0).
struct TrainingSample {
  std::vector<Eigen::Vector3f> ref;  ///< [m] reference (target) cloud
  std::vector<Eigen::Vector3f> src;  ///< [m] source cloud
  Eigen::Isometry3d T_ref_src = Eigen::Isometry3d::Identity();
};

/// @brief Per-point "overlapping" flags (non-zero = overlapping), index-aligned with the stored
///        (un-augmented, un-limited) clouds of a TrainingSample (spec §7.4).
struct OverlapMasks {
  std::vector<std::uint8_t> ref;
  std::vector<std::uint8_t> src;
};

/// @brief Settings of augmentSample(); defaults are the 3DMatch training values of the reference
///        implementation (experiments/3DMatch/config.py and the 3DMatch dataset class).
struct AugmentConfig {
  std::size_t pointLimit = 30000;  ///< [points] per cloud, spec §2.1 (0 = no limit)
  double noiseWidth = 0.005;       ///< [m] full width of the uniform noise, U(-w/2, w/2), §7.2.3
  bool rotate = true;              ///<     rotate one cloud at random, §7.2.2 / §7.5
  bool crop = true;                ///<     RandomCrop, §7.4
  double cropKeepRatio = 0.7;      ///<     fraction kept by each crop candidate, §7.4.3
  double cropMinStoredOverlap = 0.3;  ///<     crop only pairs whose stored overlap is > this
  double overlapRadius = 0.1;         ///< [m] radius of the recomputed overlap, §7.2.4
  double minOverlapAfterCrop = 0.1;   ///<     below this the sample is rejected, §7.2.4
};

/// @brief Problems with @p config (empty when it is usable), one readable sentence each.
[[nodiscard]] std::vector<std::string> validate(const AugmentConfig& config);

/// @brief R_x(c) * R_y(b) * R_z(a): extrinsic rotations about z by @p a, then y by @p b, then x
///        by @p c [rad] (scipy's `from_euler('zyx', [a, b, c])`), spec §7.5.
[[nodiscard]] Eigen::Matrix3d eulerZYX(double a, double b, double c);

/// @brief Training rotation, spec §7.5: a, b, c ~ U[0, 2π) drawn in that order, eulerZYX(a, b, c).
///        Covers SO(3) but is not uniform on it.
[[nodiscard]] Eigen::Matrix3d randomTrainingRotation(std::mt19937_64& rng);

/// @brief Rotated-benchmark rotation, spec §7.5 (a quirk, reproduced on purpose): v ~ U(-½, ½)³,
///        axis = v/|v| + 1e-8 per component, θ ~ U[0, π) (drawn after v), and the three numbers
///        axis·θ are used as the Euler angles (a, b, c) of eulerZYX(), not as an axis-angle.
[[nodiscard]] Eigen::Matrix3d rotatedBenchmarkRotation(std::mt19937_64& rng);

/// @brief A direction uniform on the unit sphere, spec §7.4.1: φ ~ U[0, 2π) then
///        cos θ ~ U[-1, 1); returns (sin θ cos φ, sin θ sin φ, cos θ).
[[nodiscard]] Eigen::Vector3d randomUnitVector(std::mt19937_64& rng);

/// @brief The point limit of spec §2.1: for n <= limit (or limit == 0) the identity 0..n-1 and no
///        draw; otherwise `limit` distinct indices drawn uniformly without replacement, in draw
///        order (like the reference's `permutation(n)[:limit]`, hence **not sorted**).
[[nodiscard]] std::vector<std::size_t> pointLimitIndices(std::size_t n, std::size_t limit,
                                                         std::mt19937_64& rng);

/// @brief The @p q-th percentile (q in [0, 100]) with linear interpolation between closest ranks,
///        like numpy's default `np.percentile`.
/// @throws pare::InvalidInput on an empty @p values or q outside [0, 100].
[[nodiscard]] double percentileLinear(std::vector<double> values, double q);

/// @brief One RandomCrop of spec §7.4 along a given @p direction (need not be unit length):
///        δ_i = (p_i − centroid)·u; A = {δ > P_(1−keep)}, B = {δ < P_keep}; returns A (ascending
///        indices) if A holds strictly fewer overlapping points than B, else B. So the slab richer
///        in overlap is the one cut away.
/// @throws pare::InvalidInput if @p points is empty, the mask size differs, or keepRatio is not
///         in (0, 1].
[[nodiscard]] std::vector<std::size_t> cropAlongDirection(
    const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint8_t>& overlapMask,
    const Eigen::Vector3d& direction, double keepRatio);

/// @brief Overlap masks of spec §7.4: a ref point overlaps if its nearest transformed src point
///        is strictly closer than @p radius; a src point if its nearest ref point is.
/// @throws pare::InvalidInput on an empty cloud or a radius that is not > 0.
[[nodiscard]] OverlapMasks computeOverlapMasks(const TrainingSample& s, double radius);

/// @brief Fraction of ref points whose nearest transformed src point is strictly closer than
///        @p radius (the reference's compute_overlap, spec §7.2.4).
/// @throws pare::InvalidInput on an empty cloud or a radius that is not > 0.
[[nodiscard]] double overlapRatio(const TrainingSample& s, double radius);

/// @brief The full 3DMatch sample pipeline of spec §7.2, in its order and with its draw order:
///        1. point limit on ref, then src (§2.1), masks re-indexed to the kept points;
///        2. if rotate: R_a = randomTrainingRotation(), then a coin (u > ½ rotates ref:
///           T ← R_a T; else src: T ← T R_aᵀ);
///        3. if noiseWidth > 0: uniform noise on every ref coordinate, then every src coordinate;
///        4. if crop and storedOverlap > cropMinStoredOverlap: RandomCrop of ref, then src (each
///           with its own randomUnitVector()), then the overlap at overlapRadius is recomputed.
/// @param masks May be empty when no crop can happen; otherwise sized like @p stored.
/// @return The augmented sample (T_ref_src updated), or std::nullopt when the cropped overlap
///         is below minOverlapAfterCrop (or a crop left a cloud empty): the caller then draws
///         another pair with the same generator.
/// @throws pare::InvalidInput on an empty cloud, a non-finite point, a non-rigid T_ref_src,
///         mask sizes that do not match the stored clouds, or an invalid @p config.
[[nodiscard]] std::optional<TrainingSample> augmentSample(const TrainingSample& stored,
                                                          const OverlapMasks& masks,
                                                          double storedOverlap,
                                                          const AugmentConfig& config,
                                                          std::mt19937_64& rng);

}  // namespace pare::train
