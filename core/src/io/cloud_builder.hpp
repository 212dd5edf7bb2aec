#pragma once
// Private (core/src/io): turning a reader's per-point values into a checked PointCloud.

#include <pare/error.hpp>
#include <pare/point_cloud.hpp>

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace pare::io::detail {

/// Per-point attributes a reader can fill, in the order of CloudBuilder::add()'s values.
enum Role : int {
  RoleX,
  RoleY,
  RoleZ,
  RoleNx,
  RoleNy,
  RoleNz,
  RoleRed,
  RoleGreen,
  RoleBlue,
  RoleIntensity,
  RoleCount
};
using RoleValues = std::array<double, RoleCount>;

/// Role named by a column or property name (case-blind): x y z, nx ny nz / normal_x..., red
/// green blue / r g b, intensity / scalar_intensity / reflectance / i. -1 when none.
[[nodiscard]] int roleFromName(std::string_view name);

/// Which optional attribute groups are complete (normals need nx ny nz, colours r g b).
struct AttributeSet {
  bool normals = false;
  bool colors = false;
  bool intensity = false;
};
/// From a per-role "present" table.
[[nodiscard]] AttributeSet attributesFrom(const std::array<bool, RoleCount>& present);

/// Assembles a PointCloud from per-point RoleValues (colours already 0..255).
class CloudBuilder {
public:
  CloudBuilder(AttributeSet attributes, std::size_t expectedPoints, bool dropNonFinite = false);
  void add(const RoleValues& v);
  [[nodiscard]] PointCloud take() { return std::move(cloud_); }

private:
  AttributeSet attributes_;
  bool dropNonFinite_;
  PointCloud cloud_;
};

/// 0..255 colour channel from a stored value: float types are 0..1, 16-bit types 0..65535.
[[nodiscard]] double colorChannel(double value, bool isFloat, std::size_t byteSize) noexcept;

/// Adds "<file>: <text>" to @p notes when given (a reader's ignored rows or bytes).
void addNote(std::vector<std::string>* notes, const std::filesystem::path& file,
             const std::string& text);

/// @throws pare::IoError "no points" or "non-finite coordinate (NaN/Inf) at point i".
void checkCloud(const std::filesystem::path& file, const PointCloud& cloud);

}  // namespace pare::io::detail
