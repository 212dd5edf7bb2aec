// The trainer's pairs: reading and caching the training set, and one pair's forward and backward.
#include "trainer_pairs.hpp"

#include <pare/error.hpp>
#include <pare/geometry/voxel_grid.hpp>
#include <pare/io/cloud_io.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "preprocessing.hpp"

namespace pare::trainer_detail {

namespace fs = std::filesystem;

namespace {

/// Unbiased index in [0, n) from the run's generator (portable: no std distribution).
std::size_t drawIndex(std::mt19937_64& rng, std::size_t n) {
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t x;
  do x = rng();
  while (x >= limit);
  return static_cast<std::size_t>(x % n);
}

torch::Tensor toTensor(const Eigen::Isometry3d& T) {
  torch::Tensor t = torch::empty({4, 4}, torch::kFloat32);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) t[r][c] = static_cast<float>(T.matrix()(r, c));
  return t;
}

/// Per cloud, with probability @p share, an origin for nested grids up to one superpoint cell
/// below its minimum corner on each axis (TrainerConfig::randomGrids); draws nothing at 0.
learned::GridOrigins randomGridOrigins(const train::TrainingSample& sample, const ParenetConfig& c,
                                       double share, std::mt19937_64& rng) {
  learned::GridOrigins origins;
  if (!(share > 0.0)) return origins;
  const auto cell = static_cast<float>(c.levelVoxel(3));
  std::uniform_real_distribution<float> below(0.0f, cell);
  std::bernoulli_distribution pick(share);
  const auto draw =
      [&](const std::vector<Eigen::Vector3f>& cloud) -> std::optional<Eigen::Vector3f> {
    if (!pick(rng) || cloud.empty()) return std::nullopt;
    const Eigen::Vector3f shift(below(rng), below(rng), below(rng));
    return Eigen::Vector3f(computeBounds(cloud).min - shift);
  };
  origins.ref = draw(sample.ref);
  origins.src = draw(sample.src);
  return origins;
}

}  // namespace

std::vector<io::PairEntry> readTrainingPairs(const std::vector<fs::path>& data, double minOverlap) {
  std::vector<io::PairEntry> all;
  std::size_t dropped = 0;
  for (const fs::path& d : data) {
    const fs::path file = fs::is_directory(d) ? d / "pairs.txt" : d;
    auto pairs = io::readPairsFile(file);
    for (auto& p : pairs) {
      if (!p.hasGroundTruth)
        throw InvalidInput(file.string() + ": line " + std::to_string(p.line) +
                           ": training pair without ground truth");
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

PairSource::PairSource(std::vector<io::PairEntry> entries, double voxel, double overlapRadius)
    : entries_(std::move(entries)),
      voxel_(voxel),
      radius_(overlapRadius),
      cache_(entries_.size()),
      loaded_(std::make_unique<std::once_flag[]>(entries_.size())) {}

const PairSource::Stored& PairSource::get(std::size_t i) {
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

std::vector<Eigen::Vector3f> PairSource::load(const fs::path& file) const {
  const PointCloud cloud = io::readCloud(file);
  if (cloud.empty()) throw InvalidInput(file.string() + ": empty cloud");
  auto v = gridSubsample(cloud.points, static_cast<float>(voxel_));
  return v.size() >= cloud.size() * 95 / 100 ? cloud.points : v;
}

std::uintmax_t PairSource::expectedCost(std::uint64_t seed) const {
  std::mt19937_64 rng(seed);  // the first draw of trainOnePair()
  const io::PairEntry& e = entries_[drawIndex(rng, entries_.size())];
  std::error_code error;
  std::uintmax_t bytes = 0;
  for (const fs::path& f : {e.source, e.target}) {
    const std::uintmax_t size = fs::file_size(f, error);
    if (!error) bytes += size;
  }
  return bytes;
}

PairOutcome trainOnePair(ParenetModel& model, PairSource& data, std::uint64_t seed,
                         const ParenetConfig& netConfig, const TrainerConfig& config,
                         double share) {
  PairOutcome o;
  const auto tData = Clock::now();
  std::mt19937_64 rng(seed);
  std::optional<train::TrainingSample> drawn;
  for (int attempt = 0; attempt < 100 && !drawn; ++attempt) {
    const PairSource::Stored& stored = data.get(drawIndex(rng, data.size()));
    drawn = train::augmentSample(stored.sample, stored.masks, stored.overlap, config.augment, rng);
  }
  if (!drawn)
    throw InvalidInput(
        "100 training samples in a row had overlap < 0.1 after cropping: check the pairs' ground "
        "truth");
  const train::TrainingSample& sample = *drawn;
  const learned::PyramidTensors pyramid =
      learned::buildPyramid(sample.ref, sample.src, netConfig, learned::KnnOrder::Fast,
                            randomGridOrigins(sample, netConfig, config.randomGrids, rng));
  o.dataSeconds = since(tData);
  const auto tForward = Clock::now();
  learned::TrainingLosses L = model.net->trainingLosses(pyramid, toTensor(sample.T_ref_src), rng,
                                                        config.backboneCoarseWeight);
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

}  // namespace pare::trainer_detail
