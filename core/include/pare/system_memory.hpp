#pragma once
/// @file system_memory.hpp
/// @brief How much memory this process can still use, for refusing work that cannot fit.

namespace pare {

/// @brief [bytes] The machine's available memory (MemAvailable), capped by this process's
///        address-space and data limits (ulimit -v, -d); 0 when unknown.
[[nodiscard]] double availableMemoryBytes();

}  // namespace pare
