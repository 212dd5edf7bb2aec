#pragma once
/// @file transform_io.hpp
/// @brief Rigid transform files: 4×4 text (16 numbers, row-major), JSON, 4×4 NPY.

#include <Eigen/Geometry>

#include <filesystem>
#include <string>

namespace pare::io {

/// @brief Reads a transform by extension: `.npy` (4×4 float64/float32), `.json` (an object with
///        "T_target_source" or "transform" or "matrix": 4 rows of 4, or 16 numbers row-major; or a
///        bare array), anything else as text with exactly 16 numbers (row-major, any whitespace or
///        comma separation, `#` comments).
/// @throws pare::IoError naming the file: missing, wrong count, NaN/Inf, last row not 0 0 0 1,
///         rotation part not orthonormal (tolerance 1e-3).
[[nodiscard]] Eigen::Isometry3d readTransform(const std::filesystem::path& file);

/// @brief Parses 16 row-major numbers into a validated rigid transform.
/// @throws pare::InvalidInput with @p what in the message when the matrix is not rigid.
[[nodiscard]] Eigen::Isometry3d transformFromRowMajor(const double* values16,
                                                      const std::string& what);

/// @brief Writes 4 lines of 4 numbers at full precision (`%.17g`), atomically.
void writeTransformText(const std::filesystem::path& file, const Eigen::Isometry3d& T);
/// @brief Writes {"T_target_source": [[...],[...],[...],[...]]} at full precision, atomically.
void writeTransformJson(const std::filesystem::path& file, const Eigen::Isometry3d& T);
/// @brief The file contents for @p T in the format @p file's extension names, the formats
///        readTransform() reads: `.json` as writeTransformJson(), `.npy` a 4x4 float64 array
///        (numpy.load gives the matrix), anything else the 4 text lines of writeTransformText().
[[nodiscard]] std::string encodeTransform(const std::filesystem::path& file,
                                          const Eigen::Isometry3d& T);
/// @brief Writes encodeTransform(file, T) atomically.
void writeTransform(const std::filesystem::path& file, const Eigen::Isometry3d& T);
/// @brief The 4 text lines writeTransformText() writes (for clipboards and logs).
[[nodiscard]] std::string formatTransform(const Eigen::Isometry3d& T);

}  // namespace pare::io
