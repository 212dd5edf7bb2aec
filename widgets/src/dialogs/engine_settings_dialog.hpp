#pragma once
// Private: Registration > Engine settings...: every option of every engine, one tab per engine,
// built from the engine catalogue.

#include <pare/widgets/engine_settings.hpp>

#include <QDialog>

#include <functional>
#include <vector>

class QComboBox;
class QLabel;
class QWidget;

namespace pare::ui::detail {

/// Edits one EngineSettings. Each option's widget is named "<engine>.<key>" (e.g.
/// "fpfh.voxel_size") and shows the option's help, default and range as its tooltip.
class EngineSettingsDialog final : public QDialog {
  Q_OBJECT

public:
  explicit EngineSettingsDialog(QWidget* parent = nullptr);

  [[nodiscard]] EngineSettings config() const;
  void setConfig(const EngineSettings& settings);

private:
  /// One option's widget, read and written as catalogue values.
  struct Field {
    std::string engine;
    const OptionSpec* spec = nullptr;
    QWidget* widget = nullptr;
    std::function<OptionValue()> read;
    std::function<void(const OptionValue&)> write;
  };

  QWidget* makeField(const EngineSpec& engine, const OptionSpec& spec);
  void validateFields();

  std::vector<Field> fields_;
  QComboBox* engine_;
  QLabel* parenetModel_;
  QString describedModel_;    ///< the model file last described ...
  QString modelDescription_;  ///< ... and what it holds (read once per file)
  QLabel* problems_;
};

}  // namespace pare::ui::detail
