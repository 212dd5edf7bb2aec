#pragma once
// Private: Alignment > Set transform...: type or paste T_target_source (16 numbers, row-major).

#include <QDialog>

#include <Eigen/Geometry>

class QLabel;
class QPlainTextEdit;

namespace pare::ui::detail {

/// Edits one rigid transform; OK stays disabled until the text parses as one.
class TransformDialog final : public QDialog {
  Q_OBJECT

public:
  explicit TransformDialog(QWidget* parent = nullptr);

  /// The transform in the text (identity if it does not parse).
  [[nodiscard]] Eigen::Isometry3d config() const;
  void setConfig(const Eigen::Isometry3d& T_target_source);

private:
  void validateText();

  QPlainTextEdit* text_;
  QLabel* problem_;
};

}  // namespace pare::ui::detail
