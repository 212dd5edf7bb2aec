#include "batch_table_model.hpp"

#include <pare/widgets/batch_session.hpp>

#include <QColor>

#include <cmath>

#include "../length_text.hpp"

namespace pare::ui::detail {

using eval::failed;

BatchTableModel::BatchTableModel(BatchSession& batch, QObject* parent)
    : QAbstractTableModel(parent), batch_(batch) {
  connect(&batch, &BatchSession::opened, this, [this] {
    beginResetModel();
    endResetModel();
  });
  connect(&batch, &BatchSession::pairDone, this,
          [this](int row) { Q_EMIT dataChanged(index(row, 0), index(row, columnCount() - 1)); });
  connect(&batch, &BatchSession::correctedChanged, this, [this](int row) {
    Q_EMIT dataChanged(index(row, column(Corrected)), index(row, column(Corrected)));
  });
}

int BatchTableModel::column(Column kind, int engine) const {
  if (kind == Pair || kind == Label) return kind;
  const int engines = static_cast<int>(batch_.engines().size());
  if (kind == Corrected) return RotationError + kPerEngine * engines;
  return kind + kPerEngine * engine;
}

BatchTableModel::Place BatchTableModel::place(int section) const {
  if (section < RotationError) return {section, 0};
  if (section >= column(Corrected)) return {Corrected, 0};
  return {RotationError + (section - RotationError) % kPerEngine,
          static_cast<std::size_t>((section - RotationError) / kPerEngine)};
}

int BatchTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(batch_.size());
}

int BatchTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : column(Corrected) + 1;
}

QVariant BatchTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const auto row = static_cast<std::size_t>(index.row());
  const auto [kind, engine] = place(index.column());
  const std::optional<eval::PairMetrics>& m = batch_.metrics(row, engine);
  const bool graded = m && m->ran && m->hasGroundTruth;
  if (role == kPairRole) return index.row();
  if (role == kEngineRole) return static_cast<int>(engine);
  if (role == kFailedRole) return failed(batch_.metrics(row));
  if (role == Qt::BackgroundRole) {
    if (kind == Pair || kind == Label || kind == Corrected) {
      return failed(batch_.metrics(row)) ? QVariant(QColor(255, 215, 215)) : QVariant();
    }
    return failed(m) ? QVariant(QColor(255, 215, 215)) : QVariant();
  }
  if (role == Qt::TextAlignmentRole)
    return kind <= Label ? QVariant() : QVariant(Qt::AlignRight | Qt::AlignVCenter);
  if (role != Qt::DisplayRole && role != kSortRole && role != Qt::ToolTipRole) return {};
  const bool sort = role == kSortRole;
  switch (kind) {
    case Pair:
      if (role == Qt::ToolTipRole)
        return QStringLiteral("%1\n%2").arg(
            QString::fromStdString(batch_.set().pairs[row].source.string()),
            QString::fromStdString(batch_.set().pairs[row].target.string()));
      return QString::fromStdString(batch_.set().names[row]);
    case Label:
      return QString::fromStdString(batch_.label(row));
    case RotationError:
      if (!graded) return sort ? QVariant(1e9) : QVariant();
      return sort ? QVariant(m->re) : QVariant(QString::number(m->re, 'f', 2));
    case TranslationError:
      if (!graded) return sort ? QVariant(1e9) : QVariant();
      return sort ? QVariant(m->te) : QVariant(lengthText(m->te));
    case Rmse:
      if (!m || !m->rmse) return sort ? QVariant(1e9) : QVariant();
      return sort ? QVariant(*m->rmse) : QVariant(lengthText(*m->rmse));
    case InlierRatio:
      if (!m || !m->ir) return sort ? QVariant(-1.0) : QVariant();
      return sort ? QVariant(*m->ir)
                  : QVariant(QStringLiteral("%1 %").arg(100.0 * *m->ir, 0, 'f', 1));
    case Inliers:
      return m ? QVariant(m->numInliers) : QVariant();
    case Confidence:
      return m ? QVariant(QString::fromStdString(m->confidence)) : QVariant();
    case Seconds:
      if (!m) return sort ? QVariant(1e9) : QVariant();
      return sort ? QVariant(m->seconds) : QVariant(QString::number(m->seconds, 'f', 2));
    case Registered:
      if (!m) return sort ? QVariant(-1) : QVariant(QStringLiteral("not run"));
      if (!m->ran)
        return sort ? QVariant(0)
                    : QVariant(QStringLiteral("error: %1").arg(QString::fromStdString(m->status)));
      if (!m->hasGroundTruth)
        return sort ? QVariant(2) : QVariant(QStringLiteral("no ground truth"));
      return sort ? QVariant(m->transformOk ? 3 : 1)
                  : QVariant(m->transformOk ? QStringLiteral("yes") : QStringLiteral("no"));
    case Corrected:
      if (role == Qt::ToolTipRole) return QStringLiteral("a pose fixed by hand in the pair view");
      return batch_.corrected(row) ? (sort ? QVariant(1) : QVariant(QStringLiteral("corrected")))
                                   : (sort ? QVariant(0) : QVariant());
    default:
      return {};
  }
}

QVariant BatchTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
    return QAbstractTableModel::headerData(section, orientation, role);
  const auto [kind, block] = place(section);
  // Two engines: each block's headers name its engine.
  const QString engine = batch_.engines().size() > 1 && kind >= RotationError && kind <= Registered
                             ? QString::fromStdString(batch_.engines()[block]) + QLatin1Char(' ')
                             : QString();
  switch (kind) {
    case Pair:
      return QStringLiteral("Pair");
    case Label:
      return QStringLiteral("Set");
    case RotationError:
      return engine + QStringLiteral("RE [\u00b0]");
    case TranslationError:
      return engine + QStringLiteral("TE");
    case Rmse:
      return engine + QStringLiteral("RMSE");
    case InlierRatio:
      return engine + QStringLiteral("IR");
    case Inliers:
      return engine + QStringLiteral("Inliers");
    case Confidence:
      return engine + QStringLiteral("Confidence");
    case Seconds:
      return engine + QStringLiteral("Time [s]");
    case Registered:
      return engine + QStringLiteral("Registered");
    case Corrected:
      return QStringLiteral("Corrected");
    default:
      return {};
  }
}

BatchFilterProxy::BatchFilterProxy(BatchSession& batch, QObject* parent)
    : QSortFilterProxyModel(parent), batch_(batch) {
  setSortRole(BatchTableModel::kSortRole);
}

void BatchFilterProxy::setFilter(BatchFilter filter) {
  filter_ = filter;
  invalidateFilter();
}

bool BatchFilterProxy::filterAcceptsRow(int row, const QModelIndex&) const {
  const auto i = static_cast<std::size_t>(row);
  const std::optional<eval::PairMetrics>& m = batch_.metrics(i);
  const auto anyNotRun = [&] {
    for (std::size_t e = 0; e < batch_.engines().size(); ++e) {
      if (!batch_.metrics(i, e)) return true;
    }
    return false;
  };
  switch (filter_) {
    case BatchFilter::All:
      return true;
    case BatchFilter::Failures:
      return failed(m);
    case BatchFilter::LowConfidence:
      return m && m->confidence != "high";
    case BatchFilter::LowOverlap: {
      const auto& pair = batch_.set().pairs[i];
      return batch_.label(i) == "3DLoMatch" || (pair.overlap >= 0.0 && pair.overlap < 0.3);
    }
    case BatchFilter::NotRun:
      return anyNotRun();
    case BatchFilter::Disagreeing:
      return eval::enginesDisagree(batch_.results(), i, eval::MetricsConfig{});
  }
  return true;
}

}  // namespace pare::ui::detail
