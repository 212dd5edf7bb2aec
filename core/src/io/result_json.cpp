#include <pare/geometry/transform.hpp>
#include <pare/eval/metrics.hpp>
#include <pare/eval/pose_clusters.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/result_json.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace pare::io {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string matrix(const Eigen::Isometry3d& T) {
  std::string s = "[";
  for (int r = 0; r < 4; ++r) {
    s += r ? ", [" : "[";
    for (int c = 0; c < 4; ++c) s += (c ? ", " : "") + num(T.matrix()(r, c));
    s += "]";
  }
  return s + "]";
}

std::string vec3(const Eigen::Vector3f& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

void writeLists(std::ostringstream& o, const RegistrationResult& r, const ResultJsonOptions& opt) {
  if (opt.includeHypotheses) {
    o << ",\n  \"hypotheses\": [";
    for (std::size_t i = 0; i < r.hypotheses.size(); ++i) {
      const auto& h = r.hypotheses[i];
      o << (i ? ",\n    " : "\n    ") << "{\"inliers\": " << h.numInliers << ", \"from_matches\": [";
      for (std::size_t j = 0; j < h.fromMatches.size(); ++j) o << (j ? ", " : "") << h.fromMatches[j];
      o << "], \"T_target_source\": " << matrix(h.T_target_source) << "}";
    }
    o << (r.hypotheses.empty() ? "]" : "\n  ]");
  }
  if (opt.includeMatches) {
    o << ",\n  \"point_matches\": [";
    for (std::size_t i = 0; i < r.pointMatches.size(); ++i) {
      const auto& m = r.pointMatches[i];
      o << (i ? ",\n    " : "\n    ") << "{\"source\": " << vec3(m.source)
        << ", \"target\": " << vec3(m.target) << ", \"score\": " << num(m.score) << "}";
    }
    o << (r.pointMatches.empty() ? "]" : "\n  ]");
  }
}

}  // namespace

std::string resultToJson(const RegistrationResult& r, const ResultJsonOptions& opt) {
  std::ostringstream o;
  o << "{\n  \"engine\": " << jsonString(r.engine) << ",\n  \"status\": " << jsonString(toString(r.status))
    << ",\n  \"message\": " << jsonString(r.message)
    << ",\n  \"confidence\": " << jsonString(eval::estimateConfidence(r).summary) << ",\n  \"notes\": [";
  for (std::size_t i = 0; i < r.notes.size(); ++i) o << (i ? ", " : "") << jsonString(r.notes[i]);
  o << "],\n  \"T_target_source\": "
    << matrix(r.T_target_source) << ",\n  \"num_inliers\": " << r.numInliers
    << ",\n  \"inlier_rmse\": " << num(r.inlierRmse) << ",\n  \"fitness\": " << num(r.fitness)
    << ",\n  \"num_point_matches\": " << r.pointMatches.size()
    << ",\n  \"num_superpoint_matches\": " << r.superpointMatches.size()
    << ",\n  \"num_hypotheses_scored\": " << r.numHypothesesScored
    << ",\n  \"winning_hypothesis\": " << r.winningHypothesis;
  if (r.fitCheck) {
    o << ",\n  \"fit_check\": {\"fitness\": " << num(r.fitCheck->fitness)
      << ", \"runner_up_fitness\": " << num(r.fitCheck->runnerUpFitness)
      << ", \"distinct_poses\": " << r.fitCheck->distinctPoses << ", \"distance_m\": " << num(r.fitCheck->distance)
      << ", \"runner_up_hypothesis\": " << r.fitCheck->runnerUpHypothesis << "}";
  }
  if (r.pick) {
    o << ",\n  \"pick\": {\"engine\": " << jsonString(r.pick->engine) << ", \"runner_up_engine\": "
      << (r.pick->runnerUpEngine.empty() ? std::string("null") : jsonString(r.pick->runnerUpEngine))
      << ", \"support\": " << r.pick->support << ", \"runner_up_support\": " << r.pick->runnerUpSupport << "}";
  }
  o
    << ",\n  \"total_seconds\": " << num(r.totalSeconds()) << ",\n  \"timings\": {";
  for (std::size_t i = 0; i < r.timings.size(); ++i) {
    o << (i ? ", " : "") << jsonString(r.timings[i].stage) << ": " << num(r.timings[i].seconds);
  }
  o << "},\n  \"sizes\": {";
  for (std::size_t i = 0; i < r.sizes.size(); ++i) {
    o << (i ? ", " : "") << jsonString(r.sizes[i].first) << ": " << r.sizes[i].second;
  }
  o << "}";
  const bool offset = !opt.sourceOrigin.isZero(0.0) || !opt.targetOrigin.isZero(0.0);
  if (offset) {
    const auto vec = [](const Eigen::Vector3d& v) {
      return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
    };
    o << ",\n  \"source_origin\": " << vec(opt.sourceOrigin) << ",\n  \"target_origin\": " << vec(opt.targetOrigin);
  }
  if (opt.T_groundTruth) {
    const auto& gt = *opt.T_groundTruth;
    // TE at the clouds' origins (as `pare register` prints it): see ResultJsonOptions.
    const Eigen::Isometry3d est = toLocalFrame(r.T_target_source, opt.sourceOrigin, opt.targetOrigin);
    const Eigen::Isometry3d truth = toLocalFrame(gt, opt.sourceOrigin, opt.targetOrigin);
    o << ",\n  \"ground_truth\": " << matrix(gt) << ",\n  \"errors\": {\"re_deg\": "
      << num(eval::rotationErrorDeg(est.linear(), truth.linear()))
      << ", \"te_m\": " << num(eval::translationError(est.translation(), truth.translation()))
      << "}";
  }
  writeLists(o, r, opt);
  o << "\n}\n";
  return o.str();
}

void writeResultJson(const std::filesystem::path& file, const RegistrationResult& result,
                     const ResultJsonOptions& options) {
  const std::string text = resultToJson(result, options);
  writeFileAtomically(file, [&text](std::ostream& out) { out << text; });
}

}  // namespace pare::io
