#include <pare/error.hpp>
#include <pare/eval/batch_cache.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/learned/memory_budget.hpp>
#include <pare/widgets/batch_session.hpp>
#include <pare/widgets/engine_settings.hpp>
#include <pare/widgets/exports.hpp>

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMetaObject>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace pare::ui {

namespace {

const std::optional<eval::PairMetrics> kNone;

/// A pair PARE-Net could not run within the memory is refused before it starts: a row that says
/// so, not a process killed halfway through a set.
eval::PairRunHooks memoryChecked() {
  eval::PairRunHooks hooks;
  hooks.check = &checkParenetMemory;
  return hooks;
}

eval::BatchCache cacheOf(const QString& path, const std::string& engine,
                         const EngineSettings& settings) {
  return eval::BatchCache(eval::BatchCache::folderFor(path.toStdString()),
                          batchSetupFingerprint(engine, settings));
}

}  // namespace

BatchSession::BatchSession(QObject* parent) : QObject(parent) {}

BatchSession::~BatchSession() {
  cancel_ = true;
  join();
}

void BatchSession::join() {
  if (worker_.joinable()) worker_.join();
}

void BatchSession::open(const QString& path, const std::string& engine,
                        const EngineSettings& settings) {
  auto set = std::make_shared<const eval::PairSet>(eval::readPairSet(path.toStdString()));
  cancel_ = true;
  join();
  path_ = path;
  set_ = std::move(set);
  engine_ = engine;
  settings_ = settings;
  loadStored();
  loadCorrected();
  Q_EMIT opened();
}

void BatchSession::setEngine(const std::string& engine, const EngineSettings& settings) {
  if (engine == engine_ && settings == settings_) return;
  cancel_ = true;
  join();
  engine_ = engine;
  settings_ = settings;
  if (set_) {
    loadStored();
    Q_EMIT opened();
  }
}

void BatchSession::setSecondEngine(const std::string& engine) {
  if (engine == secondEngine_) return;
  cancel_ = true;
  join();
  secondEngine_ = engine;
  if (set_) {
    loadStored();
    Q_EMIT opened();
  }
}

void BatchSession::loadStored() {
  ++generation_;
  results_ = eval::BatchResults{};
  results_.set = set_;
  results_.addEngine(engineName(engine_, settings_));
  if (!secondEngine_.empty()) {
    const std::string second = engineName(secondEngine_, settings_);
    if (second != results_.engines.front()) results_.addEngine(second);
  }
  for (std::size_t e = 0; e < results_.engines.size(); ++e) {
    const eval::BatchCache cache = cacheOf(path_, results_.engines[e], settings_);
    for (std::size_t i = 0; i < set_->pairs.size(); ++i) {
      try {
        if (auto stored = cache.load(*set_, i)) {
          results_.metrics[e][i] = std::move(stored->metrics);
          if (stored->result) results_.poses[e][i] = stored->result->T_target_source;
        }
      } catch (const IoError&) {
        // A damaged stored file: the pair shows no result and runs again.
      }
    }
  }
}

std::size_t BatchSession::size() const noexcept { return set_ ? set_->pairs.size() : 0; }

const eval::PairSet& BatchSession::set() const {
  if (!set_) throw std::logic_error("BatchSession::set(): no set open");
  return *set_;
}

const std::optional<eval::PairMetrics>& BatchSession::metrics(std::size_t index,
                                                              std::size_t engine) const {
  if (engine >= results_.metrics.size() || index >= results_.metrics[engine].size()) return kNone;
  return results_.metrics[engine][index];
}

std::optional<RegistrationResult> BatchSession::storedResult(std::size_t index,
                                                             std::size_t engine) const {
  if (!set_ || index >= set_->pairs.size() || engine >= results_.engines.size())
    return std::nullopt;
  auto stored = cacheOf(path_, results_.engines[engine], settings_).load(*set_, index);
  return stored ? std::move(stored->result) : std::nullopt;
}

std::string BatchSession::label(std::size_t index) const { return results_.label(index); }

eval::MetricsSummary BatchSession::summary(std::size_t engine) const {
  std::vector<eval::PairMetrics> rows;
  if (engine < results_.metrics.size()) {
    for (const auto& m : results_.metrics[engine]) {
      if (m) rows.push_back(*m);
    }
  }
  return eval::summarize(rows, eval::MetricsConfig{});
}

bool BatchSession::run() {
  if (!set_ || isRunning()) return false;
  cancel_ = false;
  struct Job {
    std::size_t pair;
    std::size_t engine;
  };
  std::vector<Job> todo;
  std::size_t jobs = 0;
  for (std::size_t i = 0; i < set_->pairs.size(); ++i) {
    for (std::size_t e = 0; e < results_.engines.size(); ++e, ++jobs) {
      if (!results_.metrics[e][i]) todo.push_back({i, e});
    }
  }
  const int total = static_cast<int>(jobs);
  const int alreadyDone = total - static_cast<int>(todo.size());
  std::vector<std::shared_ptr<const Engine>> engines;
  std::vector<eval::BatchCache> caches;
  for (const std::string& name : results_.engines) {
    engines.push_back(makeEngine(name, settings_));
    caches.push_back(cacheOf(path_, name, settings_));
  }
  worker_ = std::thread(
      [this, engines, caches, todo, total, alreadyDone, set = set_, generation = generation_] {
        eval::CloudCache clouds;  // on this thread; freed when the run ends
        const auto start = std::chrono::steady_clock::now();
        int done = 0;
        const ProgressFn progress = [this](float, const std::string&) { return !cancel_.load(); };
        for (std::size_t j = 0; j < todo.size(); ++j) {
          if (cancel_) break;
          const auto [i, e] = todo[j];
          eval::PairRun run = eval::runSetPair(*engines[e], *set, i, clouds, eval::MetricsConfig{},
                                               progress, std::nullopt, memoryChecked());
          if (cancel_ && run.result && run.result->status == RegistrationStatus::Cancelled) break;
          if (run.metrics.ran) {
            try {
              caches[e].store(*set, i, run);
            } catch (const IoError&) {
              // A read-only set: the result stays in this session only.
            }
          }
          ++done;
          const double elapsed =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          const double eta = elapsed / done * static_cast<double>(todo.size() - done);
          std::optional<Eigen::Isometry3d> pose;
          if (run.metrics.ran && run.result) pose = run.result->T_target_source;
          QMetaObject::invokeMethod(
              this,
              [this, i = i, e = e, metrics = run.metrics, pose, doneNow = alreadyDone + done, total,
               eta, generation] {
                if (generation != generation_) return;  // another set or setup meanwhile
                results_.metrics[e][i] = metrics;
                results_.poses[e][i] = pose;
                Q_EMIT pairDone(static_cast<int>(i));
                Q_EMIT progressed(doneNow, total, eta);
              },
              Qt::QueuedConnection);
          // Clouds are kept only while the next job is on the same pair: memory stays bounded.
          if (j + 1 == todo.size() || todo[j + 1].pair != i) clouds = eval::CloudCache{};
        }
        const bool cancelled = cancel_.load();
        QMetaObject::invokeMethod(
            this,
            [this, cancelled] {
              join();
              Q_EMIT finished(cancelled);
            },
            Qt::QueuedConnection);
      });
  Q_EMIT progressed(alreadyDone, total, -1.0);
  return true;
}

void BatchSession::cancel() { cancel_ = true; }

std::filesystem::path BatchSession::correctedFile() const {
  return eval::BatchCache::folderFor(path_.toStdString()) / "corrected.json";
}

void BatchSession::loadCorrected() {
  corrected_.clear();
  QFile file(QString::fromStdString(correctedFile().string()));
  if (!file.open(QIODevice::ReadOnly)) return;
  const QJsonArray entries =
      QJsonDocument::fromJson(file.readAll()).object()[QStringLiteral("pairs")].toArray();
  for (const QJsonValue& value : entries) {
    const QJsonObject entry = value.toObject();
    const int index = entry[QStringLiteral("index")].toInt(-1);
    const QJsonArray m = entry[QStringLiteral("T_target_source")].toArray();
    if (index < 0 || static_cast<std::size_t>(index) >= set_->pairs.size() || m.size() != 16)
      continue;
    // Only for the same clouds at that place of the set.
    if (entry[QStringLiteral("source")].toString().toStdString() !=
        set_->pairs[index].source.string())
      continue;
    Eigen::Isometry3d T;
    for (int k = 0; k < 16; ++k) T.matrix()(k / 4, k % 4) = m[k].toDouble();
    corrected_[static_cast<std::size_t>(index)] = T;
  }
}

void BatchSession::storeCorrected() const {
  QJsonArray entries;
  for (const auto& [index, T] : corrected_) {
    QJsonArray m;
    for (int k = 0; k < 16; ++k) m.append(T.matrix()(k / 4, k % 4));
    entries.append(QJsonObject{
        {QStringLiteral("index"), static_cast<int>(index)},
        {QStringLiteral("source"), QString::fromStdString(set_->pairs[index].source.string())},
        {QStringLiteral("target"), QString::fromStdString(set_->pairs[index].target.string())},
        {QStringLiteral("T_target_source"), m}});
  }
  const QByteArray text = QJsonDocument(QJsonObject{{QStringLiteral("pairs"), entries}})
                              .toJson(QJsonDocument::Indented);
  std::error_code error;
  std::filesystem::create_directories(correctedFile().parent_path(), error);
  io::writeFileAtomically(correctedFile(),
                          [&text](std::ostream& out) { out.write(text.constData(), text.size()); });
}

void BatchSession::setCorrected(std::size_t index, const Eigen::Isometry3d& T_target_source) {
  if (!set_ || index >= set_->pairs.size()) return;
  corrected_[index] = T_target_source;
  storeCorrected();
  Q_EMIT correctedChanged(static_cast<int>(index));
}

void BatchSession::clearCorrected(std::size_t index) {
  if (corrected_.erase(index) == 0) return;
  storeCorrected();
  Q_EMIT correctedChanged(static_cast<int>(index));
}

std::optional<Eigen::Isometry3d> BatchSession::corrected(std::size_t index) const {
  const auto it = corrected_.find(index);
  return it != corrected_.end() ? std::optional(it->second) : std::nullopt;
}

std::vector<std::optional<Eigen::Isometry3d>> BatchSession::poses() const {
  std::vector<std::optional<Eigen::Isometry3d>> out(size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (auto T = corrected(i)) {
      out[i] = T;
    } else {
      out[i] = results_.poses.front()[i];
    }
  }
  return out;
}

void BatchSession::exportPoses(const std::filesystem::path& file, PoseFormat format) const {
  if (!set_) throw InvalidInput("no set is open");
  const auto all = poses();
  const auto any = std::any_of(all.begin(), all.end(), [](const auto& T) { return T.has_value(); });
  if (!any) throw InvalidInput("no pair of the set has a pose yet: run it first");
  std::ostringstream out;
  switch (format) {
    case PoseFormat::Log:
      for (std::size_t i = 0; i < all.size(); ++i) {
        if (!all[i]) continue;
        const io::PairEntry& p = set_->pairs[i];
        if (p.sourceId < 0 || p.targetId < 0)
          throw InvalidInput("a 3DMatch .log needs fragment ids, and pair " + set_->names[i] +
                             " has none: export a pairs file or CSV instead");
        out << formatLogEntry({p.targetId, p.sourceId, std::max(p.sourceId, p.targetId) + 1},
                              *all[i]);
      }
      break;
    case PoseFormat::PairsFile: {
      std::vector<io::PairEntry> entries;
      for (std::size_t i = 0; i < all.size(); ++i) {
        if (!all[i]) continue;
        io::PairEntry e = set_->pairs[i];
        e.T_target_source = *all[i];
        e.hasGroundTruth = true;
        entries.push_back(std::move(e));
      }
      io::writePairsFile(file, entries);
      return;
    }
    case PoseFormat::Csv:
      out << "pair,source,target,corrected";
      for (int k = 0; k < 16; ++k) out << ",t" << k / 4 << k % 4;
      out << '\n';
      for (std::size_t i = 0; i < all.size(); ++i) {
        out << set_->names[i] << ',' << set_->pairs[i].source.string() << ','
            << set_->pairs[i].target.string() << ',' << (corrected(i) ? 1 : 0);
        for (int k = 0; k < 16; ++k) {
          out << ',';
          if (all[i]) {
            char number[32];
            std::snprintf(number, sizeof number, "%.17g", all[i]->matrix()(k / 4, k % 4));
            out << number;
          }
        }
        out << '\n';
      }
      break;
  }
  const std::string text = out.str();
  io::writeFileAtomically(file, [&text](std::ostream& o) { o << text; });
}

}  // namespace pare::ui
