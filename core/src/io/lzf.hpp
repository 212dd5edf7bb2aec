#pragma once
// LZF decompression (the codec of PCD "binary_compressed" data).

#include <cstddef>

namespace pare::io::detail {

/// Decompresses @p inSize bytes of LZF data into exactly @p outSize bytes at @p out.
/// @return false when the data is corrupt: a reference before the start, an overrun of either
///         buffer, or an output size different from @p outSize.
[[nodiscard]] bool lzfDecompress(const unsigned char* in, std::size_t inSize, unsigned char* out,
                                 std::size_t outSize) noexcept;

}  // namespace pare::io::detail
