#pragma once
// Private: Registration > Engine settings...: the main fields of every engine.

#include <pare/widgets/engine_settings.hpp>

#include <QDialog>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace pare::ui::detail {

/// Edits one EngineSettings; fields it does not show keep the value given to setConfig().
class EngineSettingsDialog final : public QDialog {
  Q_OBJECT

public:
  explicit EngineSettingsDialog(QWidget* parent = nullptr);

  [[nodiscard]] EngineSettings config() const;
  void setConfig(const EngineSettings& settings);

private:
  void validateFields();
  void browseWeights();

  EngineSettings base_;
  QComboBox* engine_;
  QDoubleSpinBox* fpfhVoxel_;
  QDoubleSpinBox* fpfhDistance_;
  QSpinBox* fpfhIterations_;
  QSpinBox* fpfhSeed_;
  QSpinBox* fpfhRecorded_;
  QCheckBox* fpfhMutual_;
  QCheckBox* fpfhIcp_;
  QCheckBox* adaptVoxel_;
  QComboBox* icpMethod_;
  QDoubleSpinBox* icpVoxel_;
  QDoubleSpinBox* icpDistance_;
  QSpinBox* icpIterations_;
  QLineEdit* parenetWeights_;
  QComboBox* parenetConfig_;
  QSpinBox* parenetThreads_;
  QCheckBox* parenetVoxelize_;
  QCheckBox* parenetExactKnn_;
  QCheckBox* parenetVerify_;
  QSpinBox* parenetVerifyStarts_;
  QSpinBox* parenetGridPlacements_;
  QLabel* parenetModel_;
  QLabel* problems_;
};

}  // namespace pare::ui::detail
