#include "batch_report.hpp"

#include <pare/error.hpp>
#include <pare/eval/batch.hpp>
#include <pare/eval/batch_cache.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/learned/memory_budget.hpp>
#include <pare/widgets/engine_settings.hpp>

#include <QDir>
#include <QFileInfo>
#include <QString>

#include <cmath>
#include <cstdio>
#include <exception>
#include <ostream>
#include <string>
#include <vector>

namespace pare::app {

namespace {

struct Row {
  std::string source;
  std::string target;
  eval::PairMetrics metrics;
};

/// "%.6f", or "" when there is no value (as pare eval's CSV writes "-").
std::string optional(const std::optional<double>& v) {
  if (!v) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6f", *v);
  return buffer;
}

/// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string html(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

void writeCsv(const std::filesystem::path& file, const std::vector<Row>& rows,
              const std::string& engine) {
  io::writeFileAtomically(file, [&](std::ostream& o) {
    o << "src,tgt,engine,re_deg,te_m,rmse_m,ir,inliers,confidence,seconds,registered,status\n";
    for (const Row& r : rows) {
      const eval::PairMetrics& m = r.metrics;
      o << field(r.source) << ',' << field(r.target) << ',' << engine << ',';
      if (m.ran && m.hasGroundTruth) {
        o << m.re << ',' << m.te << ',';
      } else {
        o << ",,";
      }
      o << optional(m.rmse) << ',' << optional(m.ir) << ',' << m.numInliers << ',' << m.confidence
        << ',' << m.seconds << ',' << (m.ran && m.hasGroundTruth ? (m.transformOk ? "1" : "0") : "")
        << ',' << field(m.status) << '\n';
    }
  });
}

std::string percent(double fraction) {
  if (!std::isfinite(fraction)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f %%", 100.0 * fraction);
  return buffer;
}

void writeHtml(const std::filesystem::path& file, const std::vector<Row>& rows,
               const std::string& engine, const QString& set, const eval::MetricsConfig& mc) {
  std::vector<eval::PairMetrics> metrics;
  for (const Row& r : rows) metrics.push_back(r.metrics);
  const eval::MetricsSummary s = eval::summarize(metrics, mc);
  io::writeFileAtomically(file, [&](std::ostream& o) {
    o << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>PARE Workbench report</title>"
         "<style>body{font-family:sans-serif}td,th{padding:2px 8px;text-align:right}"
         "td:first-child{text-align:left}.fail{background:#fdd}</style></head><body>\n";
    o << "<h1>" << html(QFileInfo(set).fileName().toStdString()) << ": engine " << html(engine)
      << "</h1>\n<ul>\n";
    o << "<li>pairs: " << s.numPairs << " with ground truth";
    if (s.numWithoutGroundTruth > 0) o << ", " << s.numWithoutGroundTruth << " without";
    o << "</li>\n<li>TR (RE &lt; " << mc.reThresholdDeg << "&deg;, TE &lt; " << mc.teThreshold
      << " m): " << s.numTransformOk << "/" << s.numPairs << " = " << percent(s.trPair)
      << "</li>\n";
    if (s.hasRmse)
      o << "<li>RR (RMSE &lt; " << mc.rmseThreshold << " m): " << s.numRmseOk << "/"
        << s.numRecallPairs << " = " << percent(s.rrPair) << "</li>\n";
    if (s.hasIr)
      o << "<li>IR: " << percent(s.irPair) << ", FMR: " << percent(s.fmrPair) << "</li>\n";
    o << "<li>median RE " << s.medianRe << "&deg;, median TE " << s.medianTe << " m, median time "
      << s.medianSeconds << " s</li>\n";
    for (const char* level : {"high", "medium", "low", "unknown"}) {
      int n = 0;
      int ok = 0;
      for (const auto& m : metrics) {
        if (m.ran && m.hasGroundTruth && m.confidence == level) {
          ++n;
          ok += m.transformOk ? 1 : 0;
        }
      }
      if (n > 0)
        o << "<li>confidence " << level << ": " << n << " pairs, " << ok << " registered</li>\n";
    }
    o << "</ul>\n<table>\n<tr><th>pair</th><th>RE [&deg;]</th><th>TE [m]</th><th>RMSE [m]</th>"
         "<th>IR</th><th>inliers</th><th>confidence</th><th>time "
         "[s]</th><th>registered</th></tr>\n";
    for (const Row& r : rows) {
      const eval::PairMetrics& m = r.metrics;
      const bool graded = m.ran && m.hasGroundTruth;
      o << "<tr" << (graded && !m.transformOk ? " class=\"fail\"" : "") << "><td>" << html(m.name)
        << "</td><td>" << (graded ? std::to_string(m.re) : "") << "</td><td>"
        << (graded ? std::to_string(m.te) : "") << "</td><td>" << optional(m.rmse) << "</td><td>"
        << optional(m.ir) << "</td><td>" << m.numInliers << "</td><td>" << html(m.confidence)
        << "</td><td>" << m.seconds << "</td><td>"
        << (!m.ran   ? "error: " + html(m.status)
            : graded ? (m.transformOk ? "yes" : "no")
                     : "")
        << "</td></tr>\n";
    }
    o << "</table>\n</body></html>\n";
  });
}

}  // namespace

int runBatchReport(const QString& set, const std::string& engineName,
                   const EngineSettings& settings, const QString& reportDir, bool rerun) {
  try {
    const std::string name = ui::engineName(engineName, settings);
    const auto engine = ui::makeEngine(name, settings);
    const eval::PairSet pairs = eval::readPairSet(set.toStdString());
    if (pairs.missing > 0)
      std::fprintf(stderr, "pare-workbench: %d pairs skipped: fragments not found\n",
                   pairs.missing);
    if (!QDir().mkpath(reportDir))
      throw IoError(reportDir.toStdString(), "cannot make the report folder");
    const std::filesystem::path dir = reportDir.toStdString();
    const eval::MetricsConfig mc;
    eval::CloudCache clouds;
    const eval::BatchCache cache(eval::BatchCache::folderFor(set.toStdString()), name, settings);
    bool storing = true;
    std::vector<Row> rows;
    eval::PairRunHooks hooks;
    hooks.check = &checkParenetMemory;  // a pair that would not fit is a row saying so
    for (std::size_t i = 0; i < pairs.pairs.size(); ++i) {
      std::optional<eval::PairRun> stored = rerun ? std::nullopt : cache.load(pairs, i);
      std::fprintf(stderr, "[%zu/%zu] %s%s\n", i + 1, pairs.pairs.size(), pairs.names[i].c_str(),
                   stored ? " (stored result)" : "");
      eval::PairRun run =
          stored ? std::move(*stored)
                 : eval::runSetPair(*engine, pairs, i, clouds, mc, {}, std::nullopt, hooks);
      if (!stored && storing && run.metrics.ran) {
        try {
          cache.store(pairs, i, run);
        } catch (const IoError& error) {
          // A read-only set: the report is still written, but a stopped run cannot resume.
          std::fprintf(stderr, "pare-workbench: note: results are not stored (%s)\n", error.what());
          storing = false;
        }
      }
      for (const std::string& note : clouds.takeNotes())
        std::fprintf(stderr, "pare-workbench: note: %s\n", note.c_str());
      if (!run.metrics.ran)
        std::fprintf(stderr, "pare-workbench: pair %zu (%s) did not run: %s\n", i + 1,
                     run.metrics.name.c_str(), run.metrics.status.c_str());
      rows.push_back(
          {pairs.pairs[i].source.string(), pairs.pairs[i].target.string(), std::move(run.metrics)});
    }
    writeCsv(dir / "report.csv", rows, name);
    writeHtml(dir / "report.html", rows, name, set, mc);
    std::printf("%s\n%s\n", (dir / "report.csv").c_str(), (dir / "report.html").c_str());
    return 0;
  } catch (const std::exception& error) {
    QString line = QString::fromUtf8(error.what());
    line.replace(QLatin1Char('\n'), QLatin1Char(' '));
    std::fprintf(stderr, "pare-workbench: %s\n", line.toLocal8Bit().constData());
    return 2;
  }
}

}  // namespace pare::app
