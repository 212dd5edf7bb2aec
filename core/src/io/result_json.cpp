#include <pare/error.hpp>
#include <pare/eval/metrics.hpp>
#include <pare/eval/pose_clusters.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/result_json.hpp>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <utility>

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
      Json entry{{"inliers", h.numInliers},
                 {"from_matches", h.fromMatches},
                 {"T_target_source", matrix(h.T_target_source)}};
      if (opt.includeLayers && !h.engine.empty()) entry["engine"] = h.engine;
      hypotheses.push_back(std::move(entry));
    }
    root["hypotheses"] = std::move(hypotheses);
  }
  if (opt.includeMatches) {
    Json matches = Json::array();
    for (const auto& m : r.pointMatches) {
      Json entry{{"source", vec3(m.source)}, {"target", vec3(m.target)}, {"score", num(m.score)}};
      if (opt.includeLayers && m.superpointMatch >= 0)
        entry["superpoint_match"] = m.superpointMatch;
      matches.push_back(std::move(entry));
    }
    root["point_matches"] = std::move(matches);
  }
  if (opt.includeLayers) {
    const auto points = [](const std::vector<Eigen::Vector3f>& list) {
      Json out = Json::array();
      for (const auto& p : list) out.push_back(vec3(p));
      return out;
    };
    root["source_superpoints"] = points(r.sourceSuperpoints);
    root["target_superpoints"] = points(r.targetSuperpoints);
    Json matches = Json::array();
    for (const auto& m : r.superpointMatches) {
      matches.push_back(
          {{"source", m.sourceIndex}, {"target", m.targetIndex}, {"score", num(m.score)}});
    }
    root["superpoint_matches"] = std::move(matches);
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

/// Reads members of a parsed result; every problem names the text and the member.
class Reader {
public:
  explicit Reader(std::string what) : what_(std::move(what)) {}

  [[noreturn]] void fail(const std::string& member, const std::string& problem) const {
    throw InvalidInput(what_ + ": result member '" + member + "': " + problem);
  }

  double number(const Json& j, const std::string& member) const {
    if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!j.is_number()) fail(member, "expected a number");
    return j.get<double>();
  }

  template <typename Int>
  Int integer(const Json& j, const std::string& member) const {
    if (!j.is_number_integer()) fail(member, "expected a whole number");
    return j.get<Int>();
  }

  std::string text(const Json& j, const std::string& member) const {
    if (!j.is_string()) fail(member, "expected a string");
    return j.get<std::string>();
  }

  /// The list at @p key of @p object (empty when absent); a copy, so no temporary dangles.
  Json list(const Json& object, const char* key, const std::string& member) const {
    if (!object.contains(key)) return Json::array();
    const Json& j = object[key];
    if (!j.is_array()) fail(member, "expected a list");
    return j;
  }

  /// The object at @p key of @p object (empty when absent).
  Json members(const Json& object, const char* key) const {
    if (!object.contains(key)) return Json::object();
    const Json& j = object[key];
    if (!j.is_object()) fail(key, "expected an object");
    return j;
  }

  Eigen::Vector3d point(const Json& j, const std::string& member) const {
    if (!j.is_array() || j.size() != 3) fail(member, "expected 3 numbers");
    return {number(j[0], member), number(j[1], member), number(j[2], member)};
  }

  Eigen::Isometry3d transform(const Json& j, const std::string& member) const {
    if (!j.is_array() || j.size() != 4) fail(member, "expected a 4x4 matrix");
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      const Json& row = j[static_cast<std::size_t>(r)];
      if (!row.is_array() || row.size() != 4) fail(member, "expected a 4x4 matrix");
      for (int c = 0; c < 4; ++c) m(r, c) = number(row[static_cast<std::size_t>(c)], member);
    }
    Eigen::Isometry3d T;
    T.matrix() = m;
    return T;
  }

private:
  std::string what_;
};

RegistrationStatus statusFromName(const std::string& name, const Reader& read) {
  for (const RegistrationStatus s :
       {RegistrationStatus::Ok, RegistrationStatus::NotConverged, RegistrationStatus::TooFewMatches,
        RegistrationStatus::Cancelled, RegistrationStatus::Degenerate}) {
    if (name == toString(s)) return s;
  }
  read.fail("status", "unknown status '" + name + "'");
}

void readLists(const Json& root, const Reader& read, RegistrationResult& r) {
  if (root.contains("hypotheses")) {
    for (const Json& h : read.list(root, "hypotheses", "hypotheses")) {
      Hypothesis out;
      out.numInliers = read.integer<int>(h.value("inliers", Json()), "hypotheses.inliers");
      for (const Json& m : read.list(h, "from_matches", "hypotheses.from_matches"))
        out.fromMatches.push_back(read.integer<int>(m, "hypotheses.from_matches"));
      out.T_target_source =
          read.transform(h.value("T_target_source", Json()), "hypotheses.T_target_source");
      if (h.contains("engine")) out.engine = read.text(h["engine"], "hypotheses.engine");
      r.hypotheses.push_back(std::move(out));
    }
  }
  if (root.contains("point_matches")) {
    for (const Json& m : read.list(root, "point_matches", "point_matches")) {
      PointMatch out;
      out.source = read.point(m.value("source", Json()), "point_matches.source").cast<float>();
      out.target = read.point(m.value("target", Json()), "point_matches.target").cast<float>();
      out.score = static_cast<float>(read.number(m.value("score", Json()), "point_matches.score"));
      if (m.contains("superpoint_match"))
        out.superpointMatch =
            read.integer<int>(m["superpoint_match"], "point_matches.superpoint_match");
      r.pointMatches.push_back(out);
    }
  }
  for (const auto& [member, list] : {std::pair{"source_superpoints", &r.sourceSuperpoints},
                                     std::pair{"target_superpoints", &r.targetSuperpoints}}) {
    if (!root.contains(member)) continue;
    for (const Json& p : read.list(root, member, member))
      list->push_back(read.point(p, member).cast<float>());
  }
  if (root.contains("superpoint_matches")) {
    for (const Json& m : read.list(root, "superpoint_matches", "superpoint_matches")) {
      SuperpointMatch out;
      out.sourceIndex = read.integer<int>(m.value("source", Json()), "superpoint_matches.source");
      out.targetIndex = read.integer<int>(m.value("target", Json()), "superpoint_matches.target");
      out.score =
          static_cast<float>(read.number(m.value("score", Json()), "superpoint_matches.score"));
      r.superpointMatches.push_back(out);
    }
  }
}

}  // namespace

RegistrationResult resultFromJson(const std::string& text, const std::string& what) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& error) {
    throw InvalidInput(what + ": not JSON (" + error.what() + ")");
  }
  if (!root.is_object()) throw InvalidInput(what + ": a result is a JSON object");
  const Reader read(what);
  try {
    RegistrationResult r;
    r.engine = read.text(root.value("engine", Json("")), "engine");
    r.status = statusFromName(read.text(root.value("status", Json("ok")), "status"), read);
    r.message = read.text(root.value("message", Json("")), "message");
    for (const Json& note : read.list(root, "notes", "notes"))
      r.notes.push_back(read.text(note, "notes"));
    r.T_target_source = read.transform(root.value("T_target_source", Json()), "T_target_source");
    r.numInliers = read.integer<std::size_t>(root.value("num_inliers", Json(0)), "num_inliers");
    r.inlierRmse = read.number(root.value("inlier_rmse", Json(0.0)), "inlier_rmse");
    r.fitness = read.number(root.value("fitness", Json(0.0)), "fitness");
    r.numHypothesesScored = read.integer<std::size_t>(root.value("num_hypotheses_scored", Json(0)),
                                                      "num_hypotheses_scored");
    r.winningHypothesis =
        read.integer<int>(root.value("winning_hypothesis", Json(-1)), "winning_hypothesis");
    if (root.contains("fit_check")) {
      const Json& f = root["fit_check"];
      PoseFitCheck check;
      check.fitness = read.number(f.value("fitness", Json()), "fit_check.fitness");
      check.runnerUpFitness =
          read.number(f.value("runner_up_fitness", Json()), "fit_check.runner_up_fitness");
      check.distinctPoses =
          read.integer<std::size_t>(f.value("distinct_poses", Json()), "fit_check.distinct_poses");
      check.distance = read.number(f.value("distance_m", Json()), "fit_check.distance_m");
      check.runnerUpHypothesis = read.integer<int>(f.value("runner_up_hypothesis", Json(-1)),
                                                   "fit_check.runner_up_hypothesis");
      r.fitCheck = check;
    }
    if (root.contains("pick")) {
      const Json& p = root["pick"];
      EnginePick pick;
      pick.engine = read.text(p.value("engine", Json("")), "pick.engine");
      const Json runnerUp = p.value("runner_up_engine", Json(nullptr));
      pick.runnerUpEngine =
          runnerUp.is_null() ? std::string() : read.text(runnerUp, "pick.runner_up_engine");
      pick.support = read.integer<std::size_t>(p.value("support", Json(0)), "pick.support");
      pick.runnerUpSupport = read.integer<std::size_t>(p.value("runner_up_support", Json(0)),
                                                       "pick.runner_up_support");
      r.pick = pick;
    }
    const Json timings = read.members(root, "timings");
    for (const auto& [stage, seconds] : timings.items())
      r.timings.push_back({stage, read.number(seconds, "timings." + stage)});
    const Json sizes = read.members(root, "sizes");
    for (const auto& [name, count] : sizes.items())
      r.sizes.emplace_back(name, read.integer<std::size_t>(count, "sizes." + name));
    readLists(root, read, r);
    const auto n = static_cast<int>(r.hypotheses.size());
    if (r.winningHypothesis >= n || r.winningHypothesis < -1)
      read.fail("winning_hypothesis", "no such hypothesis");
    return r;
  } catch (const Json::exception& error) {
    throw InvalidInput(what + ": " + error.what());
  }
}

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
