#pragma once
/// @file npy.hpp
/// @brief Minimal NumPy .npy (v1/v2/v3) array reading: `<f4`, `<f8` (and `>f4`/`>f8`), C order.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace pare::io {

/// @brief A 1-D or 2-D float64 array read from an .npy file, row-major.
struct NpyArray {
  std::vector<std::size_t> shape;  ///< 1 or 2 entries
  std::vector<double> data;        ///< product(shape) values, row-major
  char kind = 'f';                 ///< the stored dtype's kind: 'f' float, 'i' signed, 'u' unsigned
};

/// @brief How an .npy file stores its array, as its header says.
struct NpyLayout {
  char kind = 'f';                 ///< 'f' float, 'i' signed, 'u' unsigned, 'b' bool
  std::size_t itemSize = 8;        ///< bytes per value
  bool swap = false;               ///< stored in the byte order opposite to this host's
  std::vector<std::size_t> shape;  ///< any number of dimensions; empty for a scalar
  std::size_t dataOffset = 0;      ///< where the values start in the file
};

/// @brief Parses the header of @p bytes, the whole content of the .npy file @p file, and checks
///        that the values it announces follow it. The one .npy header parser (readNpy() and the
///        learned engine's tensor loader use it).
/// @throws pare::IoError naming the file: bad magic, unsupported version or dtype (structured,
///         complex, strings), Fortran order, malformed header, truncated data.
[[nodiscard]] NpyLayout parseNpyLayout(const std::filesystem::path& file, std::string_view bytes);

/// @brief The bytes of an .npy v1.0 file holding @p rows x @p cols little-endian float64 values
///        (row-major), as numpy.save writes them.
[[nodiscard]] std::string encodeNpyFloat64(const double* values, std::size_t rows,
                                           std::size_t cols);

/// @throws pare::IoError naming the file: bad magic, unsupported dtype, Fortran order, ndim > 2,
///         truncated data.
[[nodiscard]] NpyArray readNpy(const std::filesystem::path& file);

}  // namespace pare::io
