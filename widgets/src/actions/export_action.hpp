#pragma once
// Private: File > Export > ... and Copy matrix to clipboard.

#include <pare/widgets/exports.hpp>

#include <QObject>
#include <QString>

class QAction;

namespace pare::ui {
class MainWindow;
}

namespace pare::ui::detail {

/// Asks for a file name (and, for a .log entry, the fragment ids) and exports through
/// exportSession(); errors are reported by the window.
class ExportAction final : public QObject {
  Q_OBJECT

public:
  ExportAction(QAction& action, MainWindow& window, ExportKind kind);

  /// Exports to @p path without asking; false (error reported) on failure.
  bool exportTo(const QString& path, const LogEntryConfig& logEntry = {});

private:
  void onTriggered();

  MainWindow& window_;
  ExportKind kind_;
};

/// Puts the current alignment on the clipboard as 4 lines of 4 numbers.
class CopyMatrixAction final : public QObject {
  Q_OBJECT

public:
  CopyMatrixAction(QAction& action, MainWindow& window);
};

}  // namespace pare::ui::detail
