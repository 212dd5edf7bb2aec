// pare eval PAIRS_FILE|3DMATCH_DIR ...: runs an engine over many pairs and reports metrics.
#include <pare/error.hpp>
#include <pare/eval/metrics.hpp>
#include <pare/eval/pair_list.hpp>
#include <pare/eval/threedmatch.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/train/augmentation.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "args.hpp"
#include "engine_options.hpp"
#include "progress_printer.hpp"
#include "run_checks.hpp"
#include "verbs.hpp"

namespace pare::cli {
namespace {

namespace fs = std::filesystem;

const char* kHelp =
    "usage: pare eval PAIRS_FILE|3DMATCH_DIR [options]\n"
    "Registers every pair and reports TR, RR, IR/FMR, RE/TE and times (parenet-spec.md §8).\n\n"
    "  PAIRS_FILE             lines 'SRC TGT [LABEL ...] T00 .. T33' (T = T_tgt_src); a line\n"
    "                         without the matrix is a pair without ground truth: it is run and\n"
    "                         listed, and counted in no figure of the summary\n"
    "  3DMATCH_DIR            a scene folder with gt.log (+gt.info, gt_overlap.log) or a folder\n"
    "                         of such scenes; fragments cloud_bin_N.* next to gt.log or under\n"
    "                         --fragments ROOT/<scene>/\n"
    "  --fragments ROOT       where the 3DMatch fragments are\n"
    "  --csv per_pair.csv     per-pair rows\n"
    "  --limit N              only the first N pairs\n"
    "  --rotate-source SEED   rotated benchmark: turn every source cloud by a random rotation\n"
    "                         about its origin (parenet-spec.md §7.5, as the paper's Rotated\n"
    "                         3DMatch/3DLoMatch; pair i uses seed SEED+i) and correct the GT\n"
    "  --quiet                no progress on stderr\n\n"
    "Exit code 0 when the evaluation ran (failed pairs are results, not errors), 2 when it\n"
    "could not run.\n\n";

struct Job {
  std::vector<io::PairEntry> pairs;
  std::map<std::pair<std::string, eval::PairKey>, eval::InfoMatrix> info;  // (scene, ids)
};

Job loadJob(const fs::path& input, const Args& args) {
  Job job;
  const eval::PairList list = eval::readPairList(input, args.value("--fragments", ""));
  job.pairs = list.pairs;
  for (const auto& s : list.scenes) {
    for (const auto& [key, m] : s.gtInfo) job.info[{s.name, key}] = m;
  }
  if (list.missing > 0)
    std::fprintf(stderr, "pare eval: %d pairs skipped: fragments not found\n", list.missing);
  return job;
}

std::shared_ptr<const PointCloud> cachedCloud(
    std::map<fs::path, std::shared_ptr<const PointCloud>>& cache, const fs::path& file) {
  auto it = cache.find(file);
  if (it == cache.end()) {
    std::vector<std::string> notes;
    it = cache.emplace(file, std::make_shared<PointCloud>(io::readCloud(file, &notes))).first;
    for (const std::string& note : notes)
      std::fprintf(stderr, "pare eval: note: %s\n", note.c_str());
  }
  return it->second;
}

/// A result on the rotated source (p' = R p) expressed for the original source: T·R, and the
/// matches' source points turned back, so every metric (gt.info RMSE included) uses the pair's
/// own ground truth and frame.
void unrotateResult(RegistrationResult& r, const Eigen::Matrix3d& R) {
  Eigen::Isometry3d rot = Eigen::Isometry3d::Identity();
  rot.linear() = R;
  r.T_target_source = r.T_target_source * rot;
  const Eigen::Matrix3f Rt = R.transpose().cast<float>();
  for (auto& m : r.pointMatches) m.source = Rt * m.source;
}

std::shared_ptr<const PointCloud> rotatedCloud(const PointCloud& cloud, const Eigen::Matrix3d& R) {
  auto out = std::make_shared<PointCloud>(cloud);
  const Eigen::Matrix3f Rf = R.cast<float>();
  for (auto& p : out->points) p = Rf * p;
  for (auto& n : out->normals) n = Rf * n;
  return out;
}

eval::PairMetrics runPair(const Engine& engine, const io::PairEntry& pair, const std::string& name,
                          const Job& job,
                          std::map<fs::path, std::shared_ptr<const PointCloud>>& cache,
                          const eval::MetricsConfig& mc, const ProgressFn& progress,
                          const std::optional<Eigen::Matrix3d>& rotation) {
  eval::PairMetrics m;
  try {
    const auto src = cachedCloud(cache, pair.source);
    const auto tgt = cachedCloud(cache, pair.target);
    checkMemoryBudget(engine, *src, *tgt);
    // The engine works on the stored points (PointCloud::origin); the ground truth is between the
    // files' coordinates.
    const Eigen::Isometry3d start =
        toLocalFrame(Eigen::Isometry3d::Identity(), src->origin, tgt->origin);
    RegistrationResult r =
        runNamingFiles(engine, {rotation ? rotatedCloud(*src, *rotation) : src, tgt, start},
                       pair.source, pair.target, progress);
    if (rotation) unrotateResult(r, *rotation);
    if (!pair.hasGroundTruth) {
      m = eval::describeResult(r);
    } else {
      const auto info = job.info.find({pair.scene, {pair.targetId, pair.sourceId}});
      m = eval::evaluateResult(r, toLocalFrame(pair.T_target_source, src->origin, tgt->origin), mc,
                               info == job.info.end() ? nullptr : &info->second, &src->points);
    }
  } catch (const Error& e) {
    m.ran = false;
    m.status = e.what();
  }
  m.name = name;
  m.scene = pair.scene;
  m.countsForRecall = pair.sourceId < 0 || pair.targetId < 0 || pair.sourceId > pair.targetId + 1;
  return m;
}

std::string opt(const std::optional<double>& v, const char* fmt) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, *v);
  return buf;
}

void printRow(std::size_t i, std::size_t n, const eval::PairMetrics& m) {
  if (!m.ran) {
    std::printf("[%zu/%zu] %-32s ERROR %s\n", i, n, m.name.c_str(), m.status.c_str());
    // Also on stderr: a typo in a pairs file must not pass as a registration failure.
    std::fprintf(stderr, "pare eval: pair %zu (%s) did not run: %s\n", i, m.name.c_str(),
                 m.status.c_str());
    return;
  }
  if (!m.hasGroundTruth) {
    std::printf("[%zu/%zu] %-32s %-8s no ground truth  inliers %5d  %-6s  %6.2f s\n", i, n,
                m.name.c_str(), m.status.c_str(), m.numInliers, m.confidence.c_str(), m.seconds);
    return;
  }
  std::printf(
      "[%zu/%zu] %-32s %-8s RE %7.3f deg  TE %6.3f m  RMSE %s  IR %s  inliers %5d  %-6s  %6.2f s  "
      "%s\n",
      i, n, m.name.c_str(), m.status.c_str(), m.re, m.te, opt(m.rmse, "%.3f").c_str(),
      opt(m.ir, "%.3f").c_str(), m.numInliers, m.confidence.c_str(), m.seconds,
      m.transformOk ? "OK" : "FAIL");
}

void printSummary(const eval::MetricsSummary& s, const eval::MetricsConfig& mc,
                  const std::string& engine) {
  std::printf("\nsummary: engine %s, %d pairs\n", engine.c_str(), s.numPairs);
  if (s.numWithoutGroundTruth > 0) {
    std::printf(
        "  %d more pair%s without ground truth: run and listed above, counted in no figure below\n",
        s.numWithoutGroundTruth, s.numWithoutGroundTruth == 1 ? "" : "s");
  }
  std::printf(
      "  TR (RE < %g deg, TE < %g m): %d/%d = %.1f%% (pair-averaged), %.1f%% (scene-averaged)\n",
      mc.reThresholdDeg, mc.teThreshold, s.numTransformOk, s.numPairs, 100.0 * s.trPair,
      100.0 * s.trScene);
  if (s.hasRmse) {
    std::printf(
        "  RR (RMSE < %g m): %d/%d recall pairs = %.1f%% (pair-averaged), %.1f%% "
        "(scene-averaged)\n",
        mc.rmseThreshold, s.numRmseOk, s.numRecallPairs, 100.0 * s.rrPair, 100.0 * s.rrScene);
  }
  if (s.hasIr) {
    std::printf("  IR (%g m): %.1f%%, FMR (IR >= %g): %.1f%% (pair-averaged)\n", mc.inlierRadius,
                100.0 * s.irPair, mc.fmrThreshold, 100.0 * s.fmrPair);
  }
  std::printf("  median RE %.3f deg, median TE %.3f m, median time %.2f s\n", s.medianRe,
              s.medianTe, s.medianSeconds);
  if (s.numTransformOk > 0) {
    std::printf("  mean RE %.3f deg, mean TE %.3f m over the %d successful pairs\n", s.meanReOk,
                s.meanTeOk, s.numTransformOk);
  } else {
    std::printf("  no successful pair (no mean RE / TE)\n");
  }
}

/// "confidence: high 5 (5 OK), low 2 (0 OK)": whether the ground-truth-free confidence tells the
/// failures apart.
void printConfidenceSummary(const std::vector<eval::PairMetrics>& rows) {
  std::string line;
  for (const char* level : {"high", "medium", "low", "unknown"}) {
    int n = 0, ok = 0;
    for (const auto& m : rows) {
      if (m.ran && m.hasGroundTruth && m.confidence == level) {
        ++n;
        ok += m.transformOk ? 1 : 0;
      }
    }
    if (n > 0)
      line += (line.empty() ? "" : ", ") + std::string(level) + " " + std::to_string(n) + " (" +
              std::to_string(ok) + " OK)";
  }
  if (!line.empty()) std::printf("  confidence: %s\n", line.c_str());
}

void writeCsv(const fs::path& file, const std::vector<eval::PairMetrics>& rows) {
  io::writeFileAtomically(file, [&rows](std::ostream& o) {
    o << "pair,scene,ran,status,re_deg,te_m,rmse_m,ir,inliers,seconds,transform_ok,rmse_ok,counts_"
         "for_recall,"
         "has_ground_truth,confidence\n";
    for (const auto& m : rows) {
      std::string status = m.status;
      for (char& c : status)
        if (c == ',' || c == '\n') c = ';';
      o << m.name << ',' << m.scene << ',' << m.ran << ',' << status << ',' << m.re << ',' << m.te
        << ',' << opt(m.rmse, "%.6f") << ',' << opt(m.ir, "%.6f") << ',' << m.numInliers << ','
        << m.seconds << ',' << m.transformOk << ',' << m.rmseOk << ',' << m.countsForRecall << ','
        << m.hasGroundTruth << ',' << m.confidence << '\n';
    }
  });
}

}  // namespace

int runEval(const std::vector<std::string>& argv) {
  ArgSpec spec{{"--csv", "--fragments", "--limit", "--rotate-source"}, {"--quiet", "--help"}};
  addEngineOptions(spec);
  const Args args(argv, spec);
  if (args.flag("--help")) {
    std::cout << kHelp << engineOptionsHelp();
    return 0;
  }
  if (args.positional().size() != 1)
    throw UsageError{"eval needs one PAIRS_FILE or 3DMATCH_DIR (see pare eval --help)"};
  const auto engine = makeEngine(args);
  checkOutputs({{"--csv", args.value("--csv")}});
  Job job = loadJob(args.positional()[0], args);
  if (const auto limit = args.integer("--limit");
      limit && *limit >= 0 && static_cast<std::size_t>(*limit) < job.pairs.size()) {
    job.pairs.resize(static_cast<std::size_t>(*limit));
  }
  const auto rotateSeed = args.integer("--rotate-source");
  if (rotateSeed && *rotateSeed < 0) throw UsageError{"--rotate-source needs a seed >= 0"};
  const eval::MetricsConfig mc;
  const bool showProgress = !args.flag("--quiet");
  std::map<fs::path, std::shared_ptr<const PointCloud>> cache;
  std::vector<eval::PairMetrics> rows;
  const std::vector<std::string> names = io::pairNames(job.pairs);
  for (std::size_t i = 0; i < job.pairs.size(); ++i) {
    const std::string prefix =
        "[" + std::to_string(i + 1) + "/" + std::to_string(job.pairs.size()) + "] " + names[i];
    std::optional<Eigen::Matrix3d> rotation;
    if (rotateSeed) {
      std::mt19937_64 rng(static_cast<std::uint64_t>(*rotateSeed) + i);
      rotation = train::rotatedBenchmarkRotation(rng);
    }
    rows.push_back(runPair(*engine, job.pairs[i], names[i], job, cache, mc,
                           stderrProgress(prefix, showProgress), rotation));
    endProgressLine(showProgress);
    printRow(i + 1, job.pairs.size(), rows.back());
    std::fflush(stdout);
  }
  printSummary(eval::summarize(rows, mc), mc, engineLabel(args));
  printConfidenceSummary(rows);
  if (const auto csv = args.value("--csv")) writeCsv(*csv, rows);
  return 0;
}

}  // namespace pare::cli
