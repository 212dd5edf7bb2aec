#include "cloud_builder.hpp"

#include <pare/system_memory.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <system_error>

#include "text_input.hpp"

namespace pare::io::detail {

namespace fs = std::filesystem;

int roleFromName(std::string_view name) {
  const std::string n = toLower(trim(name));
  struct Entry {
    const char* name;
    int role;
  };
  static const Entry kTable[] = {{"x", RoleX},
                                 {"y", RoleY},
                                 {"z", RoleZ},
                                 {"nx", RoleNx},
                                 {"ny", RoleNy},
                                 {"nz", RoleNz},
                                 {"normal_x", RoleNx},
                                 {"normal_y", RoleNy},
                                 {"normal_z", RoleNz},
                                 {"red", RoleRed},
                                 {"green", RoleGreen},
                                 {"blue", RoleBlue},
                                 {"r", RoleRed},
                                 {"g", RoleGreen},
                                 {"b", RoleBlue},
                                 {"intensity", RoleIntensity},
                                 {"scalar_intensity", RoleIntensity},
                                 {"reflectance", RoleIntensity},
                                 {"scalar_reflectance", RoleIntensity},
                                 {"i", RoleIntensity}};
  for (const auto& e : kTable) {
    if (n == e.name) return e.role;
  }
  return -1;
}

AttributeSet attributesFrom(const std::array<bool, RoleCount>& present) {
  AttributeSet a;
  a.normals = present[RoleNx] && present[RoleNy] && present[RoleNz];
  a.colors = present[RoleRed] && present[RoleGreen] && present[RoleBlue];
  a.intensity = present[RoleIntensity];
  return a;
}

CloudBuilder::CloudBuilder(AttributeSet attributes, std::size_t expectedPoints, bool dropNonFinite)
    : attributes_(attributes), dropNonFinite_(dropNonFinite) {
  cloud_.points.reserve(expectedPoints);
  if (attributes_.normals) cloud_.normals.reserve(expectedPoints);
  if (attributes_.colors) cloud_.colors.reserve(expectedPoints);
  if (attributes_.intensity) cloud_.intensity.reserve(expectedPoints);
}

void CloudBuilder::add(const RoleValues& v) {
  const Eigen::Vector3d full(v[RoleX], v[RoleY], v[RoleZ]);
  if (dropNonFinite_ && !full.allFinite()) return;
  if (cloud_.points.empty()) cloud_.origin = originFor(full);
  const Eigen::Vector3f p = (full - cloud_.origin).cast<float>();
  cloud_.points.push_back(p);
  if (attributes_.normals) {
    cloud_.normals.emplace_back(static_cast<float>(v[RoleNx]), static_cast<float>(v[RoleNy]),
                                static_cast<float>(v[RoleNz]));
  }
  if (attributes_.colors) {
    const auto channel = [](double c) {
      return static_cast<std::uint8_t>(std::isfinite(c) ? std::clamp(std::lround(c), 0L, 255L) : 0);
    };
    cloud_.colors.push_back({channel(v[RoleRed]), channel(v[RoleGreen]), channel(v[RoleBlue])});
  }
  if (attributes_.intensity) cloud_.intensity.push_back(static_cast<float>(v[RoleIntensity]));
}

double colorChannel(double value, bool isFloat, std::size_t byteSize) noexcept {
  if (isFloat) return value * 255.0;
  if (byteSize == 2) return value / 257.0;
  return value;
}

void addNote(std::vector<std::string>* notes, const fs::path& file, const std::string& text) {
  if (notes) notes->push_back(file.string() + ": " + text);
}

void checkCloud(const fs::path& file, const PointCloud& cloud) {
  if (cloud.empty()) throw IoError(file, "no points (the cloud is empty)");
  const long bad = cloud.firstNonFinitePoint();
  if (bad >= 0) {
    throw IoError(file, "non-finite coordinate (NaN/Inf) at point " + std::to_string(bad));
  }
}

}  // namespace pare::io::detail
