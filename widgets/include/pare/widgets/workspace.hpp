#pragma once
/// @file workspace.hpp
/// @brief Saving and restoring a workbench session as JSON: files, ground truth, the history of
///        transforms, engine and view settings. Registration results are not saved.

#include <pare/widgets/engine_settings.hpp>
#include <pare/widgets/session.hpp>
#include <pare/widgets/view_config.hpp>

#include <QByteArray>
#include <QString>

#include <vector>

namespace pare::ui {

/// @brief Everything a workspace file holds. Paths are absolute when saved; relative paths in a
///        file are resolved against the file's folder.
struct Workspace {
  static constexpr int kFormatVersion = 1;
  QString sourcePath;
  QString targetPath;
  QString groundTruthPath;            ///< empty without ground truth
  std::vector<HistoryEntry> history;  ///< Session::history()
  int historyIndex = 0;               ///< Session::historyIndex()
  EngineSettings engineSettings;
  ViewConfig viewConfig;
};

/// @brief JSON text (transforms as 16 row-major numbers, which read back bit-identical).
[[nodiscard]] QByteArray workspaceToJson(const Workspace& workspace);
/// @brief Parses workspaceToJson() output; missing settings keep their defaults.
/// @throws pare::InvalidInput naming @p what for invalid JSON, a wrong format or a non-rigid
///         transform.
[[nodiscard]] Workspace workspaceFromJson(const QByteArray& json, const QString& what);

/// @brief Writes the JSON atomically. @throws pare::IoError.
void saveWorkspaceFile(const QString& path, const Workspace& workspace);
/// @brief Reads a workspace file and resolves its relative paths.
/// @throws pare::IoError naming the file (missing, unreadable, invalid).
[[nodiscard]] Workspace loadWorkspaceFile(const QString& path);

/// @brief The session's workspace (paths made absolute).
[[nodiscard]] Workspace captureWorkspace(const Session& session);
/// @brief Loads the clouds and ground truth of @p workspace into @p session, then its settings
///        and history. Reads every file before changing anything.
/// @throws pare::IoError naming a file that cannot be read; the session is unchanged then.
void applyWorkspace(Session& session, const Workspace& workspace);

}  // namespace pare::ui
