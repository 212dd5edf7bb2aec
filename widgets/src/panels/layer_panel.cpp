#include "layer_panel.hpp"

#include <pare/widgets/layer_model.hpp>
#include <pare/widgets/session.hpp>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QListView>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QStringList>
#include <QVBoxLayout>

#include <cmath>

namespace pare::ui::detail {

namespace {

QComboBox* narrowCombo(QWidget* parent) {
  auto* combo = new QComboBox(parent);
  // A long entry does not set the dock's minimum width (it still shows in the popup).
  combo->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  combo->setMinimumContentsLength(8);
  return combo;
}

QComboBox* makeCombo(const QStringList& items, const char* name, QWidget* parent) {
  auto* combo = narrowCombo(parent);
  combo->addItems(items);
  combo->setObjectName(QLatin1String(name));
  return combo;
}

QDoubleSpinBox* makeSpin(double lo, double hi, double step, int decimals, const char* name) {
  auto* spin = new QDoubleSpinBox;
  spin->setRange(lo, hi);
  spin->setSingleStep(step);
  spin->setDecimals(decimals);
  spin->setObjectName(QLatin1String(name));
  return spin;
}

/// The colour modes in menu order: the one that tells right from wrong first.
constexpr ColorMode kColorOrder[] = {ColorMode::Distance, ColorMode::Cloud, ColorMode::Height,
                                     ColorMode::Intensity, ColorMode::Own};

QComboBox* makeColorCombo(QWidget* parent) {
  auto* combo = narrowCombo(parent);
  combo->setObjectName(QStringLiteral("colorMode"));
  for (const ColorMode mode : kColorOrder) {
    const char* text = "";
    switch (mode) {
      case ColorMode::Distance:
        text = "Distance to the other cloud";
        break;
      case ColorMode::Cloud:
        text = "Cloud (source / target)";
        break;
      case ColorMode::Height:
        text = "Height";
        break;
      case ColorMode::Intensity:
        text = "Intensity";
        break;
      case ColorMode::Own:
        text = "Own RGB";
        break;
    }
    combo->addItem(QLatin1String(text), static_cast<int>(mode));
  }
  return combo;
}

}  // namespace

LayerPanel::LayerPanel(Session& session, QWidget* parent)
    : QWidget(parent),
      session_(session),
      model_(new LayerModel(session, this)),
      list_(new QListView(this)),
      legend_(new QLabel(this)),
      mode_(
          makeCombo({QStringLiteral("Overlay"), QStringLiteral("Side by side")}, "viewMode", this)),
      colors_(makeColorCombo(this)),
      pointSize_(makeSpin(1.0, 20.0, 1.0, 1, "pointSize")),
      radius_(makeSpin(0.0001, 100.0, 0.005, 4, "inlierRadius")),
      overlapOnly_(new QCheckBox(QStringLiteral("Overlap only"), this)),
      matchFilter_(makeCombo(
          {QStringLiteral("All"), QStringLiteral("Inliers only"), QStringLiteral("Outliers only")},
          "matchFilter", this)),
      matchLimit_(new QSpinBox(this)),
      minScore_(makeSpin(0.0, 1e9, 0.05, 3, "minMatchScore")) {
  overlapOnly_->setObjectName(QStringLiteral("overlapOnly"));
  overlapOnly_->setToolTip(QStringLiteral(
      "With distance colours: draw only the points that have a point of the other cloud within "
      "the inlier radius"));
  matchLimit_->setObjectName(QStringLiteral("matchLimit"));
  matchLimit_->setRange(0, 10000000);
  matchLimit_->setSingleStep(50);
  matchLimit_->setSpecialValueText(QStringLiteral("all"));
  matchLimit_->setToolTip(QStringLiteral("Point matches drawn: the best by score (0 = all)"));
  minScore_->setToolTip(QStringLiteral("Point matches drawn: only those scoring at least this"));
  list_->setObjectName(QStringLiteral("layerList"));
  list_->setModel(model_);
  legend_->setObjectName(QStringLiteral("layerLegend"));
  legend_->setWordWrap(true);
  radius_->setSuffix(QStringLiteral(" m"));
  pointSize_->setSuffix(QStringLiteral(" px"));
  auto* form = new QFormLayout;
  form->addRow(QStringLiteral("View"), mode_);
  form->addRow(QStringLiteral("Colour by"), colors_);
  form->addRow(QStringLiteral("Point size"), pointSize_);
  form->addRow(QStringLiteral("Inlier radius"), radius_);
  form->addRow(QString(), overlapOnly_);
  form->addRow(QStringLiteral("Matches"), matchFilter_);
  form->addRow(QStringLiteral("Best by score"), matchLimit_);
  form->addRow(QStringLiteral("Min. score"), minScore_);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(list_, 1);
  layout->addWidget(legend_);
  layout->addLayout(form);
  setConfig(session.viewConfig());
  connect(mode_, &QComboBox::currentIndexChanged, this, &LayerPanel::onEdited);
  connect(colors_, &QComboBox::currentIndexChanged, this, &LayerPanel::onEdited);
  connect(pointSize_, &QDoubleSpinBox::valueChanged, this, &LayerPanel::onEdited);
  connect(radius_, &QDoubleSpinBox::valueChanged, this, &LayerPanel::onEdited);
  connect(overlapOnly_, &QCheckBox::toggled, this, &LayerPanel::onEdited);
  connect(matchFilter_, &QComboBox::currentIndexChanged, this, &LayerPanel::onEdited);
  connect(matchLimit_, &QSpinBox::valueChanged, this, &LayerPanel::onEdited);
  connect(minScore_, &QDoubleSpinBox::valueChanged, this, &LayerPanel::onEdited);
  connect(&session, &Session::viewConfigChanged, this,
          [this] { setConfig(session_.viewConfig()); });
  connect(model_, &QAbstractItemModel::modelReset, this, &LayerPanel::refreshLegend);
  connect(model_, &QAbstractItemModel::dataChanged, this, &LayerPanel::refreshLegend);
  refreshLegend();
}

ViewConfig LayerPanel::config() const {
  ViewConfig config = session_.viewConfig();  // layer visibility lives in the list
  config.mode = static_cast<ViewMode>(mode_->currentIndex());
  const auto colors = static_cast<ColorMode>(colors_->currentData().toInt());
  if (colors != config.colorMode) {
    config.colorMode = colors;
    config.colorModeByUser = true;
  }
  config.overlapOnly = overlapOnly_->isChecked();
  config.matchFilter = static_cast<MatchFilter>(matchFilter_->currentIndex());
  config.matchLimit = matchLimit_->value();
  config.minMatchScore = minScore_->value();
  config.pointSize = static_cast<float>(pointSize_->value());
  // More than the spin box's rounding: the user changed it.
  if (std::abs(radius_->value() - config.inlierRadius) >
      0.6 * std::pow(10.0, -radius_->decimals())) {
    config.inlierRadius = radius_->value();
    config.inlierRadiusByUser = true;  // kept until another pair is loaded
  }
  return config;
}

void LayerPanel::setConfig(const ViewConfig& config) {
  updating_ = true;
  mode_->setCurrentIndex(static_cast<int>(config.mode));
  colors_->setCurrentIndex(colors_->findData(static_cast<int>(config.colorMode)));
  overlapOnly_->setChecked(config.overlapOnly);
  overlapOnly_->setEnabled(config.colorMode == ColorMode::Distance);
  matchFilter_->setCurrentIndex(static_cast<int>(config.matchFilter));
  matchLimit_->setValue(config.matchLimit);
  minScore_->setValue(config.minMatchScore);
  pointSize_->setValue(config.pointSize);
  radius_->setValue(config.inlierRadius);
  updating_ = false;
}

void LayerPanel::onEdited() {
  if (!updating_) {
    session_.setViewConfig(config());
  }
}

void LayerPanel::refreshLegend() {
  QStringList lines;
  for (int row = 0; row < model_->rowCount(); ++row) {
    lines << model_->index(row).data(LayerModel::kLegendRole).toString().toHtmlEscaped();
  }
  legend_->setText(lines.join(QStringLiteral("<br>")));
}

}  // namespace pare::ui::detail
