// The trainer's run folder: checkpoint file names, the resumable state, the CSV logs.
#include "trainer_files.hpp"

#include <pare/error.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/csv.hpp>

#include <fstream>
#include <sstream>
#include <vector>

namespace pare::trainer_detail {

namespace fs = std::filesystem;

fs::path modelFile(const fs::path& dir, long it) {
  return dir / ("checkpoint-" + std::to_string(it) + ".pt");
}
fs::path optimFile(const fs::path& dir, long it) {
  return dir / ("checkpoint-" + std::to_string(it) + ".optim");
}
fs::path emaFile(const fs::path& dir, long it) {
  return dir / ("checkpoint-" + std::to_string(it) + ".ema.pt");
}

void writeState(const fs::path& dir, const RunState& s) {
  io::writeFileAtomically(dir / "checkpoint.state", [&s](std::ostream& o) {
    o << "pare-train-state 1\n"
      << "config " << s.config << '\n'
      << "iteration " << s.iteration << '\n';
    o.precision(17);
    o << "best_tr " << s.bestTr << '\n'
      << "best_re " << s.bestRe << '\n'
      << "rng " << s.rng << '\n';
  });
}

bool readState(const fs::path& dir, RunState& s) {
  const fs::path file = dir / "checkpoint.state";
  std::ifstream in(file);
  if (!in) return false;
  std::string key, magic;
  int version = 0;
  if (!(in >> magic >> version) || magic != "pare-train-state" || version != 1)
    throw IoError(file, "not a training state file");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto sp = line.find(' ');
    if (sp == std::string::npos) continue;
    key = line.substr(0, sp);
    const std::string value = line.substr(sp + 1);
    if (key == "config")
      s.config = value;
    else if (key == "iteration")
      s.iteration = std::stol(value);
    else if (key == "best_tr")
      s.bestTr = std::stod(value);
    else if (key == "best_re")
      s.bestRe = std::stod(value);
    else if (key == "rng")
      s.rng = value;
  }
  if (s.iteration <= 0 || s.rng.empty()) throw IoError(file, "incomplete training state");
  return true;
}

namespace {

/// Keeps the header and rows whose first field (iteration) is <= @p last.
void truncateCsv(const fs::path& file, long last) {
  std::ifstream in(file);
  if (!in) return;
  std::vector<std::string> keep;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header || (!line.empty() && std::stol(line.substr(0, line.find(','))) <= last))
      keep.push_back(line);
    header = false;
  }
  in.close();
  io::writeFileAtomically(file, [&keep](std::ostream& o) {
    for (const auto& l : keep) o << l << '\n';
  });
}

void appendLine(const fs::path& file, const std::string& header, const std::string& line) {
  const bool fresh = !fs::exists(file) || fs::file_size(file) == 0;
  std::ofstream o(file, std::ios::app);
  if (!o) throw IoError(file, "cannot append");
  if (fresh) o << header << '\n';
  o << line << '\n';
  o.flush();
  if (!o) throw IoError(file, "write failed");
}

std::string csvIteration(const TrainerIteration& r) {
  std::ostringstream o;
  o.precision(7);
  o << r.iteration << ',' << r.learningRate << ',' << r.coarse << ',' << r.fine << ',' << r.rotation
    << ',' << r.loss << ',' << r.gtNodeCorrespondences << ',' << r.patchPairs << ','
    << r.coarsePrecision << ',' << r.refPoints << ',' << r.srcPoints << ',' << r.seconds << ','
    << r.dataSeconds << ',' << r.forwardSeconds << ',' << r.backwardSeconds << ','
    << r.coarseBackbone << ',' << r.coarseBackbonePrecision;
  return o.str();
}

std::string csvValidation(const TrainerValidation& v) {
  std::ostringstream o;
  o.precision(7);
  o << v.iteration << ',' << v.pairs << ',' << v.transformOk << ',' << v.tr << ',' << v.rr << ','
    << v.ir << ',' << v.fmr << ',' << v.medianRe << ',' << v.medianTe << ',' << v.medianSeconds
    << ',' << (v.best ? 1 : 0);
  return o.str();
}

std::string csvPair(long iteration, const TrainerValidationPair& p) {
  std::ostringstream o;
  o.precision(7);
  o << iteration << ',' << io::csvField(p.name) << ',' << io::csvField(p.benchmark) << ','
    << (p.transformOk ? 1 : 0) << ',' << p.re << ',' << p.te << ',' << p.ir;
  return o.str();
}

constexpr const char* kIterationHeader =
    "iteration,lr,coarse_loss,fine_loss,rotation_loss,loss,gt_node_corr,patch_pairs,coarse_"
    "precision,ref_points,"
    "src_points,seconds,data_seconds,forward_seconds,backward_seconds,coarse_backbone_loss,"
    "coarse_backbone_precision";
constexpr const char* kValidationHeader =
    "iteration,pairs,transform_ok,tr,rr,ir,fmr,median_re_deg,median_te_m,median_seconds,best";
constexpr const char* kPairHeader = "iteration,pair,benchmark,transform_ok,re_deg,te_m,ir";

}  // namespace

void RunLog::truncate(long last) const {
  truncateCsv(dir_ / "log.csv", last);
  truncateCsv(dir_ / "validation.csv", last);
  truncateCsv(dir_ / "monitor.csv", last);
  truncateCsv(dir_ / "validation-pairs.csv", last);
  truncateCsv(dir_ / "monitor-pairs.csv", last);
}

void RunLog::append(const TrainerIteration& row) const {
  appendLine(dir_ / "log.csv", kIterationHeader, csvIteration(row));
}

void RunLog::append(const TrainerValidation& v) const {
  appendLine(dir_ / (v.monitor ? "monitor.csv" : "validation.csv"), kValidationHeader,
             csvValidation(v));
  const fs::path pairsFile = dir_ / (v.monitor ? "monitor-pairs.csv" : "validation-pairs.csv");
  for (const auto& p : v.perPair) appendLine(pairsFile, kPairHeader, csvPair(v.iteration, p));
}

}  // namespace pare::trainer_detail
