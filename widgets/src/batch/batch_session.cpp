#include <pare/error.hpp>
#include <pare/eval/batch_cache.hpp>
#include <pare/widgets/batch_session.hpp>
#include <pare/widgets/engine_settings.hpp>

#include <QMetaObject>

#include <chrono>
#include <stdexcept>

namespace pare::ui {

namespace {

const std::optional<eval::PairMetrics> kNone;

eval::BatchCache cacheOf(const QString& path, const std::string& engine,
                         const EngineSettings& settings) {
  return eval::BatchCache(eval::BatchCache::folderFor(path.toStdString()),
                          engineName(engine, settings), settings);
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

void BatchSession::loadStored() {
  metrics_.assign(set_->pairs.size(), std::nullopt);
  const eval::BatchCache cache = cacheOf(path_, engine_, settings_);
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    try {
      if (auto stored = cache.load(*set_, i)) metrics_[i] = std::move(stored->metrics);
    } catch (const IoError&) {
      // A damaged stored file: the pair shows no result and runs again.
    }
  }
}

std::size_t BatchSession::size() const noexcept { return set_ ? set_->pairs.size() : 0; }

const eval::PairSet& BatchSession::set() const {
  if (!set_) throw std::logic_error("BatchSession::set(): no set open");
  return *set_;
}

const std::optional<eval::PairMetrics>& BatchSession::metrics(std::size_t index) const {
  return index < metrics_.size() ? metrics_[index] : kNone;
}

std::optional<RegistrationResult> BatchSession::storedResult(std::size_t index) const {
  if (!set_ || index >= set_->pairs.size()) return std::nullopt;
  auto stored = cacheOf(path_, engine_, settings_).load(*set_, index);
  return stored ? std::move(stored->result) : std::nullopt;
}

std::string BatchSession::label(std::size_t index) const {
  if (!set_ || index >= set_->pairs.size()) return {};
  const auto& labels = set_->pairs[index].labels;
  return labels.empty() ? std::string() : labels.front();
}

eval::MetricsSummary BatchSession::summary() const {
  std::vector<eval::PairMetrics> rows;
  for (const auto& m : metrics_) {
    if (m) rows.push_back(*m);
  }
  return eval::summarize(rows, eval::MetricsConfig{});
}

bool BatchSession::run() {
  if (!set_ || isRunning()) return false;
  cancel_ = false;
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < metrics_.size(); ++i) {
    if (!metrics_[i]) todo.push_back(i);
  }
  const int total = static_cast<int>(metrics_.size());
  const int alreadyDone = total - static_cast<int>(todo.size());
  std::shared_ptr<const Engine> engine = makeEngine(engineName(engine_, settings_), settings_);
  worker_ = std::thread([this, engine, todo, total, alreadyDone, set = set_,
                         cache = cacheOf(path_, engine_, settings_)] {
    eval::CloudCache clouds;  // on this thread; freed when the run ends
    const auto start = std::chrono::steady_clock::now();
    int done = 0;
    const ProgressFn progress = [this](float, const std::string&) { return !cancel_.load(); };
    for (const std::size_t i : todo) {
      if (cancel_) break;
      eval::PairRun run =
          eval::runSetPair(*engine, *set, i, clouds, eval::MetricsConfig{}, progress);
      if (cancel_ && run.result && run.result->status == RegistrationStatus::Cancelled) break;
      if (run.metrics.ran) {
        try {
          cache.store(*set, i, run);
        } catch (const IoError&) {
          // A read-only set: the result stays in this session only.
        }
      }
      ++done;
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = elapsed / done * static_cast<double>(todo.size() - done);
      QMetaObject::invokeMethod(
          this,
          [this, i, metrics = run.metrics, doneNow = alreadyDone + done, total, eta, set] {
            if (set != set_) return;  // another set was opened meanwhile
            metrics_[i] = metrics;
            Q_EMIT pairDone(static_cast<int>(i));
            Q_EMIT progressed(doneNow, total, eta);
          },
          Qt::QueuedConnection);
      // Clouds of finished pairs are not kept: memory stays bounded on long sets.
      clouds = eval::CloudCache{};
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

}  // namespace pare::ui
