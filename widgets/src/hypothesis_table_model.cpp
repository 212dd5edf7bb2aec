#include <pare/eval/metrics.hpp>
#include <pare/widgets/hypothesis_table_model.hpp>
#include <pare/widgets/session.hpp>

#include <QFont>
#include <QStringList>

namespace pare::ui {

namespace {

const Hypothesis& hypothesisOf(const Session& session, int row) {
  return session.result()->hypotheses[static_cast<std::size_t>(row)];
}

QString fromMatchesText(const Hypothesis& h) {
  QStringList parts;
  for (const int m : h.fromMatches) {
    parts << QString::number(m);
  }
  return parts.join(QStringLiteral(", "));
}

}  // namespace

HypothesisTableModel::HypothesisTableModel(Session& session, QObject* parent)
    : QAbstractTableModel(parent), session_(session) {
  connect(&session, &Session::resultChanged, this, &HypothesisTableModel::reset);
  connect(&session, &Session::groundTruthChanged, this, &HypothesisTableModel::reset);
  connect(&session, &Session::alignmentChanged, this, &HypothesisTableModel::refreshAccepted);
  reset();
}

void HypothesisTableModel::reset() {
  beginResetModel();
  const RegistrationResult* result = session_.result();
  const std::size_t n = result != nullptr ? result->hypotheses.size() : 0;
  clusterOfRow_.assign(n, -1);
  const auto& clusters = session_.poseClusters();
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    for (const int member : clusters[c].members) {
      clusterOfRow_[static_cast<std::size_t>(member)] = static_cast<int>(c);
    }
  }
  errors_.clear();
  if (const auto& T_gt = session_.groundTruth(); T_gt && n > 0) {
    errors_.reserve(n);
    for (const Hypothesis& h : result->hypotheses) {
      errors_.push_back(
          {eval::rotationErrorDeg(T_gt->rotation(), h.T_target_source.rotation()),
           eval::translationError(T_gt->translation(), h.T_target_source.translation())});
    }
  }
  accepted_ = session_.state().acceptedHypothesis;
  endResetModel();
}

void HypothesisTableModel::refreshAccepted() {
  const int accepted = session_.state().acceptedHypothesis;
  if (accepted == accepted_) {
    return;
  }
  const int old = accepted_;
  accepted_ = accepted;
  for (const int row : {old, accepted}) {
    if (row >= 0 && row < rowCount()) {
      Q_EMIT dataChanged(index(row, 0), index(row, ColumnCount - 1));
    }
  }
}

int HypothesisTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(clusterOfRow_.size());
}

int HypothesisTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : ColumnCount;
}

QVariant HypothesisTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) {
    return {};
  }
  const int row = index.row();
  switch (role) {
    case Qt::DisplayRole:
      return display(row, index.column());
    case kSortRole:
      return sortValue(row, index.column());
    case kHypothesisRole:
      return row;
    case Qt::FontRole: {
      QFont font;
      font.setBold(row == session_.result()->winningHypothesis);
      return font;
    }
    case Qt::CheckStateRole:
      return index.column() == Id ? QVariant(row == accepted_ ? Qt::Checked : Qt::Unchecked)
                                  : QVariant();
    case Qt::TextAlignmentRole:
      return index.column() == FromMatches ? QVariant()
                                           : QVariant(Qt::AlignRight | Qt::AlignVCenter);
    default:
      return {};
  }
}

QVariant HypothesisTableModel::display(int row, int column) const {
  const Hypothesis& h = hypothesisOf(session_, row);
  const auto r = static_cast<std::size_t>(row);
  switch (column) {
    case Id:
      return row == session_.result()->winningHypothesis ? QStringLiteral("%1 \u2605").arg(row)
                                                         : QString::number(row);
    case Pose:
      return clusterOfRow_[r] >= 0 ? QStringLiteral("P%1").arg(clusterOfRow_[r] + 1) : QString();
    case FromMatches:
      return fromMatchesText(h);
    case Inliers:
      return h.numInliers;
    case RotationError:
      return errors_.empty() ? QString() : QString::number(errors_[r].re, 'f', 2);
    case TranslationError:
      return errors_.empty() ? QString() : QString::number(errors_[r].te, 'f', 3);
    case Engine:
      return QString::fromStdString(h.engine.empty() ? session_.result()->engine : h.engine);
    default:
      return {};
  }
}

QVariant HypothesisTableModel::sortValue(int row, int column) const {
  const Hypothesis& h = hypothesisOf(session_, row);
  const auto r = static_cast<std::size_t>(row);
  switch (column) {
    case Id:
      return row;
    case Pose:
      return clusterOfRow_[r];
    case FromMatches:
      return h.fromMatches.empty() ? -1 : h.fromMatches.front();
    case Inliers:
      return h.numInliers;
    case RotationError:
      return errors_.empty() ? 0.0 : errors_[r].re;
    case TranslationError:
      return errors_.empty() ? 0.0 : errors_[r].te;
    case Engine:
      return QString::fromStdString(h.engine);
    default:
      return {};
  }
}

QVariant HypothesisTableModel::headerData(int section, Qt::Orientation orientation,
                                          int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) {
    return QAbstractTableModel::headerData(section, orientation, role);
  }
  switch (section) {
    case Id:
      return QStringLiteral("#");
    case Pose:
      return QStringLiteral("Pose");
    case FromMatches:
      return QStringLiteral("From matches");
    case Inliers:
      return QStringLiteral("Inliers");
    case RotationError:
      return QStringLiteral("RE [\u00b0]");
    case TranslationError:
      return QStringLiteral("TE [m]");
    case Engine:
      return QStringLiteral("Engine");
    default:
      return {};
  }
}

}  // namespace pare::ui
