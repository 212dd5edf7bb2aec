#pragma once
/// @file npy.hpp
/// @brief Minimal NumPy .npy (v1/v2/v3) array reading: `<f4`, `<f8` (and `>f4`/`>f8`), C order.

#include <cstddef>
#include <filesystem>
#include <vector>

namespace pare::io {

/// @brief A 1-D or 2-D float64 array read from an .npy file, row-major.
struct NpyArray {
  std::vector<std::size_t> shape;  ///< 1 or 2 entries
  std::vector<double> data;        ///< product(shape) values, row-major
};

/// @throws pare::IoError naming the file: bad magic, unsupported dtype, Fortran order, ndim > 2,
///         truncated data.
[[nodiscard]] NpyArray readNpy(const std::filesystem::path& file);

}  // namespace pare::io
