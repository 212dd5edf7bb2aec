#pragma once
// Private: Export > 3DMatch .log entry...: the fragment ids of the record.

#include <pare/widgets/exports.hpp>

#include <QDialog>

class QSpinBox;

namespace pare::ui::detail {

/// Edits one LogEntryConfig.
class LogEntryDialog final : public QDialog {
  Q_OBJECT

public:
  explicit LogEntryDialog(QWidget* parent = nullptr);

  [[nodiscard]] LogEntryConfig config() const;
  void setConfig(const LogEntryConfig& config);

private:
  QSpinBox* id0_;
  QSpinBox* id1_;
  QSpinBox* count_;
};

}  // namespace pare::ui::detail
