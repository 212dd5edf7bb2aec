// All-or-nothing file writing: write a temporary beside the target, then rename it over it.

#include <pare/error.hpp>
#include <pare/io/atomic_file.hpp>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <regex>
#include <signal.h>
#include <string>
#include <system_error>
#include <unistd.h>

namespace pare::io {

namespace {

namespace fs = std::filesystem;

// The temporaries this process has open, for the signal handler: fixed slots of C strings, so
// that the handler only reads memory and calls unlink() (async-signal-safe).
constexpr std::size_t kSlots = 32, kPathBytes = 4096;
std::array<std::atomic<bool>, kSlots> gSlotUsed{};
std::array<std::array<char, kPathBytes>, kSlots> gSlotPath{};

/// Claims a slot for @p temp (none when all are taken or the path is too long: that temporary
/// then survives a signal, as before).
int registerTemporary(const fs::path& temp) {
  const std::string s = temp.string();
  if (s.size() + 1 > kPathBytes) return -1;
  for (std::size_t i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (gSlotUsed[i].load() || !gSlotUsed[i].compare_exchange_strong(expected, true)) continue;
    std::memcpy(gSlotPath[i].data(), s.c_str(), s.size() + 1);
    return static_cast<int>(i);
  }
  return -1;
}

void releaseTemporary(int slot) noexcept {
  if (slot >= 0) gSlotUsed[static_cast<std::size_t>(slot)].store(false);
}

void removeTemporariesAndDie(int sig) {
  for (std::size_t i = 0; i < kSlots; ++i) {
    if (gSlotUsed[i].load()) ::unlink(gSlotPath[i].data());
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

/// Removes `NAME.tmp-PID-N` files in @p folder whose process no longer exists (left by a
/// `kill -9` or a crash). Others' live temporaries (kill() says EPERM) stay.
void sweepStaleTemporaries(const fs::path& folder) {
  static const std::regex kPattern(R"(.+\.tmp-([0-9]+)-[0-9]+)");
  std::error_code ec;
  fs::directory_iterator it(folder.empty() ? fs::path(".") : folder, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::smatch m;
    if (name.find(".tmp-") == std::string::npos || !std::regex_match(name, m, kPattern)) continue;
    const long pid = std::strtol(m[1].str().c_str(), nullptr, 10);
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    if (it->is_regular_file(ignored)) fs::remove(it->path(), ignored);
  }
}

fs::path temporaryPathFor(const fs::path& file) {
  static std::atomic<unsigned long> counter{0};
  const std::string suffix = ".tmp-" + std::to_string(static_cast<long>(::getpid())) + "-" +
                             std::to_string(counter.fetch_add(1));
  return file.parent_path() / (file.filename().string() + suffix);
}

void removeQuietly(const fs::path& path) noexcept {
  std::error_code ignored;
  fs::remove(path, ignored);
}

/// True for a process's own streams (/dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N,
/// /proc/PID/fd/N): what they lead to was opened by someone else (the shell's `> f`, a pipe);
/// replacing it would lose what was written to it before.
bool isStreamPath(const fs::path& p) {
  static const std::regex kStream(
      R"(/dev/(stdout|stderr|fd/[0-9]+)|/proc/(self|[0-9]+)/fd/[0-9]+)");
  return std::regex_match(p.lexically_normal().string(), kStream);
}

/// The file a write to @p file really changes: symbolic links followed (also dangling ones: the
/// file they name is created). With @p viaStream, a process stream on the way (isStreamPath) is
/// returned as it is, and *viaStream set.
fs::path resolveTarget(const fs::path& file, bool* viaStream = nullptr) {
  fs::path path = file;
  if (viaStream) *viaStream = false;
  for (int hop = 0; hop < 40; ++hop) {  // 40: the kernel's own limit on link chains
    std::error_code ec;
    if (viaStream && isStreamPath(path)) {
      *viaStream = true;  // written through this path: it reaches a pipe as well as a file
      return path;
    }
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
  // In place (a device, a stream): append, so that a file behind /dev/stdout keeps what the
  // program printed to it first.
  std::ofstream out(
      path, truncate ? std::ios::binary | std::ios::trunc : std::ios::binary | std::ios::app);
  if (!out) {
    throw IoError(shownName,
                  std::string(truncate ? "cannot create temporary file " + path.filename().string()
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
  bool viaStream = false;
  const fs::path real = resolveTarget(file, &viaStream);
  const fs::path folder = real.parent_path().empty() ? fs::path(".") : real.parent_path();
  std::error_code ec;
  if (fs::is_directory(real, ec)) throw IoError(file, "cannot write: is a directory");
  if (viaStream || isSpecialFile(real)) {
    if (!fs::exists(real, ec)) throw IoError(file, "cannot write: no such device or stream");
    if (::access(real.c_str(), W_OK) != 0)
      throw IoError(file, std::string("cannot write: ") + std::strerror(errno));
    return;
  }
  if (!fs::is_directory(folder, ec)) {
    throw IoError(file, "cannot write: folder " + folder.string() + " does not exist");
  }
  // Creating a file there is the only test that sees permissions, read-only mounts and /proc.
  // The probe is a temporary too: a signal while it exists must not leave it behind.
  const fs::path probe = temporaryPathFor(real);
  const int slot = registerTemporary(probe);
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) {
    const int error = errno;
    releaseTemporary(slot);
    throw IoError(file, "cannot write in folder " + folder.string() + ": " + std::strerror(error));
  }
  ::close(fd);
  removeQuietly(probe);
  releaseTemporary(slot);
}

fs::path writeTarget(const fs::path& file) {
  std::error_code ec;
  const fs::path real = resolveTarget(file);
  const fs::path canonical = fs::weakly_canonical(real, ec);
  return ec ? real.lexically_normal() : canonical;
}

void removeTemporariesOnSignal() {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction current {};
    // A handler someone installed on purpose (e.g. pare train's graceful stop) stays.
    if (::sigaction(sig, nullptr, &current) == 0 && current.sa_handler != SIG_DFL) continue;
    std::signal(sig, removeTemporariesAndDie);
  }
}

AtomicWriteBatch::~AtomicWriteBatch() { discard(); }

void AtomicWriteBatch::discard() noexcept {
  for (Item& item : items_) {
    if (!item.temp.empty()) removeQuietly(item.temp);
    releaseTemporary(item.slot);
  }
  items_.clear();
}

void AtomicWriteBatch::add(const fs::path& file, const std::function<void(std::ostream&)>& write) {
  checkWritable(file);
  Item item;
  bool viaStream = false;
  item.target = resolveTarget(file, &viaStream);
  for (const Item& other : items_) {
    if (writeTarget(other.target) == writeTarget(item.target)) {
      discard();
      throw IoError(file,
                    "is already an output of this command (two outputs cannot share one file)");
    }
  }
  if (viaStream || isSpecialFile(item.target)) {
    item.write = write;
    items_.push_back(std::move(item));
    return;
  }
  sweepStaleTemporaries(item.target.parent_path());
  item.temp = temporaryPathFor(item.target);
  item.slot = registerTemporary(item.temp);
  try {
    writeStream(file, item.temp, true, write);
  } catch (...) {
    removeQuietly(item.temp);
    releaseTemporary(item.slot);
    discard();
    throw;
  }
  items_.push_back(std::move(item));
}

void AtomicWriteBatch::commit() {
  try {
    // In-place targets first: they are the ones that can still fail (e.g. /dev/full). What the
    // program printed goes first: /dev/stdout may be the same file.
    std::fflush(stdout);
    std::fflush(stderr);
    for (const Item& item : items_) {
      if (item.temp.empty()) writeStream(item.target, item.target, false, item.write);
    }
    for (Item& item : items_) {
      if (item.temp.empty()) continue;
      std::error_code ec;
      fs::rename(item.temp, item.target, ec);
      if (ec) throw IoError(item.target, "cannot replace the file: " + ec.message());
      item.temp.clear();
      releaseTemporary(item.slot);
      item.slot = -1;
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
