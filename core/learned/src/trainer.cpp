// PARE-Net trainer: sample -> augmentation -> pyramid -> losses -> Adam step; checkpoints, logs,
// validation on real pairs.
#include "parenet_model.hpp"
#include "preprocessing.hpp"
#include "trainer_files.hpp"
#include "trainer_steps.hpp"

#include <pare/error.hpp>
#include <pare/eval/metrics.hpp>
#include <pare/geometry/voxel_grid.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/pairs_file.hpp>
#include <pare/learned/parenet.hpp>
#include <pare/learned/trainer.hpp>

#include <torch/serialize.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <exception>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

namespace pare {
namespace {

using namespace trainer_detail;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Unbiased index in [0, n) from the run's generator (portable: no std distribution).
std::size_t drawIndex(std::mt19937_64& rng, std::size_t n) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t x;
  do x = rng();
  while (x >= limit);
  return static_cast<std::size_t>(x % n);
}

/// Training pairs, loaded on first use and kept (voxelised at the network's input voxel).
class PairSource {
public:
  PairSource(std::vector<io::PairEntry> entries, double voxel, double overlapRadius)
      : entries_(std::move(entries)), voxel_(voxel), radius_(overlapRadius), cache_(entries_.size()),
        loaded_(std::make_unique<std::once_flag[]>(entries_.size())) {}

  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] const io::PairEntry& entry(std::size_t i) const { return entries_[i]; }

  struct Stored {
    train::TrainingSample sample;
    train::OverlapMasks masks;
    double overlap = 0.0;
  };

  /// Loads pair i on first use; safe to call from several threads (each pair loads once).
  const Stored& get(std::size_t i) {
    std::call_once(loaded_[i], [this, i] {
      const io::PairEntry& e = entries_[i];
      Stored s;
      s.sample.src = load(e.source);
      s.sample.ref = load(e.target);
      s.sample.T_ref_src = e.T_target_source;
      s.masks = train::computeOverlapMasks(s.sample, radius_);
      s.overlap = e.overlap >= 0.0 ? e.overlap : train::overlapRatio(s.sample, radius_);
      cache_[i] = std::make_unique<Stored>(std::move(s));
    });
    return *cache_[i];
  }

private:
  std::vector<Eigen::Vector3f> load(const fs::path& file) const {
    const PointCloud cloud = io::readCloud(file);
    if (cloud.empty()) throw InvalidInput(file.string() + ": empty cloud");
    auto v = gridSubsample(cloud.points, static_cast<float>(voxel_));
    return v.size() >= cloud.size() * 95 / 100 ? cloud.points : v;
  }

  std::vector<io::PairEntry> entries_;
  double voxel_, radius_;
  std::vector<std::unique_ptr<Stored>> cache_;
  std::unique_ptr<std::once_flag[]> loaded_;
};

std::vector<io::PairEntry> readTrainingPairs(const std::vector<fs::path>& data, double minOverlap) {
  std::vector<io::PairEntry> all;
  std::size_t dropped = 0;
  for (const fs::path& d : data) {
    const fs::path file = fs::is_directory(d) ? d / "pairs.txt" : d;
    auto pairs = io::readPairsFile(file);
    for (auto& p : pairs) {
      if (!p.hasGroundTruth) throw InvalidInput(file.string() + ": line " + std::to_string(p.line) + ": training pair without ground truth");
      if (p.overlap >= 0.0 && p.overlap < minOverlap) {
        ++dropped;
        continue;
      }
      all.push_back(std::move(p));
    }
  }
  if (all.empty() && dropped > 0) {
    throw InvalidInput("no training pair has overlap >= " + std::to_string(minOverlap) + " (" +
                       std::to_string(dropped) + " below it)");
  }
  if (all.empty()) throw InvalidInput("no training pairs (give --data DIR|PAIRS)");
  return all;
}

torch::Tensor toTensor(const Eigen::Isometry3d& T) {
  torch::Tensor t = torch::empty({4, 4}, torch::kFloat32);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t[r][c] = static_cast<float>(T.matrix()(r, c));
  return t;
}

void copyParameters(ParenetModel& to, const ParenetModel& from) {
  torch::NoGradGuard noGrad;
  const auto a = to.net->named_parameters(true), b = from.net->named_parameters(true);
  for (const auto& item : b) a[item.key()].copy_(item.value());
  const auto c = to.net->named_buffers(true), d = from.net->named_buffers(true);
  for (const auto& item : d) c[item.key()].copy_(item.value());
}

/// The model a run starts from with --init: the file's own model when it was trained with this
/// configuration, else a model of this configuration given the file's weights, which works between
/// configurations of one network that differ only in lengths (e.g. 3dmatch from 3dmatch-5cm).
/// Every parameter and buffer must then match by name and shape.
std::shared_ptr<ParenetModel> initialModel(const fs::path& file, const ParenetConfig& netConfig,
                                           const std::function<void(const std::string&)>& message) {
  std::shared_ptr<ParenetModel> loaded = loadParenetModel(file);
  const ParenetConfig& own = loaded->net->config;
  if (own.name == netConfig.name && own.outputDim == netConfig.outputDim && own.initVoxelSize == netConfig.initVoxelSize) {
    return loaded;
  }
  std::shared_ptr<ParenetModel> model = makeParenetModel(netConfig, 0);
  const auto check = [&](const torch::OrderedDict<std::string, torch::Tensor>& to,
                         const torch::OrderedDict<std::string, torch::Tensor>& from, const char* what) {
    const auto shape = [](const torch::Tensor& t) { return c10::str(t.sizes()); };
    if (to.size() != from.size()) {
      throw InvalidInput(file.string() + ": trained as '" + own.name + "', whose network has " + std::to_string(from.size()) +
                         " " + what + "s; '" + netConfig.name + "' has " + std::to_string(to.size()));
    }
    for (const auto& item : from) {
      const torch::Tensor* t = to.find(item.key());
      if (t == nullptr || !t->sizes().equals(item.value().sizes())) {
        throw InvalidInput(file.string() + ": trained as '" + own.name + "', whose " + what + " " + item.key() + " " +
                           shape(item.value()) + " does not fit the '" + netConfig.name + "' network" +
                           (t == nullptr ? std::string(" (no such ") + what + ")" : " (" + shape(*t) + ")"));
      }
    }
  };
  check(model->net->named_parameters(true), loaded->net->named_parameters(true), "parameter");
  check(model->net->named_buffers(true), loaded->net->named_buffers(true), "buffer");
  copyParameters(*model, *loaded);
  message("starting the '" + netConfig.name + "' network (input voxel " + c10::str(netConfig.initVoxelSize) +
          " m) from the weights of " + file.filename().string() + ", trained as '" + own.name + "' (input voxel " +
          c10::str(own.initVoxelSize) + " m)");
  return model;
}

/// One pair's part of a training step: its losses and counts, and whether it backpropagated.
struct PairOutcome {
  double coarse = 0.0, fine = 0.0, rotation = 0.0, total = 0.0, coarseBackbone = 0.0;
  double coarsePrecision = 0.0, coarseBackbonePrecision = 0.0;
  long gtNodeCorrespondences = 0, patchPairs = 0, refPoints = 0, srcPoints = 0;
  double dataSeconds = 0.0, forwardSeconds = 0.0, backwardSeconds = 0.0;
  bool backpropagated = false;
  std::string message;  ///< a skipped pair's reason
};

/// Per cloud, with probability @p share, an origin for nested grids up to one superpoint cell
/// below its minimum corner on each axis (TrainerConfig::randomGrids); draws nothing at 0.
learned::GridOrigins randomGridOrigins(const train::TrainingSample& sample, const ParenetConfig& c, double share,
                                       std::mt19937_64& rng) {
  learned::GridOrigins origins;
  if (!(share > 0.0)) return origins;
  const auto cell = static_cast<float>(c.levelVoxel(3));
  std::uniform_real_distribution<float> below(0.0f, cell);
  std::bernoulli_distribution pick(share);
  const auto draw = [&](const std::vector<Eigen::Vector3f>& cloud) -> std::optional<Eigen::Vector3f> {
    if (!pick(rng) || cloud.empty()) return std::nullopt;
    const Eigen::Vector3f shift(below(rng), below(rng), below(rng));
    return Eigen::Vector3f(computeBounds(cloud).min - shift);
  };
  origins.ref = draw(sample.ref);
  origins.src = draw(sample.src);
  return origins;
}

/// One pair of a training step on @p model: draws a training pair and its augmentation with a
/// generator seeded by @p seed, runs forward and backward, and adds the loss scaled by @p share
/// to the model's gradients. Runs on a worker thread: touches nothing but the model, its
/// arguments and the (thread-safe) pair source.
PairOutcome trainOnePair(ParenetModel& model, PairSource& data, std::uint64_t seed, const ParenetConfig& netConfig,
                         const TrainerConfig& config, double share) {
  PairOutcome o;
  const auto tData = Clock::now();
  std::mt19937_64 rng(seed);
  std::optional<train::TrainingSample> drawn;
  for (int attempt = 0; attempt < 100 && !drawn; ++attempt) {
    const PairSource::Stored& stored = data.get(drawIndex(rng, data.size()));
    drawn = train::augmentSample(stored.sample, stored.masks, stored.overlap, config.augment, rng);
  }
  if (!drawn) throw InvalidInput("100 training samples in a row had overlap < 0.1 after cropping: check the pairs' ground truth");
  const train::TrainingSample& sample = *drawn;
  const learned::PyramidTensors pyramid =
      learned::buildPyramid(sample.ref, sample.src, netConfig, learned::KnnOrder::Fast,
                            randomGridOrigins(sample, netConfig, config.randomGrids, rng));
  o.dataSeconds = since(tData);
  const auto tForward = Clock::now();
  learned::TrainingLosses L =
      model.net->trainingLosses(pyramid, toTensor(sample.T_ref_src), rng, config.backboneCoarseWeight);
  o.forwardSeconds = since(tForward);
  o.total = L.total.item<double>();
  o.coarse = L.coarse.item<double>();
  o.fine = L.fine.item<double>();
  o.rotation = L.rotation.item<double>();
  o.coarseBackbone = L.coarseBackbone.item<double>();
  o.coarseBackbonePrecision = L.coarseBackbonePrecision;
  o.gtNodeCorrespondences = L.numGtNodeCorrespondences;
  o.patchPairs = L.numPatchPairs;
  o.coarsePrecision = L.coarsePrecision;
  o.refPoints = static_cast<long>(sample.ref.size());
  o.srcPoints = static_cast<long>(sample.src.size());
  const auto tBackward = Clock::now();
  if (!std::isfinite(o.total)) {
    o.message = "non-finite loss, pair skipped";
  } else if (L.total.requires_grad()) {
    (L.total * share).backward();  // share 1 scales exactly: one pair is the plain loss
    o.backpropagated = true;
  }
  o.backwardSeconds = since(tBackward);
  return o;
}

}  // namespace

TrainingSummary trainParenet(const TrainerConfig& config, const TrainerCallbacks& cb) {
  const auto say = [&cb](const std::string& m) {
    if (cb.onMessage) cb.onMessage(m);
  };
  if (config.outDir.empty()) throw InvalidInput("training needs an output folder (--out)");
  if (config.iterations <= 0) throw InvalidInput("iterations must be positive");
  if (const auto problems = train::validate(config.augment); !problems.empty()) throw InvalidInput(problems.front());
  const ParenetConfig netConfig = parenetConfigByName(config.configName);
  const int threads = configureTorchThreads(config.numThreads);
  fs::create_directories(config.outDir);

  if (!(config.minOverlap >= 0.0 && config.minOverlap < 1.0)) throw InvalidInput("min overlap must be in [0, 1)");
  if (config.accumulate < 1) throw InvalidInput("pairs per step (accumulate) must be >= 1");
  if (!(config.backboneCoarseWeight >= 0.0 && std::isfinite(config.backboneCoarseWeight))) {
    throw InvalidInput("backbone coarse loss weight must be >= 0");
  }
  if (!(config.emaDecay >= 0.0 && config.emaDecay < 1.0)) throw InvalidInput("weight average decay (ema) must be in [0, 1)");
  if (!(config.randomGrids >= 0.0 && config.randomGrids <= 1.0)) throw InvalidInput("random grid share must be in [0, 1]");
  PairSource data(readTrainingPairs(config.data, config.minOverlap), netConfig.initVoxelSize, config.augment.overlapRadius);
  const auto readHeldOut = [&config](const fs::path& file) {
    std::vector<io::PairEntry> pairs;
    if (file.empty()) return pairs;
    pairs = io::readPairsFile(file);
    if (config.validationLimit > 0 && pairs.size() > config.validationLimit) pairs.resize(config.validationLimit);
    return pairs;
  };
  const std::vector<io::PairEntry> validation = readHeldOut(config.validation), monitor = readHeldOut(config.monitor);
  // An epoch is one pass over the training pairs; an iteration takes config.accumulate of them.
  const long perEpoch = config.iterationsPerEpoch > 0
                            ? config.iterationsPerEpoch
                            : std::max<long>(1, (static_cast<long>(data.size()) + config.accumulate - 1) / config.accumulate);

  std::shared_ptr<ParenetModel> model = config.initWeights.empty() ? makeParenetModel(netConfig, config.seed)
                                                                    : initialModel(config.initWeights, netConfig, say);
  torch::optim::Adam optimizer(model->net->parameters(),
                               torch::optim::AdamOptions(config.learningRate).weight_decay(config.weightDecay));
  std::mt19937_64 rng(config.seed);
  RunState state;
  state.config = config.configName;
  TrainingSummary summary;
  if (RunState saved; readState(config.outDir, saved)) {
    if (saved.config != config.configName) {
      throw InvalidInput((config.outDir / "checkpoint.state").string() + ": run was trained with config '" + saved.config + "'");
    }
    const auto loaded = loadParenetModel(modelFile(config.outDir, saved.iteration));
    copyParameters(*model, *loaded);
    torch::serialize::InputArchive archive;
    try {
      archive.load_from(optimFile(config.outDir, saved.iteration).string());
      optimizer.load(archive);
    } catch (const c10::Error& e) {
      throw IoError(optimFile(config.outDir, saved.iteration), "corrupt optimizer state");
    }
    std::istringstream(saved.rng) >> rng;
    state = saved;
    truncateCsv(config.outDir / "log.csv", state.iteration);
    truncateCsv(config.outDir / "validation.csv", state.iteration);
    truncateCsv(config.outDir / "monitor.csv", state.iteration);
    say("resumed from iteration " + std::to_string(state.iteration) + " in " + config.outDir.string());
  }
  summary.firstIteration = state.iteration + 1;
  // The weight average: from the checkpoint when it has one, else from the weights we start with.
  std::shared_ptr<ParenetModel> average;
  if (config.emaDecay > 0.0) {
    average = makeParenetModel(netConfig, config.seed);
    const fs::path saved = emaFile(config.outDir, state.iteration);
    if (state.iteration > 0 && fs::exists(saved)) {
      copyParameters(*average, *loadParenetModel(saved));
    } else {
      copyParameters(*average, *model);
      if (state.iteration > 0) say("weight average (ema) starts from the weights of iteration " + std::to_string(state.iteration));
    }
  }
  // The weights validation measures (and best.pt keeps): the average when there is one.
  const std::shared_ptr<ParenetModel>& validated = average ? average : model;

  const auto checkpoint = [&](long it) {
    const long previous = state.iteration;
    saveParenetModel(*model, modelFile(config.outDir, it));
    torch::serialize::OutputArchive archive;
    optimizer.save(archive);
    const fs::path optim = optimFile(config.outDir, it), tmp = optim.string() + ".tmp";
    archive.save_to(tmp.string());
    fs::rename(tmp, optim);
    if (average) saveParenetModel(*average, emaFile(config.outDir, it));
    std::ostringstream r;
    r << rng;
    state.rng = r.str();
    state.iteration = it;
    writeState(config.outDir, state);
    if (previous > 0 && previous != it) {
      std::error_code ec;
      fs::remove(modelFile(config.outDir, previous), ec);
      fs::remove(optimFile(config.outDir, previous), ec);
      fs::remove(emaFile(config.outDir, previous), ec);
    }
    say("checkpoint at iteration " + std::to_string(it));
  };

  std::map<fs::path, std::shared_ptr<const PointCloud>> heldOutClouds;  // read once, kept for the run
  const auto evaluate = [&](const std::vector<io::PairEntry>& pairs, long it, bool isMonitor) {
    // One run per pair, the reference's grids: validation measures the network itself (and
    // stays comparable across the run); the grid consensus is an inference-time choice.
    ParenetEngineConfig ec;
    ec.gridPlacements = 1;
    const ParenetEngine engine(validated, ec);
    const eval::MetricsConfig mc;
    std::vector<eval::PairMetrics> rows;
    for (const auto& pair : pairs) {
      for (const auto& f : {pair.source, pair.target}) {
        if (!heldOutClouds.count(f)) heldOutClouds[f] = std::make_shared<PointCloud>(io::readCloud(f));
      }
      const auto& src = heldOutClouds[pair.source];
      const RegistrationResult r = engine.run({src, heldOutClouds[pair.target], Eigen::Isometry3d::Identity()});
      rows.push_back(eval::evaluateResult(r, pair.T_target_source, mc, nullptr, &src->points));
      rows.back().name = pair.name();
    }
    model->net->train();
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
    if (!isMonitor && (v.tr > state.bestTr || (v.tr == state.bestTr && v.medianRe < state.bestRe))) {
      v.best = true;
      state.bestTr = v.tr;
      state.bestRe = v.medianRe;
      saveParenetModel(*validated, config.outDir / "best.pt");
    }
    appendLine(config.outDir / (isMonitor ? "monitor.csv" : "validation.csv"), kValidationHeader, csvValidation(v));
    summary.validations.push_back(v);
    if (cb.onValidation) cb.onValidation(v);
  };
  const auto validate = [&](long it) {
    if (!validation.empty()) evaluate(validation, it, false);
    if (!monitor.empty()) evaluate(monitor, it, true);
  };

  // Pairs of one step run in parallel, one torch thread each: that trains more pairs per second
  // than one pair on every thread, whose intra-op parallelism is poor at these sizes. Worker 0 uses the model itself, the others
  // replicas that get its parameters and buffers before every step.
  const int workers = std::max(1, std::min(config.accumulate, threads));
  std::vector<std::shared_ptr<ParenetModel>> replicas;
  for (int w = 1; w < workers; ++w) {
    replicas.push_back(makeParenetModel(netConfig, config.seed));
    replicas.back()->net->train();
  }
  const auto modelOf = [&](int w) -> ParenetModel& { return w == 0 ? *model : *replicas[static_cast<std::size_t>(w - 1)]; };

  std::deque<double> recent;
  model->net->train();
  long it = state.iteration;
  while (it < config.iterations) {
    ++it;
    const auto t0 = Clock::now();
    const double lr = config.learningRate * std::pow(config.lrDecay, static_cast<double>((it - 1) / perEpoch));
    for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    TrainerIteration row;
    row.iteration = it;
    row.total = config.iterations;
    row.learningRate = lr;
    optimizer.zero_grad();
    // One step = config.accumulate pairs (1 = the spec's batch of one): each pair's loss, divided
    // by that count, is backpropagated; the gradients are summed and the row holds the means.
    // Each pair draws its sample with its own seed, drawn here in pair order, so a run depends
    // on its seed only; on the thread count too only with one pair per step, which then gets
    // every thread.
    const int pairsPerStep = config.accumulate;  // >= 1, checked above
    const double share = 1.0 / static_cast<double>(pairsPerStep);
    std::vector<std::uint64_t> seeds;
    for (int k = 0; k < pairsPerStep; ++k) seeds.push_back(rng());
    std::vector<PairOutcome> outcomes(static_cast<std::size_t>(pairsPerStep));
    // The workers take the step's pairs in turn as they become free (pairs differ in size by 2x
    // and more, so a fixed split leaves one core idle). What a pair leaves behind does not depend
    // on the worker or on the order: each pair starts from the step's BatchNorm statistics, and
    // its gradients and statistics are kept apart and combined in pair order afterwards.
    std::vector<PairTrace> traces(static_cast<std::size_t>(pairsPerStep));
    const std::vector<torch::Tensor> stepBuffers = cloneAll(model->net->buffers(true));
    std::atomic<int> nextPair{0};
    const auto work = [&](int w) {
      ParenetModel& m = modelOf(w);
      for (int k = nextPair++; k < pairsPerStep; k = nextPair++) {
        const auto at = static_cast<std::size_t>(k);
        assignAll(m.net->buffers(true), stepBuffers);
        outcomes[at] = trainOnePair(m, data, seeds[at], netConfig, config, share);
        traces[at] = takeTrace(m);
      }
    };
    for (auto& r : replicas) copyParameters(*r, *model);
    if (workers == 1) {
      work(0);
    } else {
      torch::set_num_threads(1);
      std::vector<std::exception_ptr> errors(static_cast<std::size_t>(workers));
      std::vector<std::thread> pool;
      for (int w = 0; w < workers; ++w) {
        pool.emplace_back([&, w] {
          try {
            torch::set_num_threads(1);  // OpenMP's thread count is per calling thread
            work(w);
          } catch (...) {
            errors[static_cast<std::size_t>(w)] = std::current_exception();
          }
        });
      }
      for (auto& t : pool) t.join();
      configureTorchThreads(threads);  // validation and inference use all threads
      for (const auto& e : errors) {
        if (e) std::rethrow_exception(e);
      }
    }
    combineTraces(*model, traces);
    bool anyGradient = false;
    for (const PairOutcome& o : outcomes) {  // in pair order
      if (!o.message.empty()) say("iteration " + std::to_string(it) + ": " + o.message);
      anyGradient = anyGradient || o.backpropagated;
      row.coarse += share * o.coarse;
      row.fine += share * o.fine;
      row.rotation += share * o.rotation;
      row.loss += share * o.total;
      row.coarseBackbone += share * o.coarseBackbone;
      row.coarseBackbonePrecision += share * o.coarseBackbonePrecision;
      row.gtNodeCorrespondences += o.gtNodeCorrespondences;
      row.patchPairs += o.patchPairs;
      row.coarsePrecision += share * o.coarsePrecision;
      row.refPoints += o.refPoints;
      row.srcPoints += o.srcPoints;
      // Per worker: with parallel pairs the parts add up to the step's wall time.
      row.dataSeconds += o.dataSeconds / workers;
      row.forwardSeconds += o.forwardSeconds / workers;
      row.backwardSeconds += o.backwardSeconds / workers;
    }
    const auto tStep = Clock::now();
    if (anyGradient) optimizer.step();
    if (average) updateAverage(*average, *model, config.emaDecay);
    row.backwardSeconds += since(tStep);
    row.seconds = since(t0);
    recent.push_back(row.seconds);
    if (recent.size() > 20) recent.pop_front();
    double mean = 0.0;
    for (double s : recent) mean += s;
    row.etaSeconds = mean / static_cast<double>(recent.size()) * static_cast<double>(config.iterations - it);
    appendLine(config.outDir / "log.csv", kIterationHeader, csvIteration(row));
    const bool keepGoing = !cb.onIteration || cb.onIteration(row);
    const bool last = it == config.iterations || !keepGoing;
    // Validation first: it may update the best TR, which the checkpoint state records.
    if ((config.validateEvery > 0 && it % config.validateEvery == 0) || last) validate(it);  // no-op without held-out sets
    if (it % config.checkpointEvery == 0 || last) checkpoint(it);
    if (!keepGoing) {
      summary.stopped = true;
      break;
    }
  }
  saveParenetModel(*model, config.outDir / "last.pt");
  if (average) saveParenetModel(*average, config.outDir / "ema.pt");
  summary.lastIteration = it;
  return summary;
}

}  // namespace pare
