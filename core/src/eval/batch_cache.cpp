#include <pare/error.hpp>
#include <pare/eval/batch_cache.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/result_json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace pare::eval {

namespace {

using Json = nlohmann::ordered_json;

/// FNV-1a: the same on every machine, unlike std::hash.
std::string hashText(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

Json num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
double numberOf(const Json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

Json metricsJson(const PairMetrics& m) {
  return {{"name", m.name},
          {"scene", m.scene},
          {"ran", m.ran},
          {"status", m.status},
          {"re_deg", num(m.re)},
          {"te_m", num(m.te)},
          {"transform_ok", m.transformOk},
          {"ir", m.ir ? num(*m.ir) : Json(nullptr)},
          {"rmse_m", m.rmse ? num(*m.rmse) : Json(nullptr)},
          {"rmse_ok", m.rmseOk},
          {"counts_for_recall", m.countsForRecall},
          {"seconds", num(m.seconds)},
          {"inliers", m.numInliers},
          {"confidence", m.confidence},
          {"has_ground_truth", m.hasGroundTruth}};
}

PairMetrics metricsFrom(const Json& j) {
  PairMetrics m;
  m.name = j.at("name").get<std::string>();
  m.scene = j.at("scene").get<std::string>();
  m.ran = j.at("ran").get<bool>();
  m.status = j.at("status").get<std::string>();
  m.re = numberOf(j.at("re_deg"));
  m.te = numberOf(j.at("te_m"));
  m.transformOk = j.at("transform_ok").get<bool>();
  if (!j.at("ir").is_null()) m.ir = numberOf(j.at("ir"));
  if (!j.at("rmse_m").is_null()) m.rmse = numberOf(j.at("rmse_m"));
  m.rmseOk = j.at("rmse_ok").get<bool>();
  m.countsForRecall = j.at("counts_for_recall").get<bool>();
  m.seconds = numberOf(j.at("seconds"));
  m.numInliers = j.at("inliers").get<int>();
  m.confidence = j.at("confidence").get<std::string>();
  m.hasGroundTruth = j.at("has_ground_truth").get<bool>();
  return m;
}

}  // namespace

std::string settingsFingerprint(const std::string& engine, const EngineSettings& settings) {
  std::string text = engine;
  for (const auto& [name, values] : settings.values) {
    for (const auto& [key, value] : values) text += "|" + name + "." + key + "=" + toString(value);
  }
  return text;
}

std::filesystem::path BatchCache::folderFor(const std::filesystem::path& set) {
  if (std::filesystem::is_directory(set)) return set / "pare-results";
  std::filesystem::path folder = set;
  folder += ".pare-results";
  return folder;
}

BatchCache::BatchCache(std::filesystem::path folder, const std::string& engine,
                       const EngineSettings& settings)
    : folder_(std::move(folder)), fingerprint_(settingsFingerprint(engine, settings)) {}

BatchCache::BatchCache(std::filesystem::path folder, std::string fingerprint)
    : folder_(std::move(folder)), fingerprint_(std::move(fingerprint)) {}

std::filesystem::path BatchCache::fileOf(const PairSet& set, std::size_t index) const {
  const io::PairEntry& pair = set.pairs.at(index);
  // One folder per setup; one file per pair, named by its number and its files.
  const std::string setup = hashText(fingerprint_);
  const std::string key = hashText(pair.source.string() + "\n" + pair.target.string());
  char name[64];
  std::snprintf(name, sizeof name, "%05zu-%s.json", index, key.c_str());
  return folder_ / setup / name;
}

std::optional<PairRun> BatchCache::load(const PairSet& set, std::size_t index) const {
  const std::filesystem::path file = fileOf(set, index);
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  try {
    const Json root = Json::parse(text.str());
    const io::PairEntry& pair = set.pairs.at(index);
    if (root.at("setup").get<std::string>() != fingerprint_ ||
        root.at("source").get<std::string>() != pair.source.string() ||
        root.at("target").get<std::string>() != pair.target.string()) {
      return std::nullopt;  // another setup or other clouds: run again
    }
    PairRun run;
    run.metrics = metricsFrom(root.at("metrics"));
    if (root.contains("result") && !root.at("result").is_null()) {
      run.result = io::resultFromJson(root.at("result").dump(), file.string());
    }
    return run;
  } catch (const Json::exception& error) {
    throw IoError(file, std::string("damaged batch result (") + error.what() + ")");
  } catch (const InvalidInput& error) {
    throw IoError(file, std::string("damaged batch result (") + error.what() + ")");
  }
}

void BatchCache::store(const PairSet& set, std::size_t index, const PairRun& run) const {
  const std::filesystem::path file = fileOf(set, index);
  std::error_code error;
  std::filesystem::create_directories(file.parent_path(), error);
  if (error)
    throw IoError(file.parent_path(), "cannot make the results folder: " + error.message());
  const io::PairEntry& pair = set.pairs.at(index);
  Json root{{"format", "pare-batch-result"},  {"version", 1},
            {"setup", fingerprint_},          {"source", pair.source.string()},
            {"target", pair.target.string()}, {"metrics", metricsJson(run.metrics)}};
  if (run.result) {
    io::ResultJsonOptions everything;
    everything.includeMatches = true;
    everything.includeLayers = true;
    root["result"] = Json::parse(io::resultToJson(*run.result, everything));
  }
  const std::string text = root.dump(-1, ' ', false, Json::error_handler_t::replace);
  io::writeFileAtomically(file, [&text](std::ostream& out) { out << text << '\n'; });
}

}  // namespace pare::eval
