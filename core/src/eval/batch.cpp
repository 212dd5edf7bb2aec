#include <pare/error.hpp>
#include <pare/eval/batch.hpp>
#include <pare/eval/pair_list.hpp>
#include <pare/geometry/transform.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/train/augmentation.hpp>

#include <random>

namespace pare::eval {

namespace {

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

}  // namespace

PairSet readPairSet(const std::filesystem::path& path, const std::filesystem::path& fragmentsRoot) {
  const PairList list = readPairList(path, fragmentsRoot);
  PairSet set;
  set.pairs = list.pairs;
  set.names = io::pairNames(set.pairs);
  set.missing = list.missing;
  for (const auto& scene : list.scenes) {
    for (const auto& [key, m] : scene.gtInfo) set.info[{scene.name, key}] = m;
  }
  return set;
}

Eigen::Matrix3d benchmarkRotation(std::uint64_t seed, std::size_t index) {
  std::mt19937_64 rng(seed + index);
  return train::rotatedBenchmarkRotation(rng);
}

std::shared_ptr<const PointCloud> CloudCache::get(const std::filesystem::path& file) {
  auto it = clouds_.find(file);
  if (it == clouds_.end()) {
    it = clouds_.emplace(file, std::make_shared<PointCloud>(io::readCloud(file, &notes_))).first;
  }
  return it->second;
}

std::vector<std::string> CloudCache::takeNotes() {
  std::vector<std::string> notes;
  notes.swap(notes_);
  return notes;
}

PairRun runSetPair(const Engine& engine, const PairSet& set, std::size_t index, CloudCache& clouds,
                   const MetricsConfig& config, const ProgressFn& progress,
                   const std::optional<Eigen::Matrix3d>& rotation, const PairRunHooks& hooks) {
  const io::PairEntry& pair = set.pairs.at(index);
  PairRun out;
  PairMetrics& m = out.metrics;
  try {
    const auto src = clouds.get(pair.source);
    const auto tgt = clouds.get(pair.target);
    if (hooks.check) hooks.check(engine, *src, *tgt);
    // The engine works on the stored points (PointCloud::origin); the ground truth is between the
    // files' coordinates.
    const Eigen::Isometry3d start =
        toLocalFrame(Eigen::Isometry3d::Identity(), src->origin, tgt->origin);
    const RegistrationInput input{rotation ? rotatedCloud(*src, *rotation) : src, tgt, start};
    RegistrationResult r =
        hooks.run ? hooks.run(engine, input, pair, progress) : engine.run(input, progress);
    if (rotation) unrotateResult(r, *rotation);
    if (!pair.hasGroundTruth) {
      m = describeResult(r);
    } else {
      const auto info = set.info.find({pair.scene, {pair.targetId, pair.sourceId}});
      m = evaluateResult(r, toLocalFrame(pair.T_target_source, src->origin, tgt->origin), config,
                         info == set.info.end() ? nullptr : &info->second, &src->points);
    }
    out.result = std::move(r);
  } catch (const Error& e) {
    m.ran = false;
    m.status = e.what();
  }
  m.name = set.names.at(index);
  m.scene = pair.scene;
  m.countsForRecall = pair.sourceId < 0 || pair.targetId < 0 || pair.sourceId > pair.targetId + 1;
  return out;
}

}  // namespace pare::eval
