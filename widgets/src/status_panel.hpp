#pragma once
// Private: the workbench status bar: point counts, last result, progress bar with Cancel.

#include <QObject>
#include <QString>

class QLabel;
class QProgressBar;
class QPushButton;
class QStatusBar;

namespace pare::ui::detail {

class StatusPanel final : public QObject {
  Q_OBJECT

public:
  /// Adds its widgets to @p bar (which owns them).
  explicit StatusPanel(QStatusBar& bar);

  void setCounts(const QString& text);
  void setResult(const QString& text);
  /// Shows the progress bar and the Cancel button.
  void showProgress(const QString& engineName);
  /// Ignored after showCancelling(): the engine's last reports must not hide that it is stopping.
  void setProgress(int percent, const QString& stage);
  /// Says "cancelling..." at once and disables Cancel until the engine has stopped.
  void showCancelling();
  void hideProgress();
  [[nodiscard]] QString resultText() const;

Q_SIGNALS:
  void cancelClicked();

private:
  QLabel* counts_;
  QLabel* result_;
  QProgressBar* progress_;
  QPushButton* cancel_;
  QString engineName_;
  bool cancelling_ = false;
};

}  // namespace pare::ui::detail
