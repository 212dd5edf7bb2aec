// All-or-nothing file writing: write a temporary beside the target, then rename it over it.

#include <pare/error.hpp>
#include <pare/io/atomic_file.hpp>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#ifdef _WIN32
#include <process.h>
#define PARE_GETPID _getpid
#else
#include <unistd.h>
#define PARE_GETPID getpid
#endif

namespace pare::io {

namespace {

namespace fs = std::filesystem;

fs::path temporaryPathFor(const fs::path& file) {
  static std::atomic<unsigned long> counter{0};
  const std::string suffix = ".tmp-" + std::to_string(static_cast<long>(PARE_GETPID())) + "-" +
                             std::to_string(counter.fetch_add(1));
  return file.parent_path() / (file.filename().string() + suffix);
}

void removeQuietly(const fs::path& path) noexcept {
  std::error_code ignored;
  fs::remove(path, ignored);
}

/// The file a write to @p file really changes: symbolic links followed (also dangling ones: the
/// file they name is created).
fs::path resolveTarget(const fs::path& file) {
  fs::path path = file;
  for (int hop = 0; hop < 40; ++hop) {  // 40: the kernel's own limit on link chains
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(path, ec))) return path;
    const fs::path link = fs::read_symlink(path, ec);
    if (ec) return path;
    path = link.is_absolute() ? link : path.parent_path() / link;
  }
  throw IoError(file, "cannot write: too many levels of symbolic links");
}

/// True when @p file exists and is not a regular file (device, FIFO, socket): such a target is
/// written in place, never replaced.
bool isSpecialFile(const fs::path& file) {
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  return !ec && fs::exists(st) && !fs::is_regular_file(st) && !fs::is_directory(st);
}

void writeStream(const fs::path& shownName, const fs::path& path, bool truncate,
                 const std::function<void(std::ostream&)>& write) {
  std::ofstream out(path, truncate ? std::ios::binary | std::ios::trunc : std::ios::binary | std::ios::out);
  if (!out) {
    throw IoError(shownName, std::string(truncate ? "cannot create temporary file " + path.filename().string()
                                                  : std::string("cannot open for writing")) +
                                 ": " + std::strerror(errno));
  }
  write(out);
  out.flush();
  const bool ok = static_cast<bool>(out);
  out.close();
  if (!ok || out.fail()) throw IoError(shownName, "write failed (disk full or I/O error)");
}

}  // namespace

void checkWritable(const fs::path& file) {
  if (file.filename().empty()) throw IoError(file, "not a file name");
  const fs::path real = resolveTarget(file);
  const fs::path folder = real.parent_path().empty() ? fs::path(".") : real.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw IoError(file, "cannot write: folder " + folder.string() + " does not exist");
  }
  if (fs::is_directory(real, ec)) throw IoError(file, "cannot write: is a directory");
}

AtomicWriteBatch::~AtomicWriteBatch() { discard(); }

void AtomicWriteBatch::discard() noexcept {
  for (const Item& item : items_) {
    if (!item.temp.empty()) removeQuietly(item.temp);
  }
  items_.clear();
}

void AtomicWriteBatch::add(const fs::path& file, const std::function<void(std::ostream&)>& write) {
  checkWritable(file);
  Item item;
  item.target = resolveTarget(file);
  if (isSpecialFile(item.target)) {
    item.write = write;
    items_.push_back(std::move(item));
    return;
  }
  item.temp = temporaryPathFor(item.target);
  try {
    writeStream(file, item.temp, true, write);
  } catch (...) {
    removeQuietly(item.temp);
    discard();
    throw;
  }
  items_.push_back(std::move(item));
}

void AtomicWriteBatch::commit() {
  try {
    // In-place targets first: they are the ones that can still fail (e.g. /dev/full).
    for (const Item& item : items_) {
      if (item.temp.empty()) writeStream(item.target, item.target, false, item.write);
    }
    for (Item& item : items_) {
      if (item.temp.empty()) continue;
      std::error_code ec;
      fs::rename(item.temp, item.target, ec);
      if (ec) throw IoError(item.target, "cannot replace the file: " + ec.message());
      item.temp.clear();
    }
  } catch (...) {
    discard();
    throw;
  }
  items_.clear();
}

void writeFileAtomically(const fs::path& file, const std::function<void(std::ostream&)>& write) {
  AtomicWriteBatch batch;
  batch.add(file, write);
  batch.commit();
}

}  // namespace pare::io
