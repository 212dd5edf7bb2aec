#include <pare/error.hpp>
#include <pare/io/atomic_file.hpp>
#include <pare/io/csv.hpp>
#include <pare/widgets/batch_report.hpp>

#include <QBuffer>
#include <QByteArray>
#include <QFont>
#include <QImage>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <system_error>

namespace pare::ui {

namespace {

constexpr int kPlotWidth = 720;
constexpr int kPlotHeight = 440;

/// "%.6f", or "" when there is no value (as pare eval's CSV writes "-").
std::string optional(const std::optional<double>& v) {
  if (!v) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6f", *v);
  return buffer;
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
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string percent(double fraction) {
  if (!std::isfinite(fraction)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f %%", 100.0 * fraction);
  return buffer;
}

void writeCsv(const std::filesystem::path& file, const eval::BatchResults& r) {
  io::writeFileAtomically(file, [&](std::ostream& o) {
    o << "src,tgt,engine,re_deg,te_m,rmse_m,ir,inliers,confidence,seconds,registered,status\n";
    for (std::size_t i = 0; i < r.size(); ++i) {
      for (std::size_t e = 0; e < r.engines.size(); ++e) {
        const auto& stored = r.metrics[e][i];
        if (!stored) continue;  // not run (a cancelled run's report)
        const eval::PairMetrics& m = *stored;
        o << io::csvField(r.set->pairs[i].source.string()) << ','
          << io::csvField(r.set->pairs[i].target.string()) << ',' << r.engines[e] << ',';
        if (m.ran && m.hasGroundTruth) {
          o << m.re << ',' << m.te << ',';
        } else {
          o << ",,";
        }
        o << optional(m.rmse) << ',' << optional(m.ir) << ',' << m.numInliers << ',' << m.confidence
          << ',' << m.seconds << ','
          << (m.ran && m.hasGroundTruth ? (m.transformOk ? "1" : "0") : "") << ','
          << io::csvField(m.status) << '\n';
      }
    }
  });
}

/// Five round tick values over [low, high].
std::vector<double> ticks(double low, double high) {
  std::vector<double> out;
  const double span = high - low;
  if (!(span > 0.0)) return {low};
  const double raw = span / 5.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  }
  for (double v = std::ceil(low / step) * step; v <= high + 1e-9 * span; v += step)
    out.push_back(v);
  return out;
}

QByteArray plotPng(const eval::BatchPlotData& d) {
  QImage image(kPlotWidth, kPlotHeight, QImage::Format_RGB32);
  image.fill(Qt::white);
  QPainter p(&image);
  p.setRenderHint(QPainter::Antialiasing);
  QFont font = p.font();
  font.setPixelSize(13);
  p.setFont(font);
  const QRectF area(70.0, 40.0, kPlotWidth - 100.0, kPlotHeight - 100.0);
  p.drawText(QRectF(0, 8, kPlotWidth, 24), Qt::AlignCenter, QString::fromStdString(d.title));
  double xMax = d.xMax;
  if (!d.bars && !d.points) {
    for (const auto& s : d.series)
      for (const double x : s.x) xMax = std::max(xMax, x);
  }
  const double xSpan = std::max(xMax - d.xMin, 1e-12);
  const double ySpan = std::max(d.yMax - d.yMin, 1e-12);
  const auto at = [&](double x, double y) {
    return QPointF(
        area.left() + (x - d.xMin) / xSpan * area.width(),
        area.bottom() - (std::clamp(y, d.yMin, d.yMax) - d.yMin) / ySpan * area.height());
  };
  p.setPen(QColor(200, 200, 200));
  for (const double y : ticks(d.yMin, d.yMax)) {
    p.drawLine(at(d.xMin, y), at(xMax, y));
  }
  p.setPen(Qt::black);
  p.drawRect(area);
  for (const double y : ticks(d.yMin, d.yMax)) {
    p.drawText(QRectF(0, at(0, y).y() - 8, area.left() - 6, 16), Qt::AlignRight | Qt::AlignVCenter,
               QString::number(y, 'g', 3));
  }
  for (const double x : ticks(d.xMin, xMax)) {
    p.drawText(QRectF(at(x, 0).x() - 30, area.bottom() + 4, 60, 16), Qt::AlignCenter,
               QString::number(x, 'g', 3));
  }
  p.drawText(QRectF(area.left(), area.bottom() + 24, area.width(), 20), Qt::AlignCenter,
             QString::fromStdString(d.xTitle));
  p.save();
  p.translate(16, area.center().y());
  p.rotate(-90);
  p.drawText(QRectF(-area.height() / 2, -10, area.height(), 20), Qt::AlignCenter,
             QString::fromStdString(d.yTitle));
  p.restore();
  if (d.series.empty()) {
    p.drawText(area, Qt::AlignCenter, QString::fromStdString(d.empty));
  }
  // Bars of a bin sit side by side, one per series, within 80 % of the smallest bin spacing.
  double spacing = xSpan;
  for (const auto& s : d.series)
    for (std::size_t k = 1; k < s.x.size(); ++k) spacing = std::min(spacing, s.x[k] - s.x[k - 1]);
  if (d.bars) spacing = std::min(spacing, d.xMax <= 1.0 ? 0.1 : 1.0);
  const double barWidth =
      0.8 * spacing / static_cast<double>(std::max<std::size_t>(1, d.series.size()));
  for (std::size_t k = 0; k < d.series.size(); ++k) {
    const eval::PlotSeries& s = d.series[k];
    const QColor colour(s.rgb[0], s.rgb[1], s.rgb[2]);
    if (d.bars) {
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        const double left = s.x[i] - 0.4 * spacing + static_cast<double>(k) * barWidth;
        p.fillRect(QRectF(at(left, s.y[i]), at(left + barWidth, d.yMin)).normalized(), colour);
      }
    } else if (d.points) {
      p.setPen(Qt::NoPen);
      p.setBrush(colour);
      for (std::size_t i = 0; i < s.x.size(); ++i) p.drawEllipse(at(s.x[i], s.y[i]), 4.0, 4.0);
    } else {
      QPainterPath path;
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        // A step per pair: the fraction rises at each error.
        const QPointF point = at(s.x[i], s.y[i]);
        if (i == 0) {
          path.moveTo(at(s.x[i], d.yMin));
        } else {
          path.lineTo(at(s.x[i], s.y[i - 1]));
        }
        path.lineTo(point);
      }
      p.setPen(QPen(colour, 2.5));
      p.setBrush(Qt::NoBrush);
      p.drawPath(path);
    }
  }
  if (d.series.size() > 1) {
    p.setPen(QColor(160, 160, 160));
    p.setBrush(Qt::white);
    p.drawRect(QRectF(area.right() - 178, area.top() + 2, 172,
                      20.0 * static_cast<double>(d.series.size()) + 8));
    double y = area.top() + 8;
    for (const eval::PlotSeries& s : d.series) {
      p.fillRect(QRectF(area.right() - 170, y, 14, 14), QColor(s.rgb[0], s.rgb[1], s.rgb[2]));
      p.setPen(Qt::black);
      p.drawText(QRectF(area.right() - 150, y - 2, 145, 18), Qt::AlignLeft | Qt::AlignVCenter,
                 QString::fromStdString(s.name));
      y += 20;
    }
  }
  p.end();
  QByteArray png;
  QBuffer buffer(&png);
  buffer.open(QIODevice::WriteOnly);
  image.save(&buffer, "PNG");
  return png;
}

void writeHtml(const std::filesystem::path& file, const eval::BatchResults& r,
               const std::string& setName, const std::vector<std::string>& plots) {
  const eval::MetricsConfig mc;
  io::writeFileAtomically(file, [&](std::ostream& o) {
    o << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>PARE Workbench report</title>"
         "<style>body{font-family:sans-serif}td,th{padding:2px 8px;text-align:right}"
         "td:first-child{text-align:left}.fail{background:#fdd}</style></head><body>\n";
    o << "<h1>" << html(setName) << ": ";
    for (std::size_t e = 0; e < r.engines.size(); ++e)
      o << (e > 0 ? " and " : "engine ") << html(r.engines[e]);
    o << "</h1>\n";
    for (std::size_t e = 0; e < r.engines.size(); ++e) {
      std::vector<eval::PairMetrics> metrics;
      for (const auto& m : r.metrics[e])
        if (m) metrics.push_back(*m);
      const eval::MetricsSummary s = eval::summarize(metrics, mc);
      o << "<h2>" << html(r.engines[e]) << "</h2>\n<ul>\n";
      o << "<li>pairs: " << s.numPairs << " with ground truth";
      if (s.numWithoutGroundTruth > 0) o << ", " << s.numWithoutGroundTruth << " without";
      if (metrics.size() < r.size()) o << ", " << r.size() - metrics.size() << " not run";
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
      for (const eval::ConfidenceRow& row : eval::confidenceTable(r, e))
        o << "<li>confidence " << row.level << ": " << row.pairs << " pairs, " << row.registered
          << " registered</li>\n";
      o << "</ul>\n";
    }
    if (r.engines.size() > 1) {
      o << "<p>The engines disagree on " << eval::countDisagreements(r, mc) << " of " << r.size()
        << " pairs.</p>\n";
    }
    o << "<table>\n<tr><th>pair</th>";
    for (const std::string& engine : r.engines) {
      const std::string e = r.engines.size() > 1 ? html(engine) + " " : "";
      o << "<th>" << e << "RE [&deg;]</th><th>" << e << "TE [m]</th><th>" << e
        << "RMSE [m]</th><th>" << e << "IR</th><th>" << e << "inliers</th><th>" << e
        << "confidence</th><th>" << e << "time [s]</th><th>" << e << "registered</th>";
    }
    o << "</tr>\n";
    for (std::size_t i = 0; i < r.size(); ++i) {
      o << "<tr" << (eval::failed(r.metrics[0][i]) ? " class=\"fail\"" : "") << "><td>"
        << html(r.set->names[i]) << "</td>";
      for (std::size_t e = 0; e < r.engines.size(); ++e) {
        const auto& stored = r.metrics[e][i];
        if (!stored) {
          o << "<td colspan=\"8\">not run</td>";
          continue;
        }
        const eval::PairMetrics& m = *stored;
        const bool graded = m.ran && m.hasGroundTruth;
        o << "<td>" << (graded ? std::to_string(m.re) : "") << "</td><td>"
          << (graded ? std::to_string(m.te) : "") << "</td><td>" << optional(m.rmse) << "</td><td>"
          << optional(m.ir) << "</td><td>" << m.numInliers << "</td><td>" << html(m.confidence)
          << "</td><td>" << m.seconds << "</td><td>"
          << (!m.ran   ? "error: " + html(m.status)
              : graded ? (m.transformOk ? "yes" : "no")
                       : "")
          << "</td>";
      }
      o << "</tr>\n";
    }
    o << "</table>\n";
    for (const std::string& plot : plots)
      o << "<p><img src=\"" << html(plot) << "\" alt=\"" << html(plot) << "\"></p>\n";
    o << "</body></html>\n";
  });
}

}  // namespace

std::vector<std::filesystem::path> writeBatchReport(const eval::BatchResults& results,
                                                    const std::filesystem::path& dir,
                                                    const std::string& setName) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir))
    throw IoError(dir, "cannot make the report folder");
  std::vector<std::filesystem::path> written{dir / "report.csv", dir / "report.html"};
  std::vector<std::string> plots;
  for (int k = 0; k < eval::kBatchPlotKinds; ++k) {
    const eval::BatchPlotData d = eval::batchPlot(results, static_cast<eval::BatchPlotKind>(k));
    if (d.series.empty() && k == static_cast<int>(eval::BatchPlotKind::EngineVsEngine) &&
        results.engines.size() < 2)
      continue;  // one engine: there is nothing to set against it
    const QByteArray png = plotPng(d);
    const std::filesystem::path file = dir / (d.file + ".png");
    io::writeFileAtomically(file,
                            [&png](std::ostream& out) { out.write(png.constData(), png.size()); });
    written.push_back(file);
    plots.push_back(d.file + ".png");
  }
  writeCsv(written[0], results);
  writeHtml(written[1], results, setName, plots);
  return written;
}

}  // namespace pare::ui
