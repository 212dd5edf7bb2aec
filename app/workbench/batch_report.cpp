#include "batch_report.hpp"

#include <pare/error.hpp>
#include <pare/eval/batch.hpp>
#include <pare/eval/batch_cache.hpp>
#include <pare/eval/batch_results.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/learned/memory_budget.hpp>
#include <pare/widgets/batch_report.hpp>
#include <pare/widgets/engine_settings.hpp>

#include <QDir>
#include <QFileInfo>
#include <QString>

#include <cstdio>
#include <exception>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace pare::app {

int runBatchReport(const QString& set, const std::vector<std::string>& engineNames,
                   const EngineSettings& settings, const QString& reportDir, bool rerun) {
  try {
    eval::BatchResults results;
    std::vector<std::unique_ptr<Engine>> engines;
    std::vector<eval::BatchCache> caches;
    const std::filesystem::path dir = reportDir.toStdString();
    results.set = std::make_shared<const eval::PairSet>(eval::readPairSet(set.toStdString()));
    const eval::PairSet& pairs = *results.set;
    for (const std::string& requested : engineNames) {
      const std::string name = ui::engineName(requested, settings);
      engines.push_back(ui::makeEngine(name, settings));
      caches.emplace_back(eval::BatchCache::folderFor(set.toStdString()),
                          ui::batchSetupFingerprint(name, settings));
      results.addEngine(name);
    }
    if (pairs.missing > 0)
      std::fprintf(stderr, "pare-workbench: %d pairs skipped: fragments not found\n",
                   pairs.missing);
    if (!QDir().mkpath(reportDir))
      throw IoError(reportDir.toStdString(), "cannot make the report folder");
    const eval::MetricsConfig mc;
    eval::CloudCache clouds;
    bool storing = true;
    eval::PairRunHooks hooks;
    hooks.check = &checkParenetMemory;  // a pair that would not fit is a row saying so
    for (std::size_t i = 0; i < pairs.pairs.size(); ++i) {
      for (std::size_t e = 0; e < engines.size(); ++e) {
        std::optional<eval::PairRun> stored = rerun ? std::nullopt : caches[e].load(pairs, i);
        std::fprintf(stderr, "[%zu/%zu] %s%s%s\n", i + 1, pairs.pairs.size(),
                     pairs.names[i].c_str(),
                     engines.size() > 1 ? (" " + results.engines[e]).c_str() : "",
                     stored ? " (stored result)" : "");
        eval::PairRun run =
            stored ? std::move(*stored)
                   : eval::runSetPair(*engines[e], pairs, i, clouds, mc, {}, std::nullopt, hooks);
        if (!stored && storing && run.metrics.ran) {
          try {
            caches[e].store(pairs, i, run);
          } catch (const IoError& error) {
            // A read-only set: the report is still written, but a stopped run cannot resume.
            std::fprintf(stderr, "pare-workbench: note: results are not stored (%s)\n",
                         error.what());
            storing = false;
          }
        }
        for (const std::string& note : clouds.takeNotes())
          std::fprintf(stderr, "pare-workbench: note: %s\n", note.c_str());
        if (!run.metrics.ran)
          std::fprintf(stderr, "pare-workbench: pair %zu (%s) did not run: %s\n", i + 1,
                       run.metrics.name.c_str(), run.metrics.status.c_str());
        if (run.metrics.ran && run.result) results.poses[e][i] = run.result->T_target_source;
        results.metrics[e][i] = std::move(run.metrics);
      }
      clouds = eval::CloudCache{};  // results are kept, clouds are not: memory stays bounded
    }
    for (const std::filesystem::path& file :
         ui::writeBatchReport(results, dir, QFileInfo(set).fileName().toStdString()))
      std::printf("%s\n", file.c_str());
    return 0;
  } catch (const std::exception& error) {
    QString line = QString::fromUtf8(error.what());
    line.replace(QLatin1Char('\n'), QLatin1Char(' '));
    std::fprintf(stderr, "pare-workbench: %s\n", line.toLocal8Bit().constData());
    return 2;
  }
}

}  // namespace pare::app
