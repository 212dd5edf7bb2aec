#include <pare/error.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/registration/engine.hpp>
#include <pare/registration/result.hpp>

#include <algorithm>
#include <cstdio>
#include <limits>

namespace pare {

const char* toString(RegistrationStatus status) noexcept {
  switch (status) {
    case RegistrationStatus::Ok:
      return "ok";
    case RegistrationStatus::NotConverged:
      return "not-converged";
    case RegistrationStatus::TooFewMatches:
      return "too-few-matches";
    case RegistrationStatus::Cancelled:
      return "cancelled";
    case RegistrationStatus::Degenerate:
      return "degenerate";
  }
  return "unknown";
}

double RegistrationResult::totalSeconds() const {
  double total = 0.0;
  for (const auto& t : timings) total += t.seconds;
  return total;
}

namespace {
void validateCloud(const std::shared_ptr<const PointCloud>& cloud, const char* which,
                   std::size_t minPoints) {
  if (!cloud) throw InvalidInput(std::string(which) + " cloud is missing");
  if (cloud->size() < minPoints) {
    throw InvalidInput(std::string(which) + " cloud has " + std::to_string(cloud->size()) +
                       " points; need >= " + std::to_string(minPoints));
  }
  if (const auto problem = cloud->consistencyProblem(); !problem.empty()) {
    throw InvalidInput(std::string(which) + " cloud: " + problem);
  }
  if (const long bad = cloud->firstNonFinitePoint(); bad >= 0) {
    throw InvalidInput(std::string(which) + " cloud: point " + std::to_string(bad) +
                       " has a NaN/Inf coordinate");
  }
}
}  // namespace

void validateInput(const RegistrationInput& input, std::size_t minPoints) {
  validateCloud(input.source, "source", minPoints);
  validateCloud(input.target, "target", minPoints);
  if (!input.T_initial.matrix().allFinite()) throw InvalidInput("initial transform is not finite");
  if (const std::string problem = initialPoseProblem(*input.source, *input.target, input.T_initial);
      !problem.empty()) {
    throw InvalidInput(problem);
  }
}

void resultToFileFrame(RegistrationResult& r, const Eigen::Vector3d& so,
                       const Eigen::Vector3d& to) {
  r.T_target_source = toFileFrame(r.T_target_source, so, to);
  for (Hypothesis& h : r.hypotheses) h.T_target_source = toFileFrame(h.T_target_source, so, to);
}

std::string initialPoseProblem(const PointCloud& source, const PointCloud& target,
                               const Eigen::Isometry3d& T) {
  if (source.empty() || target.empty() || T.matrix().isIdentity(0.0)) return {};
  const Bounds s = computeBounds(source.points), t = computeBounds(target.points);
  // The source's box under T (its eight corners), in double: T may be absurd.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1 ? s.max : s.min).x(), (k & 2 ? s.max : s.min).y(),
                                 (k & 4 ? s.max : s.min).z());
    const Eigen::Vector3d q = T * corner;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d tLo = t.min.cast<double>(), tHi = t.max.cast<double>();
  const double gap = (tLo - hi).cwiseMax(lo - tHi).cwiseMax(0.0).norm();
  const double size = std::max(s.extent().norm(), t.extent().norm());
  // A start ten cloud sizes away from the target is no alignment: a local method finds nothing
  // there, and at such offsets float coordinates lose the geometry.
  if (!(gap <= 10.0 * std::max(size, 1e-3))) {
    char text[400];
    std::snprintf(
        text, sizeof text,
        "the initial transform puts the source %.3g m away from the target (the clouds are %.3g m "
        "across): it is not an initial alignment of these clouds; check its units and that it is "
        "T_target_source (maps source points into the target frame), or leave it out",
        gap, size);
    return text;
  }
  return {};
}

}  // namespace pare
