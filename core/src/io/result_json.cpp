#include <pare/eval/metrics.hpp>
#include <pare/eval/pose_clusters.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/result_json.hpp>

#include <cmath>
#include <nlohmann/json.hpp>

namespace pare::io {
namespace {

using Json = nlohmann::ordered_json;

/// NaN and infinities have no JSON form: null.
Json num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json matrix(const Eigen::Isometry3d& T) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) {
    Json row = Json::array();
    for (int c = 0; c < 4; ++c) row.push_back(num(T.matrix()(r, c)));
    rows.push_back(std::move(row));
  }
  return rows;
}

Json vec3(const Eigen::Vector3d& v) { return Json::array({num(v.x()), num(v.y()), num(v.z())}); }
Json vec3(const Eigen::Vector3f& v) { return vec3(Eigen::Vector3d(v.cast<double>())); }

Json lists(const RegistrationResult& r, const ResultJsonOptions& opt, Json root) {
  if (opt.includeHypotheses) {
    Json hypotheses = Json::array();
    for (const auto& h : r.hypotheses) {
      hypotheses.push_back({{"inliers", h.numInliers},
                            {"from_matches", h.fromMatches},
                            {"T_target_source", matrix(h.T_target_source)}});
    }
    root["hypotheses"] = std::move(hypotheses);
  }
  if (opt.includeMatches) {
    Json matches = Json::array();
    for (const auto& m : r.pointMatches) {
      matches.push_back(
          {{"source", vec3(m.source)}, {"target", vec3(m.target)}, {"score", num(m.score)}});
    }
    root["point_matches"] = std::move(matches);
  }
  return root;
}

/// Compact text; a string that is not UTF-8 (a Latin-1 file name in a note) gets U+FFFD where
/// it breaks instead of failing the whole write.
std::string dumped(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

/// One member per line, and one element per line in the long lists (hypotheses, matches): a
/// result stays readable and diffable, where dump(2) would give a 4x4 matrix 20 lines.
std::string layout(const Json& root) {
  std::string out = "{";
  bool first = true;
  for (const auto& [key, value] : root.items()) {
    out += first ? "\n  " : ",\n  ";
    first = false;
    out += dumped(Json(key)) + ": ";
    if (value.is_array() && !value.empty() && value.front().is_object()) {
      out += "[";
      for (std::size_t i = 0; i < value.size(); ++i)
        out += (i ? ",\n    " : "\n    ") + dumped(value[i]);
      out += "\n  ]";
    } else {
      out += dumped(value);
    }
  }
  return out + "\n}\n";
}

}  // namespace

std::string resultToJson(const RegistrationResult& r, const ResultJsonOptions& opt) {
  Json root{{"engine", r.engine},
            {"status", toString(r.status)},
            {"message", r.message},
            {"confidence", eval::estimateConfidence(r).summary},
            {"notes", r.notes},
            {"T_target_source", matrix(r.T_target_source)},
            {"num_inliers", r.numInliers},
            {"inlier_rmse", num(r.inlierRmse)},
            {"fitness", num(r.fitness)},
            {"num_point_matches", r.pointMatches.size()},
            {"num_superpoint_matches", r.superpointMatches.size()},
            {"num_hypotheses_scored", r.numHypothesesScored},
            {"winning_hypothesis", r.winningHypothesis}};
  if (r.fitCheck) {
    root["fit_check"] = {{"fitness", num(r.fitCheck->fitness)},
                         {"runner_up_fitness", num(r.fitCheck->runnerUpFitness)},
                         {"distinct_poses", r.fitCheck->distinctPoses},
                         {"distance_m", num(r.fitCheck->distance)},
                         {"runner_up_hypothesis", r.fitCheck->runnerUpHypothesis}};
  }
  if (r.pick) {
    root["pick"] = {{"engine", r.pick->engine},
                    {"runner_up_engine",
                     r.pick->runnerUpEngine.empty() ? Json(nullptr) : Json(r.pick->runnerUpEngine)},
                    {"support", r.pick->support},
                    {"runner_up_support", r.pick->runnerUpSupport}};
  }
  root["total_seconds"] = num(r.totalSeconds());
  Json timings = Json::object();
  for (const auto& t : r.timings) timings[t.stage] = num(t.seconds);
  root["timings"] = std::move(timings);
  Json sizes = Json::object();
  for (const auto& [name, count] : r.sizes) sizes[name] = count;
  root["sizes"] = std::move(sizes);
  if (!opt.sourceOrigin.isZero(0.0) || !opt.targetOrigin.isZero(0.0)) {
    root["source_origin"] = vec3(opt.sourceOrigin);
    root["target_origin"] = vec3(opt.targetOrigin);
  }
  if (opt.T_groundTruth) {
    const auto& gt = *opt.T_groundTruth;
    // TE at the clouds' origins (as `pare register` prints it): see ResultJsonOptions.
    const Eigen::Isometry3d est =
        toLocalFrame(r.T_target_source, opt.sourceOrigin, opt.targetOrigin);
    const Eigen::Isometry3d truth = toLocalFrame(gt, opt.sourceOrigin, opt.targetOrigin);
    root["ground_truth"] = matrix(gt);
    root["errors"] = {
        {"re_deg", num(eval::rotationErrorDeg(est.linear(), truth.linear()))},
        {"te_m", num(eval::translationError(est.translation(), truth.translation()))}};
  }
  return layout(lists(r, opt, std::move(root)));
}

void writeResultJson(const std::filesystem::path& file, const RegistrationResult& result,
                     const ResultJsonOptions& options) {
  const std::string text = resultToJson(result, options);
  writeFileAtomically(file, [&text](std::ostream& out) { out << text; });
}

}  // namespace pare::io
