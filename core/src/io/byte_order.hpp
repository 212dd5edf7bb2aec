#pragma once
// Private (core/src/io): values stored in either byte order.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>

namespace pare::io::detail {

/// Reads a trivially copyable value stored at @p p, swapping its bytes when @p swap.
template <typename T>
[[nodiscard]] inline T loadValue(const char* p, bool swap) noexcept {
  std::array<char, sizeof(T)> b;
  std::memcpy(b.data(), p, sizeof(T));
  if (swap) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  T value;
  std::memcpy(&value, b.data(), sizeof(T));
  return value;
}

/// True on a little-endian host (all supported targets; checked at run time to stay portable).
[[nodiscard]] inline bool hostIsLittleEndian() noexcept {
  const std::uint16_t one = 1;
  char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace pare::io::detail
