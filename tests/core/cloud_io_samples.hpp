#pragma once
// Byte-level cloud files for the cloud IO tests: hand-made PLY, PCD, NPY and KITTI content, and
// the helpers that write and read them.

#include <pare/error.hpp>
#include <pare/io/cloud_io.hpp>
#include <pare/io/npy.hpp>

#include <QtTest/QtTest>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <string>

#include "io_error.hpp"

namespace cloud_io_samples {

namespace fs = std::filesystem;
using pare::PointCloud;
using pare::test::ioErrorOf;

inline void writeBytes(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline bool samePoint(const Eigen::Vector3f& p, double x, double y, double z) {
  return p.x() == static_cast<float>(x) && p.y() == static_cast<float>(y) &&
         p.z() == static_cast<float>(z);
}

inline QString pointText(const Eigen::Vector3f& p) {
  return QString("(%1, %2, %3)").arg(p.x(), 0, 'g', 9).arg(p.y(), 0, 'g', 9).arg(p.z(), 0, 'g', 9);
}

#define EXPECT_POINT(p, x, y, z) \
  QVERIFY2(samePoint((p), (x), (y), (z)), qPrintable("got " + pointText(p)))

template <typename T>
inline void putBinary(std::string& out, T value, bool bigEndian) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (bigEndian) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

/// Appends @p v as PLY type @p type in @p encoding (ascii: the number and a space).
inline void putPly(std::string& out, const std::string& encoding, const std::string& type,
                   double v) {
  if (encoding == "ascii") {
    out += QString::number(v, 'g', 17).toStdString() + " ";
    return;
  }
  const bool big = encoding == "binary_big_endian";
  if (type == "char" || type == "int8") putBinary(out, static_cast<std::int8_t>(v), big);
  if (type == "uchar" || type == "uint8") putBinary(out, static_cast<std::uint8_t>(v), big);
  if (type == "short" || type == "int16") putBinary(out, static_cast<std::int16_t>(v), big);
  if (type == "ushort" || type == "uint16") putBinary(out, static_cast<std::uint16_t>(v), big);
  if (type == "int" || type == "int32") putBinary(out, static_cast<std::int32_t>(v), big);
  if (type == "uint" || type == "uint32") putBinary(out, static_cast<std::uint32_t>(v), big);
  if (type == "float" || type == "float32") putBinary(out, static_cast<float>(v), big);
  if (type == "double" || type == "float64") putBinary(out, v, big);
}

inline void endItem(std::string& out, const std::string& encoding) {
  if (encoding == "ascii") out.back() = '\n';
}

constexpr int kPlyVertices = 5;

/// A PLY with a scalar element and a face-list element before the vertex element and an edge
/// element after it; vertex i is (0.5 i, -0.25 i, i - 2), normal (i%2, 1-i%2, 0), colour
/// (10i, 20i, 30i+5), intensity 1.5 i, plus skipped properties of other types.
inline std::string makeTestPly(const std::string& encoding, bool aliases) {
  const auto t = [aliases](const char* classic, const char* alias) {
    return std::string(aliases ? alias : classic);
  };
  std::string h = "ply\nformat " + encoding + " 1.0\ncomment made by tst_cloud_io\nobj_info x\n";
  h += "element camera 1\nproperty " + t("float", "float32") + " view_px\nproperty " +
       t("char", "int8") + " flag\n";
  h += "element face 2\nproperty list " + t("uchar", "uint8") + " " + t("int", "int32") +
       " vertex_indices\n";
  h += "element vertex " + std::to_string(kPlyVertices) + "\n";
  const std::vector<std::pair<std::string, std::string>> props = {
      {t("double", "float64"), "x"},
      {t("float", "float32"), "y"},
      {t("int", "int32"), "z"},
      {t("short", "int16"), "extra"},
      {t("float", "float32"), "nx"},
      {t("float", "float32"), "ny"},
      {t("float", "float32"), "nz"},
      {t("uchar", "uint8"), "red"},
      {t("uchar", "uint8"), "green"},
      {t("uchar", "uint8"), "blue"},
      {t("uchar", "uint8"), "alpha"},
      {t("ushort", "uint16"), "skipme"},
      {t("float", "float32"), "intensity"}};
  for (const auto& [type, name] : props) h += "property " + type + " " + name + "\n";
  h += "element edge 1\nproperty " + t("uint", "uint32") + " vertex1\nproperty " +
       t("uint", "uint32") + " vertex2\nend_header\n";
  std::string d;
  putPly(d, encoding, t("float", "float32"), 1.5);
  putPly(d, encoding, t("char", "int8"), -3);
  endItem(d, encoding);
  for (const int corners : {3, 4}) {
    putPly(d, encoding, t("uchar", "uint8"), corners);
    for (int k = 0; k < corners; ++k) putPly(d, encoding, t("int", "int32"), k);
    endItem(d, encoding);
  }
  for (int i = 0; i < kPlyVertices; ++i) {
    const double values[] = {
        0.5 * i,  -0.25 * i,    i - 2.0, -7,    double(i % 2), double(1 - i % 2), 0, 10.0 * i,
        20.0 * i, 30.0 * i + 5, 255,     65535, 1.5 * i};
    for (std::size_t k = 0; k < props.size(); ++k) putPly(d, encoding, props[k].first, values[k]);
    endItem(d, encoding);
  }
  putPly(d, encoding, "uint", 0);
  putPly(d, encoding, "uint", 1);
  endItem(d, encoding);
  return h + d;
}

inline std::string makeNpy(const std::string& descr, const std::string& shape,
                           const std::string& data, int version = 1, const char* order = "False") {
  std::string dict =
      "{'descr': '" + descr + "', 'fortran_order': " + order + ", 'shape': " + shape + ", }";
  const std::size_t prefix = version == 1 ? 10 : 12;
  while ((prefix + dict.size() + 1) % 64 != 0) dict += ' ';
  dict += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(version);
  out += '\0';
  if (version == 1) {
    putBinary(out, static_cast<std::uint16_t>(dict.size()), false);
  } else {
    putBinary(out, static_cast<std::uint32_t>(dict.size()), false);
  }
  return out + dict + data;
}

template <typename T>
inline std::string packed(std::initializer_list<double> values, bool bigEndian = false) {
  std::string out;
  for (const double v : values) putBinary(out, static_cast<T>(v), bigEndian);
  return out;
}

const std::string kPlyXyzBinaryHeader =
    "ply\nformat binary_little_endian 1.0\nelement vertex %1\nproperty float x\n"
    "property float y\nproperty float z\nend_header\n";

inline std::string plyBinaryXyz(const std::string& count, int storedPoints) {
  std::string h = QString::fromStdString(kPlyXyzBinaryHeader).arg(count.c_str()).toStdString();
  for (int i = 0; i < storedPoints; ++i) h += packed<float>({1.0 * i, 2.0, 3.0});
  return h;
}

inline std::string pcdHeader(const std::string& fields, const std::string& size,
                             const std::string& type, const std::string& count,
                             const std::string& width, const std::string& height,
                             const std::string& data) {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " +
         size + "\nTYPE " + type + "\nCOUNT " + count + "\nWIDTH " + width + "\nHEIGHT " + height +
         "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(std::stoull(width) * std::stoull(height)) + "\nDATA " + data + "\n";
}

inline std::string pcdXyz(const std::string& width, const std::string& data) {
  return pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", width, "1", data);
}

}  // namespace cloud_io_samples
