#pragma once
/// @file atomic_file.hpp
/// @brief Writing a file all-or-nothing: a temporary file beside the target, then rename.

#include <filesystem>
#include <functional>
#include <ostream>
#include <vector>

namespace pare::io {

/// @brief Throws pare::IoError naming @p file if it cannot be a write target: no file name, its
///        folder does not exist, is not writable (a file is created there and removed: this sees
///        permissions, read-only mounts, /proc), or it is a directory; a device or stream target
///        must exist and be writable. Lets a program refuse before long work.
void checkWritable(const std::filesystem::path& file);

/// @brief The file a write to @p file changes (symbolic links followed, made absolute): two
///        outputs of one command with the same writeTarget() would overwrite each other.
[[nodiscard]] std::filesystem::path writeTarget(const std::filesystem::path& file);

/// @brief Installs SIGINT / SIGTERM / SIGHUP handlers (where none is installed) that remove the
///        temporaries of unfinished writes, then end the process as the signal would. Programs
///        call it once at start. Temporaries a `kill -9` leaves behind are removed by the next
///        write into the same folder (those of processes that no longer exist).
void removeTemporariesOnSignal();

/// @brief Several output files, all or nothing. add() writes each into a temporary beside its
///        target (nothing visible yet); commit() then moves them all into place. If any add()
///        or commit() throws, or the batch is destroyed uncommitted, the temporaries are removed
///        and no target has changed.
///
/// Targets are resolved first: a symbolic link is followed (the file it names is replaced, the
/// link stays), and an existing target that is not a regular file (a device such as /dev/null,
/// a FIFO) is written in place at commit() instead of being replaced by a regular file; a
/// failed write to it (e.g. /dev/full) throws. So is a target reached through /dev or /proc
/// (/dev/stdout redirected to a file: the file keeps what was printed before). Two items with
/// the same target are refused.
class AtomicWriteBatch {
public:
  AtomicWriteBatch() = default;
  AtomicWriteBatch(const AtomicWriteBatch&) = delete;
  AtomicWriteBatch& operator=(const AtomicWriteBatch&) = delete;
  ~AtomicWriteBatch();

  /// @throws pare::IoError naming @p file; rethrows exceptions of @p write (after clean-up).
  void add(const std::filesystem::path& file, const std::function<void(std::ostream&)>& write);
  /// @throws pare::IoError naming the file that could not be written or moved into place.
  void commit();

private:
  struct Item {
    std::filesystem::path target, temp;  ///< temp empty: written in place at commit()
    std::function<void(std::ostream&)> write;
    int slot = -1;  ///< the temporary's entry in the signal handler's list
  };
  void discard() noexcept;
  std::vector<Item> items_;
};

/// @brief Opens `<file>.tmp-XXXX` in binary mode, calls @p write with it, flushes, checks the
///        stream, and renames it onto @p file. On any failure (including an exception thrown by
///        @p write) the temporary is removed and @p file is left untouched.
/// @throws pare::IoError naming @p file; rethrows exceptions of @p write after clean-up.
void writeFileAtomically(const std::filesystem::path& file,
                         const std::function<void(std::ostream&)>& write);

}  // namespace pare::io
