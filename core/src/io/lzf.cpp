#include "lzf.hpp"

#include <cstring>

namespace pare::io::detail {

// LZF stream: a control byte c. c < 32: a literal run of c + 1 bytes follows. Otherwise a back
// reference: length (c >> 5) + 2, where a length field of 7 is extended by the next byte; the
// distance is ((c & 31) << 8 | next byte) + 1 bytes back from the current output position.
bool lzfDecompress(const unsigned char* in, std::size_t inSize, unsigned char* out,
                   std::size_t outSize) noexcept {
  std::size_t ip = 0;
  std::size_t op = 0;
  while (ip < inSize) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t run = ctrl + 1;
      if (run > inSize - ip || run > outSize - op) return false;
      std::memcpy(out + op, in + ip, run);
      ip += run;
      op += run;
      continue;
    }
    std::size_t length = ctrl >> 5;
    if (length == 7) {
      if (ip >= inSize) return false;
      length += in[ip++];
    }
    length += 2;
    if (ip >= inSize) return false;
    const std::size_t distance = ((static_cast<std::size_t>(ctrl & 31) << 8) | in[ip++]) + 1;
    if (distance > op || length > outSize - op) return false;
    // Byte by byte: the source may overlap the bytes being written (run-length repeats).
    for (std::size_t k = 0; k < length; ++k, ++op) out[op] = out[op - distance];
  }
  return op == outSize;
}

}  // namespace pare::io::detail
