#include <pare/error.hpp>
#include <pare/registration/engine.hpp>
#include <pare/registration/result.hpp>

namespace pare {

const char* toString(RegistrationStatus status) noexcept {
  switch (status) {
    case RegistrationStatus::Ok: return "ok";
    case RegistrationStatus::NotConverged: return "not-converged";
    case RegistrationStatus::TooFewMatches: return "too-few-matches";
    case RegistrationStatus::Cancelled: return "cancelled";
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
}

}  // namespace pare
