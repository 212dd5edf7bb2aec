#include "export_action.hpp"

#include <pare/widgets/main_window.hpp>
#include <pare/widgets/session.hpp>

#include <QAction>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QStatusBar>

#include <exception>

#include "../dialogs/log_entry_dialog.hpp"

namespace pare::ui::detail {

namespace {

QString filterOf(ExportKind kind) {
  const ExportFormat format = exportFormat(kind);
  return QStringLiteral("%1 (*%2);;All files (*)").arg(format.label, format.extension);
}

}  // namespace

ExportAction::ExportAction(QAction& action, MainWindow& window, ExportKind kind)
    : QObject(&action), window_(window), kind_(kind) {
  connect(&action, &QAction::triggered, this, &ExportAction::onTriggered);
}

bool ExportAction::exportTo(const QString& path, const LogEntryConfig& logEntry) {
  try {
    exportSession(window_.session(), kind_, path.toStdString(), logEntry);
    window_.statusBar()->showMessage(QStringLiteral("exported %1").arg(path), 5000);
    return true;
  } catch (const std::exception& error) {
    window_.reportError(QStringLiteral("Export failed"), QString::fromUtf8(error.what()));
    return false;
  }
}

void ExportAction::onTriggered() {
  LogEntryConfig logEntry;
  if (kind_ == ExportKind::LogEntry) {
    LogEntryDialog dialog(&window_);
    dialog.setConfig(guessLogEntry(window_.session().sourcePath(), window_.session().targetPath()));
    if (dialog.exec() != QDialog::Accepted) {
      return;
    }
    logEntry = dialog.config();
  }
  const Session& session = window_.session();
  const QDir folder = QFileInfo(session.sourcePath()).absoluteDir();
  const QString suggested =
      folder.filePath(suggestedExportName(kind_, session.sourcePath(), session.targetPath()));
  const QString path =
      QFileDialog::getSaveFileName(&window_, QStringLiteral("Export"), suggested, filterOf(kind_));
  if (!path.isEmpty()) {
    exportTo(withExportExtension(path, kind_), logEntry);  // "aligned" becomes "aligned.ply"
  }
}

CopyMatrixAction::CopyMatrixAction(QAction& action, MainWindow& window) : QObject(&action) {
  connect(&action, &QAction::triggered, this, [&window] {
    copyMatrixToClipboard(window.session().alignment());
    window.statusBar()->showMessage(QStringLiteral("T_target_source copied to the clipboard"),
                                    5000);
  });
}

}  // namespace pare::ui::detail
