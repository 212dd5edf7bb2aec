#pragma once
/// @file cloud_io.hpp
/// @brief Reading point clouds in every supported format, writing PLY.

#include <pare/io/atomic_file.hpp>
#include <pare/point_cloud.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace pare::io {

enum class CloudFormat { Ply, Pcd, Xyz, Npy, KittiBin };

/// @brief Format from the file extension (.ply .pcd .xyz .txt .csv .pts .npy .bin), case-blind.
/// @throws pare::IoError for an unknown extension.
[[nodiscard]] CloudFormat formatFromExtension(const std::filesystem::path& file);

/// @brief Reads a cloud, picking the reader by extension.
///
/// Supported: PLY (ascii, binary_little_endian, binary_big_endian; float/double/int types for
/// x y z; optional nx ny nz, red green blue [alpha], intensity/scalar_intensity; other properties
/// and elements skipped), PCD v0.7 (ascii, binary, binary_compressed), XYZ/TXT/CSV (delimiter
/// auto-detected among space, tab, comma, semicolon; optional header line naming columns;
/// first three numeric columns are xyz unless the header names x,y,z), NPY (`<f4`/`<f8`, C order,
/// shape N×3 or N×≥3: columns 0..2 are xyz), KITTI .bin (float32 x y z reflectance).
/// @throws pare::IoError naming the file and the problem: missing, empty, truncated, wrong header,
///         NaN/Inf coordinates, inconsistent counts, unsupported type. Never crashes.
/// @p notes, when given, receives what was read but not used, one sentence each naming the
/// file: rows beyond a declared count (ASCII PLY / PCD, a PTS count line), bytes after the last
/// declared element (binary PLY / PCD).
[[nodiscard]] PointCloud readCloud(const std::filesystem::path& file,
                                   std::vector<std::string>* notes = nullptr);

/// @brief Per-format readers (same contract as readCloud()).
[[nodiscard]] PointCloud readPly(const std::filesystem::path& file,
                                 std::vector<std::string>* notes = nullptr);
[[nodiscard]] PointCloud readPcd(const std::filesystem::path& file,
                                 std::vector<std::string>* notes = nullptr);
[[nodiscard]] PointCloud readXyz(const std::filesystem::path& file,
                                 std::vector<std::string>* notes = nullptr);
[[nodiscard]] PointCloud readNpyCloud(const std::filesystem::path& file);
[[nodiscard]] PointCloud readKittiBin(const std::filesystem::path& file);

/// @brief Writes binary little-endian PLY (float xyz, + normals, colours, intensity when present).
///        Writes to a temporary file beside @p file and renames it: never leaves a partial file.
/// @throws pare::IoError when the file cannot be written; pare::InvalidInput for an inconsistent
///         cloud.
void writePly(const std::filesystem::path& file, const PointCloud& cloud);
/// @brief writePly() as one file of a batch: the PLY is staged now, visible at batch.commit().
void addPlyToBatch(AtomicWriteBatch& batch, const std::filesystem::path& file,
                   const PointCloud& cloud);

}  // namespace pare::io
