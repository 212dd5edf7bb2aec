// pare register SRC TGT ...: one pair, printed result, optional outputs.
#include <pare/eval/metrics.hpp>
#include <pare/eval/pose_clusters.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/result_json.hpp>
#include <pare/io/transform_io.hpp>

#include <cctype>
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "engine_options.hpp"
#include "progress_printer.hpp"
#include "run_checks.hpp"
#include "verbs.hpp"

namespace pare::cli {
namespace {

std::string toLowerAscii(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const char* kHelp =
    "usage: pare register SRC TGT [options]\n"
    "Estimates T_target_source (p_tgt = T * p_src) for one pair of clouds.\n\n"
    "  --init T.txt           initial alignment (4x4 text/json/npy); refiners start here; one\n"
    "                         that puts the source more than ten cloud sizes away is refused\n"
    "  --gt T.txt             ground truth: prints RE/TE/RMSE against it\n"
    "  --out aligned.ply      every source point, in input order, transformed (binary PLY)\n"
    "  --out-transform T.txt  the estimated T_target_source: T.txt 16 numbers row-major, T.json,\n"
    "                         or T.npy (4x4 float64); --init and --gt read all three back\n"
    "  --json result.json     the full result (status, timings, hypotheses...)\n"
    "  --json-matches         with --json: also every point match (source and target points,\n"
    "                         score, its superpoint match), the superpoints and their matches\n"
    "                         (what the workbench shows; to study a failure headless)\n"
    "  --quiet                no progress on stderr\n\n"
    "Exit codes: 0 registered; 1 ran but found no trustworthy transform (too-few-matches,\n"
    "degenerate: planar or collinear data; nothing written but\n"
    "--json); 2 could not run (bad input or options; nothing written). Output paths are\n"
    "checked before the registration starts, and the outputs appear together or not at all.\n\n";

void printResult(const RegistrationResult& r) {
  std::printf("engine: %s\nstatus: %s\n", r.engine.c_str(), toString(r.status));
  // Needs no ground truth: few inliers or a second candidate pose nearly as supported is "low".
  std::printf("confidence: %s\n", eval::estimateConfidence(r).summary.c_str());
  if (!r.message.empty()) std::printf("message: %s\n", r.message.c_str());
  for (const std::string& note : r.notes) std::printf("note: %s\n", note.c_str());
  std::printf("T_target_source:\n%s", io::formatTransform(r.T_target_source).c_str());
  // pointMatches may be a sample of the engine's matches (ICP keeps at most 5000 for display).
  std::printf("inliers: %zu (rmse %.4f m); %zu point matches recorded\n", r.numInliers,
              r.inlierRmse, r.pointMatches.size());
  if (r.numHypothesesScored > 0) {
    std::printf("hypotheses: %zu scored, %zu recorded\n", r.numHypothesesScored,
                r.hypotheses.size());
  }
  std::printf("time: %.3f s (", r.totalSeconds());
  for (std::size_t i = 0; i < r.timings.size(); ++i) {
    std::printf("%s%s %.3f", i ? ", " : "", r.timings[i].stage.c_str(), r.timings[i].seconds);
  }
  std::printf(")\n");
}

/// RE / TE / RMSE of @p T against @p gt, both between the stored points (TE is then measured at
/// the clouds' origins, which is what a georeferenced pair needs: in UTM coordinates a 0.1 deg
/// error alone moves the origin kilometres).
void printErrors(const Eigen::Isometry3d& T, const Eigen::Isometry3d& gt, const PointCloud& src) {
  const double re = eval::rotationErrorDeg(T.linear(), gt.linear());
  const double te = eval::translationError(T.translation(), gt.translation());
  const double rmse = eval::transformRmse(src.points, gt, T);
  std::printf("RE: %.4f deg\nTE: %.4f m\nRMSE: %.4f m\n", re, te, rmse);
}

}  // namespace

int runRegister(const std::vector<std::string>& argv) {
  ArgSpec spec{{"--init", "--gt", "--out", "--out-transform", "--json"},
               {"--quiet", "--json-matches", "--help"}};
  addEngineOptions(spec);
  const Args args(argv, spec);
  if (args.flag("--help")) {
    std::cout << kHelp << engineOptionsHelp();
    return 0;
  }
  if (args.positional().size() != 2) {
    throw UsageError{"register needs exactly two clouds, SRC and TGT (see pare register --help)"};
  }
  auto engine = makeEngine(args);
  // Refuse unusable output paths before any work.
  const auto outCloud = args.value("--out"), outTransform = args.value("--out-transform"),
             outJson = args.value("--json");
  if (outCloud && toLowerAscii(std::filesystem::path(*outCloud).extension().string()) != ".ply") {
    throw UsageError{"--out " + *outCloud +
                     ": the aligned cloud is written as binary PLY; name it .ply"};
  }
  checkOutputs({{"--out", outCloud}, {"--out-transform", outTransform}, {"--json", outJson}});
  const bool jsonMatches = args.flag("--json-matches");
  if (jsonMatches && !outJson) throw UsageError{"--json-matches needs --json FILE"};
  // Read everything first: a bad file must stop us before any work or output.
  const std::string sourceFile = args.positional()[0], targetFile = args.positional()[1];
  std::vector<std::string> readNotes;
  auto source = std::make_shared<PointCloud>(io::readCloud(sourceFile, &readNotes));
  auto target = std::make_shared<PointCloud>(io::readCloud(targetFile, &readNotes));
  const auto init = args.value("--init");
  const auto gtFile = args.value("--gt");
  // Transforms from and to files are between the files' coordinates; the engines work on the
  // stored points (PointCloud::origin: georeferenced clouds are stored against an offset).
  const Eigen::Vector3d so = source->origin, to = target->origin;
  RegistrationInput input{
      source, target,
      toLocalFrame(init ? io::readTransform(*init) : Eigen::Isometry3d::Identity(), so, to)};
  const std::optional<Eigen::Isometry3d> gt =
      gtFile ? std::optional(toLocalFrame(io::readTransform(*gtFile), so, to)) : std::nullopt;

  checkMemoryBudget(*engine, *source, *target);

  const bool showProgress = !args.flag("--quiet");
  RegistrationResult r = runNamingFiles(*engine, input, sourceFile, targetFile,
                                        stderrProgress("register", showProgress));
  r.notes.insert(r.notes.begin(), readNotes.begin(), readNotes.end());
  endProgressLine(showProgress);
  const Eigen::Isometry3d T_local = r.T_target_source;
  if (!so.isZero(0.0) || !to.isZero(0.0)) {
    r.notes.push_back(originNote(so, to));
    resultToFileFrame(r, so, to);
  }
  printResult(r);
  if (gt) printErrors(T_local, *gt, *source);

  const bool usable =
      r.status == RegistrationStatus::Ok || r.status == RegistrationStatus::NotConverged;
  io::AtomicWriteBatch outputs;
  std::string json, transformBytes;
  if (outJson) {
    io::ResultJsonOptions opt;
    if (gt) opt.T_groundTruth = toFileFrame(*gt, so, to);
    opt.sourceOrigin = so;
    opt.targetOrigin = to;
    opt.includeMatches = opt.includeLayers = jsonMatches;
    json = io::resultToJson(r, opt);
    outputs.add(*outJson, [&json](std::ostream& o) { o << json; });
  }
  PointCloud aligned;
  if (usable && outTransform) {
    transformBytes = io::encodeTransform(*outTransform, r.T_target_source);
    outputs.add(*outTransform, [&transformBytes](std::ostream& o) { o << transformBytes; });
  }
  if (usable && outCloud) {
    aligned = transformed(*source, T_local);
    aligned.origin = to;  // now in the target's frame
    io::addPlyToBatch(outputs, *outCloud, aligned);
  }
  outputs.commit();
  if (!usable) return 1;
  return 0;
}

}  // namespace pare::cli
