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

void checkTarget(const fs::path& file) {
  if (file.filename().empty()) throw IoError(file, "not a file name");
  const fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw IoError(file, "cannot write: folder " + folder.string() + " does not exist");
  }
  if (fs::is_directory(file, ec)) throw IoError(file, "cannot write: is a directory");
}

}  // namespace

void writeFileAtomically(const fs::path& file, const std::function<void(std::ostream&)>& write) {
  checkTarget(file);
  const fs::path temp = temporaryPathFor(file);
  std::ofstream out(temp, std::ios::binary | std::ios::trunc);
  if (!out) {
    const std::string reason = std::strerror(errno);
    removeQuietly(temp);
    throw IoError(file, "cannot create temporary file " + temp.filename().string() + ": " + reason);
  }
  try {
    write(out);
    out.flush();
  } catch (...) {
    out.close();
    removeQuietly(temp);
    throw;
  }
  const bool ok = static_cast<bool>(out);
  out.close();
  if (!ok || out.fail()) {
    removeQuietly(temp);
    throw IoError(file, "write failed (disk full or I/O error)");
  }
  std::error_code ec;
  fs::rename(temp, file, ec);
  if (ec) {
    removeQuietly(temp);
    throw IoError(file, "cannot replace the file: " + ec.message());
  }
}

}  // namespace pare::io
