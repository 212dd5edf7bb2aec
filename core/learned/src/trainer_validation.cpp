// The trainer's held-out sets: registration of the validation and monitor pairs, and best.pt.
#include "trainer_validation.hpp"

#include <pare/eval/metrics.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/learned/parenet.hpp>

namespace pare::trainer_detail {

namespace fs = std::filesystem;

namespace {

std::vector<io::PairEntry> readHeldOut(const fs::path& file, std::size_t limit) {
  std::vector<io::PairEntry> pairs;
  if (file.empty()) return pairs;
  pairs = io::readPairsFile(file);
  if (limit > 0 && pairs.size() > limit) pairs.resize(limit);
  return pairs;
}

}  // namespace

HeldOutSets::HeldOutSets(const TrainerConfig& config)
    : outDir_(config.outDir),
      threads_(config.numThreads),
      validation_(readHeldOut(config.validation, config.validationLimit)),
      monitor_(readHeldOut(config.monitor, config.validationLimit)) {}

void HeldOutSets::validate(long it, const std::shared_ptr<ParenetModel>& weights,
                           ParenetModel& trained, RunState& state,
                           const std::function<void(const TrainerValidation&)>& report) {
  if (!validation_.empty()) {
    TrainerValidation v = evaluate(validation_, it, false, weights, trained);
    if (v.tr > state.bestTr || (v.tr == state.bestTr && v.medianRe < state.bestRe)) {
      v.best = true;
      state.bestTr = v.tr;
      state.bestRe = v.medianRe;
      saveParenetModel(*weights, outDir_ / "best.pt");
    }
    report(v);
  }
  if (!monitor_.empty()) report(evaluate(monitor_, it, true, weights, trained));
}

TrainerValidation HeldOutSets::evaluate(const std::vector<io::PairEntry>& pairs, long it,
                                        bool isMonitor,
                                        const std::shared_ptr<ParenetModel>& weights,
                                        ParenetModel& trained) {
  // One run per pair, the reference's grids: validation measures the network itself (and
  // stays comparable across the run); the grid consensus is an inference-time choice.
  ParenetEngineConfig ec;
  ec.gridPlacements = 1;
  // The engine sets the process's torch threads, and training goes on with what it leaves:
  // all cores here would oversubscribe a run given fewer (two runs side by side, spinning).
  ec.numThreads = threads_;
  const ParenetEngine engine(weights, ec);
  const eval::MetricsConfig mc;
  std::vector<eval::PairMetrics> rows;
  const std::vector<std::string> names = io::pairNames(pairs);
  for (const auto& pair : pairs) {
    for (const auto& f : {pair.source, pair.target}) {
      if (!clouds_.count(f)) clouds_[f] = std::make_shared<PointCloud>(io::readCloud(f));
    }
    const auto& src = clouds_[pair.source];
    const RegistrationResult r =
        engine.run({src, clouds_[pair.target], Eigen::Isometry3d::Identity()});
    rows.push_back(eval::evaluateResult(r, pair.T_target_source, mc, nullptr, &src->points));
    rows.back().name = pair.name();
  }
  trained.net->train();
  const eval::MetricsSummary s = eval::summarize(rows, mc);
  TrainerValidation v;
  v.monitor = isMonitor;
  v.iteration = it;
  v.pairs = s.numPairs;
  v.transformOk = s.numTransformOk;
  v.tr = s.trPair;
  v.rr = s.hasRmse ? s.rrPair : 0.0;
  v.ir = s.hasIr ? s.irPair : 0.0;
  v.fmr = s.hasIr ? s.fmrPair : 0.0;
  v.medianRe = s.medianRe;
  v.medianTe = s.medianTe;
  v.medianSeconds = s.medianSeconds;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    TrainerValidationPair p;
    p.name = names[i];
    p.benchmark = pairs[i].labels.empty() ? "" : pairs[i].labels.front();
    p.transformOk = rows[i].transformOk;
    p.re = rows[i].re;
    p.te = rows[i].te;
    p.ir = rows[i].ir.value_or(-1.0);
    if (p.benchmark == "3DLoMatch") {
      ++v.lowOverlapPairs;
      if (p.transformOk) ++v.lowOverlapOk;
    }
    v.perPair.push_back(std::move(p));
  }
  return v;
}

}  // namespace pare::trainer_detail
