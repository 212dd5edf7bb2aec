// Rigid transform files: 4x4 text, JSON and NPY, validated and re-orthonormalised on reading.

#include <pare/io/atomic_file.hpp>
#include <pare/io/npy.hpp>
#include <pare/io/transform_io.hpp>

#include <Eigen/SVD>

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>

#include "text_input.hpp"

namespace pare::io {

namespace {

using namespace detail;
namespace fs = std::filesystem;

constexpr double kLastRowTolerance = 1e-6;
constexpr double kOrthonormalTolerance = 1e-3;
/// Below this |R^T R - I| the rotation is kept bit for bit (it is as exact as a double allows).
constexpr double kExactTolerance = 1e-12;

std::string number(double v) {
  char buf[40];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

Eigen::Matrix4d fromRowMajor(const double* v) {
  Eigen::Matrix4d matrix;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) matrix(r, c) = v[4 * r + c];
  }
  return matrix;
}

/// Empty when @p matrix is a rigid transform within the tolerances, else what is wrong.
std::string rigidProblem(const Eigen::Matrix4d& matrix) {
  if (!matrix.allFinite()) return "matrix contains NaN or Inf";
  const Eigen::RowVector4d last = matrix.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > kLastRowTolerance) {
    return "last row is not 0 0 0 1 (got " + number(last[0]) + " " + number(last[1]) + " " +
           number(last[2]) + " " + number(last[3]) + ")";
  }
  const Eigen::Matrix3d rotation = matrix.topLeftCorner<3, 3>();
  const double deviation =
      (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (deviation > kOrthonormalTolerance) {
    return "rotation part is not orthonormal (max |R^T R - I| = " + number(deviation) +
           ", tolerance 1e-3): not a rigid transform";
  }
  if (rotation.determinant() <= 0.0)
    return "rotation part has a negative determinant (a reflection)";
  return {};
}

/// @p matrix must pass rigidProblem(). Projects the rotation onto SO(3) unless it already is exact.
Eigen::Isometry3d makeRigid(const Eigen::Matrix4d& matrix) {
  Eigen::Matrix3d rotation = matrix.topLeftCorner<3, 3>();
  const double deviation =
      (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (deviation > kExactTolerance) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(rotation,
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d u = svd.matrixU();
    if ((u * svd.matrixV().transpose()).determinant() < 0.0) u.col(2) = -u.col(2);
    rotation = u * svd.matrixV().transpose();
  }
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = rotation;
  transform.translation() = matrix.topRightCorner<3, 1>();
  return transform;
}

using Json = nlohmann::json;

/// The 16 numbers of a JSON matrix: 4 rows of 4, or 16 numbers. Empty vector when malformed.
std::vector<double> jsonMatrix(const Json& v) {
  std::vector<double> out;
  if (!v.is_array()) return {};
  for (const Json& item : v) {
    if (item.is_number()) {
      out.push_back(item.get<double>());
    } else if (item.is_array() && v.size() == 4 && item.size() == 4) {
      for (const Json& x : item) {
        if (!x.is_number()) return {};
        out.push_back(x.get<double>());
      }
    } else {
      return {};
    }
  }
  return out.size() == 16 ? out : std::vector<double>{};
}

/// A transform file nests two arrays deep; a deeper one is refused before it is built.
constexpr int kMaxJsonDepth = 64;
struct JsonTooDeep {};

std::vector<double> readJsonNumbers(const fs::path& file) {
  Json doc;
  try {
    doc = Json::parse(readFileBytes(file), [](int depth, Json::parse_event_t, Json&) {
      if (depth > kMaxJsonDepth) throw JsonTooDeep{};
      return true;
    });
  } catch (const Json::parse_error& e) {
    // "[json.exception.parse_error.101] parse error at line 1, column 9: ..." -> from "parse
    // error".
    const std::string what = e.what();
    const auto text = what.find("] ");
    throw IoError(file,
                  "invalid JSON: " + (text == std::string::npos ? what : what.substr(text + 2)));
  } catch (const JsonTooDeep&) {
    throw IoError(file,
                  "invalid JSON: nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  }
  const Json* matrix = &doc;
  if (doc.is_object()) {
    matrix = nullptr;
    for (const char* key : {"T_target_source", "transform", "matrix"}) {
      if (const auto it = doc.find(key); !matrix && it != doc.end()) matrix = &*it;
    }
    if (!matrix)
      throw IoError(file, "JSON has no \"T_target_source\", \"transform\" or \"matrix\" key");
  }
  std::vector<double> values = jsonMatrix(*matrix);
  if (values.empty()) {
    throw IoError(file, "JSON matrix must be 4 arrays of 4 numbers or 16 numbers (wrong count)");
  }
  return values;
}

std::vector<double> readTextNumbers(const fs::path& file) {
  const std::string bytes = readFileBytes(file);
  LineReader lines(bytes);
  std::string_view line;
  std::vector<double> values;
  while (lines.next(line)) {
    line = line.substr(0, line.find('#'));
    std::string cleaned(line);
    for (char& c : cleaned) {
      if (c == ',' || c == ';' || c == '[' || c == ']') c = ' ';
    }
    for (const std::string_view word : splitWords(cleaned)) {
      double v = 0.0;
      if (!parseDouble(word, v)) {
        throw IoError(file, "line " + std::to_string(lines.lineNumber()) + ": " +
                                detail::quoted(word) + " is not a number");
      }
      values.push_back(v);
    }
  }
  if (values.size() != 16) {
    throw IoError(file, "expected 16 numbers (a 4x4 matrix, row-major), found " +
                            std::to_string(values.size()));
  }
  return values;
}

std::vector<double> readNpyNumbers(const fs::path& file) {
  const NpyArray array = readNpy(file);
  const bool is4x4 = array.shape.size() == 2 && array.shape[0] == 4 && array.shape[1] == 4;
  const bool is16 = array.shape.size() == 1 && array.shape[0] == 16;
  if (!is4x4 && !is16) throw IoError(file, "expected a 4x4 array (wrong shape or count)");
  return array.data;
}

}  // namespace

Eigen::Isometry3d readTransform(const fs::path& file) {
  const std::string ext = toLower(file.extension().string());
  const std::vector<double> values = ext == ".npy"    ? readNpyNumbers(file)
                                     : ext == ".json" ? readJsonNumbers(file)
                                                      : readTextNumbers(file);
  const Eigen::Matrix4d matrix = fromRowMajor(values.data());
  const std::string problem = rigidProblem(matrix);
  if (!problem.empty()) throw IoError(file, problem);
  return makeRigid(matrix);
}

Eigen::Isometry3d transformFromRowMajor(const double* values16, const std::string& what) {
  const Eigen::Matrix4d matrix = fromRowMajor(values16);
  const std::string problem = rigidProblem(matrix);
  if (!problem.empty()) throw InvalidInput(what + ": " + problem);
  return makeRigid(matrix);
}

std::string formatTransform(const Eigen::Isometry3d& transform) {
  const Eigen::Matrix4d& matrix = transform.matrix();
  std::string out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out += number(matrix(r, c)) + (c < 3 ? " " : "\n");
  }
  return out;
}

void writeTransformText(const fs::path& file, const Eigen::Isometry3d& transform) {
  const std::string text = formatTransform(transform);
  writeFileAtomically(file, [&text](std::ostream& out) { out << text; });
}

namespace {
/// Numbers only, so no escaping: written by hand to keep one matrix row per line.
std::string transformJsonText(const Eigen::Isometry3d& transform) {
  const Eigen::Matrix4d& matrix = transform.matrix();
  std::string text = "{\n  \"T_target_source\": [\n";
  for (int r = 0; r < 4; ++r) {
    text += "    [";
    for (int c = 0; c < 4; ++c) text += number(matrix(r, c)) + (c < 3 ? ", " : "");
    text += r < 3 ? "],\n" : "]\n";
  }
  text += "  ]\n}\n";
  return text;
}
}  // namespace

void writeTransformJson(const fs::path& file, const Eigen::Isometry3d& transform) {
  const std::string text = transformJsonText(transform);
  writeFileAtomically(file, [&text](std::ostream& out) { out << text; });
}

std::string encodeTransform(const fs::path& file, const Eigen::Isometry3d& transform) {
  const std::string ext = toLower(file.extension().string());
  if (ext == ".json") return transformJsonText(transform);
  if (ext == ".npy") {
    double rowMajor[16];
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) rowMajor[4 * r + c] = transform.matrix()(r, c);
    return encodeNpyFloat64(rowMajor, 4, 4);
  }
  return formatTransform(transform);
}

void writeTransform(const fs::path& file, const Eigen::Isometry3d& transform) {
  const std::string bytes = encodeTransform(file, transform);
  writeFileAtomically(file, [&bytes](std::ostream& out) { out << bytes; });
}

}  // namespace pare::io
