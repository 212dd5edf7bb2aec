#include <pare/widgets/recent_files.hpp>

#include <QFileInfo>
#include <QSettings>
#include <QVariant>

#include <algorithm>

namespace pare::ui {

namespace {

const QString kKey = QStringLiteral("recentFiles");
constexpr FileRole kRoles[] = {FileRole::Source, FileRole::Target, FileRole::GroundTruth,
                               FileRole::Workspace};

std::vector<RecentFile> stored() {
  std::vector<RecentFile> entries;
  const QStringList raw = QSettings().value(kKey).toStringList();
  for (const QString& line : raw) {
    const qsizetype tab = line.indexOf(QLatin1Char('\t'));
    if (tab <= 0) {
      continue;
    }
    const QString role = line.left(tab);
    for (FileRole r : kRoles) {
      if (role == QLatin1String(toString(r))) {
        entries.push_back({r, line.mid(tab + 1)});
      }
    }
  }
  return entries;
}

void store(const std::vector<RecentFile>& entries) {
  QStringList raw;
  for (const RecentFile& e : entries) {
    raw << QStringLiteral("%1\t%2").arg(QLatin1String(toString(e.role)), e.path);
  }
  QSettings().setValue(kKey, raw);
}

}  // namespace

const char* toString(FileRole role) noexcept {
  switch (role) {
    case FileRole::Source:
      return "source";
    case FileRole::Target:
      return "target";
    case FileRole::GroundTruth:
      return "ground truth";
    case FileRole::Workspace:
      break;
  }
  return "workspace";
}

void RecentFiles::add(FileRole role, const QString& path) {
  const RecentFile entry{role, QFileInfo(path).absoluteFilePath()};
  std::vector<RecentFile> entries = stored();
  entries.erase(std::remove(entries.begin(), entries.end(), entry), entries.end());
  entries.insert(entries.begin(), entry);
  if (entries.size() > static_cast<std::size_t>(kMaxEntries)) {
    entries.resize(static_cast<std::size_t>(kMaxEntries));
  }
  store(entries);
}

std::vector<RecentFile> RecentFiles::list() {
  std::vector<RecentFile> entries = stored();
  entries.erase(std::remove_if(entries.begin(), entries.end(),
                               [](const RecentFile& e) { return !QFileInfo::exists(e.path); }),
                entries.end());
  return entries;
}

void RecentFiles::clear() { QSettings().remove(kKey); }

}  // namespace pare::ui
