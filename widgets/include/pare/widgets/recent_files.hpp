#pragma once
/// @file recent_files.hpp
/// @brief File > Open recent: the files opened last, with the role they were opened in, kept in
///        the user's settings (QSettings of the application) across sessions.

#include <QString>
#include <QStringList>

#include <vector>

namespace pare::ui {

/// @brief What a file was opened as.
enum class FileRole { Source, Target, GroundTruth, Workspace };

[[nodiscard]] const char* toString(FileRole role) noexcept;  ///< "source", "target", ...

struct RecentFile {
  FileRole role = FileRole::Source;
  QString path;  ///< absolute
  friend bool operator==(const RecentFile& a, const RecentFile& b) {
    return a.role == b.role && a.path == b.path;
  }
};

/// @brief The recent-file list in the application's QSettings (key "recentFiles"), newest
///        first, at most kMaxEntries, each (role, path) once.
class RecentFiles {
public:
  static constexpr int kMaxEntries = 12;

  /// @brief Moves (role, @p path) to the front; the path is stored absolute.
  static void add(FileRole role, const QString& path);
  /// @brief Entries whose file still exists, newest first.
  [[nodiscard]] static std::vector<RecentFile> list();
  static void clear();
};

}  // namespace pare::ui
