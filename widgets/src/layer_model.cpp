#include <pare/widgets/layer_model.hpp>
#include <pare/widgets/model/match_analysis.hpp>
#include <pare/widgets/palette.hpp>
#include <pare/widgets/session.hpp>

#include <QColor>

#include <algorithm>

#include "length_text.hpp"

namespace pare::ui {

namespace {

constexpr std::array<LayerId, kLayerCount> kAllLayers{
    LayerId::SourcePoints,      LayerId::TargetPoints, LayerId::Superpoints,
    LayerId::SuperpointMatches, LayerId::PointMatches, LayerId::HypothesisInliers};

QColor toQColor(const Rgb& c) { return QColor(c[0], c[1], c[2]); }

QColor swatch(LayerId id) {
  switch (id) {
    case LayerId::SourcePoints:
      return toQColor(palette::kSource);
    case LayerId::TargetPoints:
      return toQColor(palette::kTarget);
    case LayerId::Superpoints:
      return toQColor(palette::kSource).lighter(130);
    case LayerId::SuperpointMatches:
      return toQColor(rampColor(1.0));
    case LayerId::PointMatches:
      return toQColor(palette::kInlier);
    case LayerId::HypothesisInliers:
      return toQColor(palette::kHypothesisInlier);
  }
  return {};
}

}  // namespace

LayerModel::LayerModel(Session& session, QObject* parent)
    : QAbstractListModel(parent), session_(session) {
  for (auto signal :
       {&Session::cloudsChanged, &Session::resultChanged, &Session::alignmentChanged,
        &Session::previewChanged, &Session::groundTruthChanged, &Session::viewConfigChanged}) {
    connect(&session, signal, this, &LayerModel::refresh);
  }
  refresh();
}

void LayerModel::refresh() {
  std::array<std::size_t, kLayerCount> counts{};
  shownPointMatches_ = 0;
  counts[layerIndex(LayerId::SourcePoints)] = session_.source() ? session_.source()->size() : 0;
  counts[layerIndex(LayerId::TargetPoints)] = session_.target() ? session_.target()->size() : 0;
  if (const RegistrationResult* r = session_.result()) {
    counts[layerIndex(LayerId::Superpoints)] =
        r->sourceSuperpoints.size() + r->targetSuperpoints.size();
    counts[layerIndex(LayerId::SuperpointMatches)] = r->superpointMatches.size();
    counts[layerIndex(LayerId::PointMatches)] = r->pointMatches.size();
    const Eigen::Isometry3d T = session_.groundTruth().value_or(session_.displayedPose());
    shownPointMatches_ =
        shownMatches(r->pointMatches,
                     classifyMatches(r->pointMatches, T, session_.viewConfig().inlierRadius),
                     session_.viewConfig())
            .size();
    const int focus = session_.focusHypothesis();
    if (focus >= 0 && static_cast<std::size_t>(focus) < r->hypotheses.size()) {
      const Hypothesis& h = r->hypotheses[static_cast<std::size_t>(focus)];
      std::vector<bool> drawn =
          classifyMatches(r->pointMatches, h.T_target_source, session_.viewConfig().inlierRadius);
      for (const int m : h.fromMatches) {  // seeds are drawn even when they are not inliers
        if (m >= 0 && static_cast<std::size_t>(m) < drawn.size()) {
          drawn[static_cast<std::size_t>(m)] = true;
        }
      }
      counts[layerIndex(LayerId::HypothesisInliers)] = countTrue(drawn);
    }
  }
  std::vector<LayerId> rows;
  for (const LayerId id : kAllLayers) {
    if (counts[layerIndex(id)] > 0) {
      rows.push_back(id);
    }
  }
  if (rows != rows_) {
    beginResetModel();
    counts_ = counts;
    rows_ = std::move(rows);
    endResetModel();
  } else {
    counts_ = counts;
    if (!rows_.empty()) {
      Q_EMIT dataChanged(index(0), index(static_cast<int>(rows_.size()) - 1));
    }
  }
}

int LayerModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(rows_.size());
}

QVariant LayerModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) {
    return {};
  }
  const LayerId id = rows_[static_cast<std::size_t>(index.row())];
  switch (role) {
    case Qt::DisplayRole:
      return QStringLiteral("%1 (%2)").arg(name(id)).arg(
          static_cast<qulonglong>(counts_[layerIndex(id)]));
    case Qt::CheckStateRole:
      return session_.viewConfig().visible(id) ? Qt::Checked : Qt::Unchecked;
    case Qt::DecorationRole:
      return swatch(id);
    case Qt::ToolTipRole:
    case kLegendRole:
      return legend(id);
    case kLayerRole:
      return static_cast<int>(id);
    case kCountRole:
      return static_cast<qulonglong>(counts_[layerIndex(id)]);
    default:
      return {};
  }
}

bool LayerModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (!index.isValid() || index.row() >= rowCount() || role != Qt::CheckStateRole) {
    return false;
  }
  const bool visible = value.toInt() == Qt::Checked;
  setLayerVisible(rows_[static_cast<std::size_t>(index.row())], visible);
  return true;
}

Qt::ItemFlags LayerModel::flags(const QModelIndex& index) const {
  return QAbstractListModel::flags(index) | Qt::ItemIsUserCheckable;
}

std::size_t LayerModel::itemCount(LayerId id) const noexcept { return counts_[layerIndex(id)]; }

int LayerModel::rowOf(LayerId id) const noexcept {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    if (rows_[r] == id) {
      return static_cast<int>(r);
    }
  }
  return -1;
}

void LayerModel::setLayerVisible(LayerId id, bool visible) {
  ViewConfig config = session_.viewConfig();
  config.layerVisible[layerIndex(id)] = visible;
  session_.setViewConfig(config);  // emits viewConfigChanged -> refresh -> dataChanged
}

QString LayerModel::name(LayerId id) {
  switch (id) {
    case LayerId::SourcePoints:
      return QStringLiteral("Source points");
    case LayerId::TargetPoints:
      return QStringLiteral("Target points");
    case LayerId::Superpoints:
      return QStringLiteral("Superpoints");
    case LayerId::SuperpointMatches:
      return QStringLiteral("Superpoint matches");
    case LayerId::PointMatches:
      return QStringLiteral("Point matches");
    case LayerId::HypothesisInliers:
      return QStringLiteral("Hypothesis inliers");
  }
  return {};
}

namespace {

/// What the points' colours mean in @p mode (the legend of a colour mode, not of the clouds).
QString pointsLegend(const ViewConfig& view, bool source) {
  const QString role = source ? QStringLiteral("source, drawn under the current alignment")
                              : QStringLiteral("target");
  const QString cloudColour = source ? QStringLiteral("orange") : QStringLiteral("blue");
  switch (view.colorMode) {
    case ColorMode::Cloud:
      return QStringLiteral("%1: %2").arg(cloudColour, role);
    case ColorMode::Height:
      return QStringLiteral(
                 "%1: height along %2, blue low \u2192 green \u2192 yellow high (one scale "
                 "for both clouds)")
          .arg(role, view.heightAxis < 0 ? QStringLiteral("the data's up")
                                         : QString(QLatin1Char(static_cast<char>(
                                               'x' + std::clamp(view.heightAxis, 0, 2)))));
    case ColorMode::Intensity:
      return QStringLiteral("%1: %2, darker = lower intensity (plain %2 without intensity)")
          .arg(role, cloudColour);
    case ColorMode::Own:
      return QStringLiteral("%1: the cloud's own colours (plain %2 without them)")
          .arg(role, cloudColour);
    case ColorMode::Distance:
      return QStringLiteral(
                 "%1: distance to the nearest %2 point under the pose shown, green 0 \u2192 "
                 "yellow \u2192 red %3, grey beyond%4")
          .arg(role, source ? QStringLiteral("target") : QStringLiteral("source"),
               detail::lengthText(view.inlierRadius),
               view.overlapOnly ? QStringLiteral(" (hidden: overlap only)") : QString());
  }
  return role;
}

}  // namespace

QString LayerModel::legend(LayerId id) const {
  const double radius = session_.viewConfig().inlierRadius;
  switch (id) {
    case LayerId::SourcePoints:
      return pointsLegend(session_.viewConfig(), true);
    case LayerId::TargetPoints:
      return pointsLegend(session_.viewConfig(), false);
    case LayerId::Superpoints:
      return QStringLiteral("large dots: superpoints (source light orange, target light blue)");
    case LayerId::SuperpointMatches:
      return QStringLiteral("lines coloured by score: blue low \u2192 yellow high");
    case LayerId::PointMatches: {
      const ViewConfig& view = session_.viewConfig();
      QString which;
      if (view.matchFilter != MatchFilter::All) {
        which = view.matchFilter == MatchFilter::InliersOnly ? QStringLiteral(" inliers")
                                                             : QStringLiteral(" outliers");
      }
      if (view.minMatchScore > 0.0) {
        which += QStringLiteral(" with score \u2265 %1").arg(view.minMatchScore);
      }
      const std::size_t all = counts_[layerIndex(LayerId::PointMatches)];
      const QString drawn = shownPointMatches_ == all && which.isEmpty()
                                ? QStringLiteral("all %1 drawn").arg(static_cast<qulonglong>(all))
                                : QStringLiteral("%1 of %2 drawn: the best by score of the%3")
                                      .arg(static_cast<qulonglong>(shownPointMatches_))
                                      .arg(static_cast<qulonglong>(all))
                                      .arg(which.isEmpty() ? QStringLiteral(" matches") : which);
      return QStringLiteral("green: inlier, red: outlier under %1 (r = %2); %3")
          .arg(session_.groundTruth() ? QStringLiteral("the ground truth")
                                      : QStringLiteral("the current estimate"))
          .arg(detail::lengthText(radius), drawn);
    }
    case LayerId::HypothesisInliers:
      return QStringLiteral(
                 "cyan: inliers of hypothesis #%1 (r = %2), magenta: the matches "
                 "it came from")
          .arg(session_.focusHypothesis())
          .arg(detail::lengthText(radius));
  }
  return {};
}

}  // namespace pare::ui
