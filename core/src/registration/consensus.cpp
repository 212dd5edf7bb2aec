#include <pare/error.hpp>
#include <pare/registration/consensus.hpp>

#include <cmath>

namespace pare {

PooledSupport pooledSupport(const std::vector<RegistrationResult>& runs, double radius) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw InvalidInput("consensus radius must be a positive number of metres, got " +
                       std::to_string(radius));
  }
  PooledSupport out;
  out.support.assign(runs.size(), 0);
  for (const RegistrationResult& r : runs) out.pooled += r.pointMatches.size();
  const double r2 = radius * radius;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (runs[k].status != RegistrationStatus::Ok) continue;
    const Eigen::Isometry3d& T = runs[k].T_target_source;
    std::size_t n = 0;
    for (const RegistrationResult& other : runs) {
      for (const PointMatch& m : other.pointMatches)
        n += (T * m.source.cast<double>() - m.target.cast<double>()).squaredNorm() < r2;
    }
    out.support[k] = n;
    if (out.best < 0 || n > out.support[static_cast<std::size_t>(out.best)])
      out.best = static_cast<int>(k);
  }
  return out;
}

}  // namespace pare
