// pare eval PAIRS_FILE|3DMATCH_DIR ...: runs an engine over many pairs and reports metrics.
#include <pare/error.hpp>
#include <pare/eval/batch.hpp>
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

eval::PairSet loadSet(const fs::path& input, const Args& args) {
  eval::PairSet set = eval::readPairSet(input, args.value("--fragments", ""));
  if (set.missing > 0)
    std::fprintf(stderr, "pare eval: %d pairs skipped: fragments not found\n", set.missing);
  return set;
}

/// The memory budget before the run, and a rejected cloud named by its file.
eval::PairRunHooks cliHooks() {
  eval::PairRunHooks hooks;
  hooks.check = [](const Engine& engine, const PointCloud& source, const PointCloud& target) {
    checkMemoryBudget(engine, source, target);
  };
  hooks.run = [](const Engine& engine, const RegistrationInput& input, const io::PairEntry& pair,
                 const ProgressFn& progress) {
    return runNamingFiles(engine, input, pair.source, pair.target, progress);
  };
  return hooks;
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
  eval::PairSet set = loadSet(args.positional()[0], args);
  if (const auto limit = args.integer("--limit");
      limit && *limit >= 0 && static_cast<std::size_t>(*limit) < set.pairs.size()) {
    set.pairs.resize(static_cast<std::size_t>(*limit));
    set.names.resize(set.pairs.size());
  }
  const auto rotateSeed = args.integer("--rotate-source");
  if (rotateSeed && *rotateSeed < 0) throw UsageError{"--rotate-source needs a seed >= 0"};
  const eval::MetricsConfig mc;
  const bool showProgress = !args.flag("--quiet");
  eval::CloudCache clouds;
  const eval::PairRunHooks hooks = cliHooks();
  std::vector<eval::PairMetrics> rows;
  for (std::size_t i = 0; i < set.pairs.size(); ++i) {
    const std::string prefix =
        "[" + std::to_string(i + 1) + "/" + std::to_string(set.pairs.size()) + "] " + set.names[i];
    std::optional<Eigen::Matrix3d> rotation;
    if (rotateSeed) rotation = eval::benchmarkRotation(static_cast<std::uint64_t>(*rotateSeed), i);
    rows.push_back(eval::runSetPair(*engine, set, i, clouds, mc,
                                    stderrProgress(prefix, showProgress), rotation, hooks)
                       .metrics);
    for (const std::string& note : clouds.takeNotes())
      std::fprintf(stderr, "pare eval: note: %s\n", note.c_str());
    endProgressLine(showProgress);
    printRow(i + 1, set.pairs.size(), rows.back());
    std::fflush(stdout);
  }
  printSummary(eval::summarize(rows, mc), mc, engineLabel(args));
  printConfidenceSummary(rows);
  if (const auto csv = args.value("--csv")) writeCsv(*csv, rows);
  return 0;
}

}  // namespace pare::cli
