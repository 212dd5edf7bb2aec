#pragma once
// Private: the Layers dock: layer toggles with their legend, view mode, colours, sizes.

#include <pare/widgets/view_config.hpp>

#include <QWidget>

class QCheckBox;
class QComboBox;
class QSpinBox;
class QDoubleSpinBox;
class QLabel;
class QListView;

namespace pare::ui {
class LayerModel;
class Session;
}  // namespace pare::ui

namespace pare::ui::detail {

/// Edits the session's ViewConfig (config() / setConfig()) and lists the layers.
class LayerPanel final : public QWidget {
  Q_OBJECT

public:
  LayerPanel(Session& session, QWidget* parent = nullptr);

  [[nodiscard]] ViewConfig config() const;
  void setConfig(const ViewConfig& config);
  [[nodiscard]] LayerModel& layerModel() noexcept { return *model_; }

private:
  void onEdited();
  void refreshLegend();

  Session& session_;
  LayerModel* model_;
  QListView* list_;
  QLabel* legend_;
  QComboBox* mode_;
  QComboBox* colors_;
  QDoubleSpinBox* pointSize_;
  QDoubleSpinBox* radius_;
  QCheckBox* overlapOnly_;
  QComboBox* matchFilter_;
  QSpinBox* matchLimit_;
  QDoubleSpinBox* minScore_;
  bool updating_ = false;
};

}  // namespace pare::ui::detail
