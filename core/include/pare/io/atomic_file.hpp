#pragma once
/// @file atomic_file.hpp
/// @brief Writing a file all-or-nothing: a temporary file beside the target, then rename.

#include <filesystem>
#include <functional>
#include <ostream>

namespace pare::io {

/// @brief Opens `<file>.tmp-XXXX` in binary mode, calls @p write with it, flushes, checks the
///        stream, and renames it onto @p file. On any failure (including an exception thrown by
///        @p write) the temporary is removed and @p file is left untouched.
/// @throws pare::IoError naming @p file; rethrows exceptions of @p write after clean-up.
void writeFileAtomically(const std::filesystem::path& file,
                         const std::function<void(std::ostream&)>& write);

}  // namespace pare::io
