#include <pare/eval/metrics.hpp>
#include <pare/widgets/hypothesis_table_model.hpp>
#include <pare/widgets/session.hpp>

#include <QColor>
#include <QFont>
#include <QStringList>

#include "length_text.hpp"

namespace pare::ui {

namespace {

const Hypothesis& hypothesisOf(const Session& session, int row) {
  return session.result()->hypotheses[static_cast<std::size_t>(row)];
}

/// "score 0.53, 4.1 cm off; score 0.49, 12.0 cm off": each seed match's score and its residual
/// under the hypothesis (how far the moved source point lands from its target point).
QString fromMatchesText(const Hypothesis& h, const RegistrationResult& r) {
  QStringList parts;
  for (const int m : h.fromMatches) {
    if (m < 0 || static_cast<std::size_t>(m) >= r.pointMatches.size()) continue;
    const PointMatch& match = r.pointMatches[static_cast<std::size_t>(m)];
    const double residual =
        (h.T_target_source * match.source.cast<double>() - match.target.cast<double>()).norm();
    parts << QStringLiteral("score %1, %2 off")
                 .arg(static_cast<double>(match.score), 0, 'g', 3)
                 .arg(detail::lengthText(residual));
  }
  return parts.join(QStringLiteral("; "));
}

}  // namespace

HypothesisTableModel::HypothesisTableModel(Session& session, QObject* parent)
    : QAbstractTableModel(parent), session_(session) {
  connect(&session, &Session::resultChanged, this, &HypothesisTableModel::reset);
  connect(&session, &Session::groundTruthChanged, this, &HypothesisTableModel::reset);
  connect(&session, &Session::groupsChanged, this, &HypothesisTableModel::reset);
  connect(&session, &Session::alignmentChanged, this, &HypothesisTableModel::refreshChosen);
  reset();
}

void HypothesisTableModel::reset() {
  beginResetModel();
  const RegistrationResult* result = session_.result();
  const std::size_t n = result != nullptr ? result->hypotheses.size() : 0;
  clusterOfRow_.assign(n, -1);
  const auto& clusters = session_.poseGroups();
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
  refreshDistances();
  chosen_ = session_.chosenHypothesis();
  endResetModel();
}

void HypothesisTableModel::refreshDistances() {
  const RegistrationResult* result = session_.result();
  const std::size_t n = result != nullptr ? result->hypotheses.size() : 0;
  fromChosen_.clear();
  if (n > 0) {
    const Eigen::Isometry3d& chosen = session_.alignment();
    fromChosen_.reserve(n);
    for (const Hypothesis& h : result->hypotheses) {
      fromChosen_.push_back(
          {eval::rotationErrorDeg(chosen.rotation(), h.T_target_source.rotation()),
           eval::translationError(chosen.translation(), h.T_target_source.translation())});
    }
  }
}

void HypothesisTableModel::refreshChosen() {
  if (rowCount() == 0) {
    return;
  }
  refreshDistances();
  chosen_ = session_.chosenHypothesis();
  Q_EMIT dataChanged(index(0, 0), index(rowCount() - 1, ColumnCount - 1));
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
    case kChosenRole:
      return row == chosen_;
    case Qt::BackgroundRole:  // the chosen pose's row stands out wherever it is sorted
      return row == chosen_ ? QVariant(QColor(kChosenBackground[0], kChosenBackground[1],
                                              kChosenBackground[2]))
                            : QVariant();
    case Qt::FontRole: {
      QFont font;
      font.setBold(row == chosen_);
      return font;
    }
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
  const int group = clusterOfRow_[r];
  switch (column) {
    case Id: {
      QString text = QString::number(row);
      if (row == session_.result()->winningHypothesis) text += QStringLiteral(" \u2605");
      if (row == chosen_) text += QStringLiteral(" chosen");
      return text;
    }
    case Pose:
      return group >= 0 ? QStringLiteral("G%1").arg(group + 1) : QString();
    case Support:
      return group >= 0 ? QVariant(static_cast<qlonglong>(
                              session_.poseGroups()[static_cast<std::size_t>(group)].inlierSum))
                        : QVariant();
    case Inliers:
      return h.numInliers;
    case FromChosenDeg:
      return fromChosen_.empty() ? QString() : QString::number(fromChosen_[r].re, 'f', 2);
    case FromChosenM:
      return fromChosen_.empty() ? QString() : QString::number(fromChosen_[r].te, 'f', 3);
    case RotationError:
      return errors_.empty() ? QString() : QString::number(errors_[r].re, 'f', 2);
    case TranslationError:
      return errors_.empty() ? QString() : QString::number(errors_[r].te, 'f', 3);
    case Engine:
      return QString::fromStdString(h.engine.empty() ? session_.result()->engine : h.engine);
    case FromMatches:
      return fromMatchesText(h, *session_.result());
    default:
      return {};
  }
}

QVariant HypothesisTableModel::sortValue(int row, int column) const {
  const Hypothesis& h = hypothesisOf(session_, row);
  const auto r = static_cast<std::size_t>(row);
  const int group = clusterOfRow_[r];
  switch (column) {
    case Id:
      return row;
    case Pose:
      return group;
    case Support:  // the group's support, then the hypothesis' own
      return (group >= 0 ? static_cast<double>(
                               session_.poseGroups()[static_cast<std::size_t>(group)].inlierSum)
                         : 0.0) +
             h.numInliers * 1e-7;
    case FromMatches:
      return h.fromMatches.empty() ? -1 : h.fromMatches.front();
    case Inliers:
      return h.numInliers;
    case FromChosenDeg:
      return fromChosen_.empty() ? 0.0 : fromChosen_[r].re;
    case FromChosenM:
      return fromChosen_.empty() ? 0.0 : fromChosen_[r].te;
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
      return QStringLiteral("Group");
    case Support:
      return QStringLiteral("Group support");
    case FromMatches:
      return QStringLiteral("From matches");
    case Inliers:
      return QStringLiteral("Inliers");
    case FromChosenDeg:
      return QStringLiteral("\u0394 chosen [\u00b0]");
    case FromChosenM:
      return QStringLiteral("\u0394 chosen [m]");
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

bool HypothesisSortProxy::lessThan(const QModelIndex& left, const QModelIndex& right) const {
  const bool leftChosen = left.data(HypothesisTableModel::kChosenRole).toBool();
  const bool rightChosen = right.data(HypothesisTableModel::kChosenRole).toBool();
  if (leftChosen != rightChosen) {
    // The chosen row is "smaller" ascending and "larger" descending: first either way.
    return sortOrder() == Qt::AscendingOrder ? leftChosen : rightChosen;
  }
  return QSortFilterProxyModel::lessThan(left, right);
}

}  // namespace pare::ui
