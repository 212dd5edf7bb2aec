#pragma once
/// @file atomic_file.hpp
/// @brief Writing a file all-or-nothing: a temporary file beside the target, then rename.

#include <filesystem>
#include <functional>
#include <ostream>
#include <vector>

namespace pare::io {

/// @brief Throws pare::IoError naming @p file if it cannot be a write target: no file name, its
///        folder does not exist, or it is a directory. Lets a program refuse before long work.
void checkWritable(const std::filesystem::path& file);

/// @brief Several output files, all or nothing. add() writes each into a temporary beside its
///        target (nothing visible yet); commit() then moves them all into place. If any add()
///        or commit() throws, or the batch is destroyed uncommitted, the temporaries are removed
///        and no target has changed.
///
/// Targets are resolved first: a symbolic link is followed (the file it names is replaced, the
/// link stays), and an existing target that is not a regular file (a device such as /dev/null,
/// a FIFO) is written in place at commit() instead of being replaced by a regular file; a
/// failed write to it (e.g. /dev/full) throws.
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
