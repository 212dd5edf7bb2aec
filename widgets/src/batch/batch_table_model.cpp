#include "batch_table_model.hpp"

#include <pare/widgets/batch_session.hpp>

#include <QColor>

#include <cmath>

#include "../length_text.hpp"

namespace pare::ui::detail {

namespace {

bool failed(const std::optional<eval::PairMetrics>& m) {
  return m && (!m->ran || (m->hasGroundTruth && !m->transformOk));
}

}  // namespace

BatchTableModel::BatchTableModel(BatchSession& batch, QObject* parent)
    : QAbstractTableModel(parent), batch_(batch) {
  connect(&batch, &BatchSession::opened, this, [this] {
    beginResetModel();
    endResetModel();
  });
  connect(&batch, &BatchSession::pairDone, this,
          [this](int row) { Q_EMIT dataChanged(index(row, 0), index(row, ColumnCount - 1)); });
}

int BatchTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(batch_.size());
}

int BatchTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : ColumnCount;
}

QVariant BatchTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const auto row = static_cast<std::size_t>(index.row());
  const std::optional<eval::PairMetrics>& m = batch_.metrics(row);
  const bool graded = m && m->ran && m->hasGroundTruth;
  if (role == kPairRole) return index.row();
  if (role == kFailedRole) return failed(m);
  if (role == Qt::BackgroundRole) return failed(m) ? QVariant(QColor(255, 215, 215)) : QVariant();
  if (role == Qt::TextAlignmentRole)
    return index.column() <= Label ? QVariant() : QVariant(Qt::AlignRight | Qt::AlignVCenter);
  if (role != Qt::DisplayRole && role != kSortRole && role != Qt::ToolTipRole) return {};
  const bool sort = role == kSortRole;
  switch (index.column()) {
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
  switch (section) {
    case Pair:
      return QStringLiteral("Pair");
    case Label:
      return QStringLiteral("Set");
    case RotationError:
      return QStringLiteral("RE [\u00b0]");
    case TranslationError:
      return QStringLiteral("TE");
    case Rmse:
      return QStringLiteral("RMSE");
    case InlierRatio:
      return QStringLiteral("IR");
    case Inliers:
      return QStringLiteral("Inliers");
    case Confidence:
      return QStringLiteral("Confidence");
    case Seconds:
      return QStringLiteral("Time [s]");
    case Registered:
      return QStringLiteral("Registered");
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
      return !m;
  }
  return true;
}

}  // namespace pare::ui::detail
