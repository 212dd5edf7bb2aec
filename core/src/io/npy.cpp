// NumPy .npy reading (format versions 1, 2 and 3) and N x 3 point clouds stored in it.

#include <pare/io/cloud_io.hpp>
#include <pare/io/npy.hpp>

#include <cstring>
#include <limits>

#include "byte_order.hpp"
#include "cloud_builder.hpp"
#include "text_input.hpp"

namespace pare::io {

namespace {

using namespace detail;
namespace fs = std::filesystem;

using NpyHeader = NpyLayout;

/// The text after `'key':` in the header dict, or an empty view.
std::string_view dictValue(std::string_view dict, std::string_view key) {
  for (const char quote : {'\'', '"'}) {
    const std::string quotedKey = quote + std::string(key) + quote;
    const std::size_t at = dict.find(quotedKey);
    if (at == std::string_view::npos) continue;
    std::string_view rest = trim(dict.substr(at + quotedKey.size()));
    if (rest.empty() || rest.front() != ':') return {};
    return trim(rest.substr(1));
  }
  return {};
}

void parseDescr(const fs::path& file, std::string_view value, NpyHeader& h) {
  if (value.size() < 2 || (value.front() != '\'' && value.front() != '"')) {
    throw IoError(file, "unsupported .npy dtype (structured or missing 'descr')");
  }
  const std::size_t close = value.find(value.front(), 1);
  const std::string_view descr = value.substr(1, close == std::string_view::npos ? 0 : close - 1);
  std::uint64_t size = 0;
  const bool ok = descr.size() >= 3 &&
                  std::string_view("<>|=").find(descr[0]) != std::string_view::npos &&
                  std::string_view("fiub").find(descr[1]) != std::string_view::npos &&
                  parseUnsigned(descr.substr(2), size);
  const bool okSize =
      descr.size() >= 3 && (descr[1] == 'f'   ? (size == 4 || size == 8)
                            : descr[1] == 'b' ? size == 1
                                              : (size == 1 || size == 2 || size == 4 || size == 8));
  if (!ok || !okSize)
    throw IoError(file, "unsupported .npy dtype " + detail::quoted(descr) + " (need <f4 or <f8)");
  h.kind = descr[1];
  h.itemSize = static_cast<std::size_t>(size);
  // '|' (not applicable) and '=' (native) need no swap.
  const bool big = descr[0] == '>';
  const bool little = descr[0] == '<';
  h.swap = size > 1 && ((big && hostIsLittleEndian()) || (little && !hostIsLittleEndian()));
}

void parseShape(const fs::path& file, std::string_view value, NpyHeader& h) {
  if (value.empty() || value.front() != '(') throw IoError(file, "malformed .npy header (shape)");
  const std::size_t close = value.find(')');
  if (close == std::string_view::npos) throw IoError(file, "malformed .npy header (shape)");
  std::string_view inner = value.substr(1, close - 1);
  while (!inner.empty()) {
    const std::size_t comma = inner.find(',');
    const std::string_view item = trim(inner.substr(0, comma));
    std::uint64_t n = 0;
    if (!item.empty()) {
      if (!parseUnsigned(item, n)) throw IoError(file, "malformed .npy header (shape)");
      h.shape.push_back(static_cast<std::size_t>(n));
    }
    if (comma == std::string_view::npos) break;
    inner.remove_prefix(comma + 1);
  }
}

NpyHeader parseNpyHeader(const fs::path& file, std::string_view dict) {
  NpyHeader h;
  parseDescr(file, dictValue(dict, "descr"), h);
  const std::string_view order = dictValue(dict, "fortran_order");
  if (order.substr(0, 4) == "True") {
    throw IoError(file, "Fortran-order .npy arrays are not supported (need C order)");
  } else if (order.substr(0, 5) != "False") {
    throw IoError(file, "malformed .npy header (fortran_order)");
  }
  parseShape(file, dictValue(dict, "shape"), h);
  return h;
}

double npyValue(const char* p, const NpyHeader& h) {
  const bool s = h.swap;
  if (h.kind == 'f') return h.itemSize == 4 ? loadValue<float>(p, s) : loadValue<double>(p, s);
  const bool u = h.kind == 'u';
  switch (h.itemSize) {
    case 1:
      return u ? static_cast<double>(loadValue<std::uint8_t>(p, false))
               : static_cast<double>(loadValue<std::int8_t>(p, false));
    case 2:
      return u ? static_cast<double>(loadValue<std::uint16_t>(p, s))
               : static_cast<double>(loadValue<std::int16_t>(p, s));
    case 4:
      return u ? static_cast<double>(loadValue<std::uint32_t>(p, s))
               : static_cast<double>(loadValue<std::int32_t>(p, s));
    default:
      return u ? static_cast<double>(loadValue<std::uint64_t>(p, s))
               : static_cast<double>(loadValue<std::int64_t>(p, s));
  }
}

std::string shapeText(const std::vector<std::size_t>& shape) {
  std::string s = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

}  // namespace

NpyLayout parseNpyLayout(const fs::path& file, std::string_view bytes) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) {
    throw IoError(file, "not a .npy file (bad magic)");
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  if (major < 1 || major > 3)
    throw IoError(file, "unsupported .npy version " + std::to_string(major));
  const std::size_t lengthBytes = major == 1 ? 2 : 4;
  if (bytes.size() < 8 + lengthBytes) throw IoError(file, "truncated .npy header");
  const std::size_t headerLength =
      major == 1 ? loadValue<std::uint16_t>(bytes.data() + 8, !hostIsLittleEndian())
                 : loadValue<std::uint32_t>(bytes.data() + 8, !hostIsLittleEndian());
  const std::size_t dataOffset = 8 + lengthBytes + headerLength;
  if (headerLength > bytes.size() || dataOffset > bytes.size())
    throw IoError(file, "truncated .npy header");
  NpyLayout h = parseNpyHeader(file, bytes.substr(8 + lengthBytes, headerLength));
  h.dataOffset = dataOffset;
  std::size_t count = 1;
  for (const std::size_t n : h.shape) {
    const bool overflows = n != 0 && count > std::numeric_limits<std::size_t>::max() / n;
    count = overflows ? std::numeric_limits<std::size_t>::max() : count * n;
  }
  const std::size_t avail = bytes.size() - dataOffset;
  if (count > avail / h.itemSize) {
    throw IoError(file, "truncated data: shape " + shapeText(h.shape) + " needs more than the " +
                            std::to_string(avail) + " bytes that follow the header");
  }
  return h;
}

NpyArray readNpy(const fs::path& file) {
  const std::string bytes = readFileBytes(file);
  const NpyLayout h = parseNpyLayout(file, bytes);
  if (h.shape.empty()) throw IoError(file, "0-dimensional .npy array (need 1-D or 2-D)");
  if (h.shape.size() > 2) {
    throw IoError(file, "unsupported .npy array with " + std::to_string(h.shape.size()) +
                            " dimensions (need 1-D or 2-D)");
  }
  std::size_t count = 1;
  for (const std::size_t n : h.shape) count *= n;
  NpyArray array;
  array.shape = h.shape;
  array.kind = h.kind == 'b' ? 'u' : h.kind;
  array.data.resize(count);
  const char* p = bytes.data() + h.dataOffset;
  for (std::size_t i = 0; i < count; ++i) array.data[i] = npyValue(p + i * h.itemSize, h);
  return array;
}

std::string encodeNpyFloat64(const double* values, std::size_t rows, std::size_t cols) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n' is a multiple of 64 bytes.
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  out += header;
  for (std::size_t i = 0; i < rows * cols; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, &values[i], sizeof bits);
    for (int b = 0; b < 8; ++b) out += static_cast<char>((bits >> (8 * b)) & 0xff);
  }
  return out;
}

PointCloud readNpyCloud(const fs::path& file) {
  const NpyArray array = readNpy(file);
  if (array.kind != 'f') {
    throw IoError(file, std::string("integer coordinates (dtype kind '") + array.kind +
                            "'): a cloud must be float32 or float64 metres; convert it with numpy "
                            "(e.g. points.astype('<f4') / 1000 for millimetres)");
  }
  if (array.shape.size() != 2 || array.shape[1] < 3) {
    throw IoError(file,
                  "expected an N x 3 (or N x >=3) array, got shape " + shapeText(array.shape));
  }
  const std::size_t n = array.shape[0];
  const std::size_t cols = array.shape[1];
  PointCloud cloud;
  cloud.points.resize(n);
  if (n > 0) cloud.origin = originFor(Eigen::Vector3d(array.data[0], array.data[1], array.data[2]));
  for (std::size_t i = 0; i < n; ++i) {
    const double* row = array.data.data() + i * cols;
    cloud.points[i] = (Eigen::Vector3d(row[0], row[1], row[2]) - cloud.origin).cast<float>();
  }
  checkCloud(file, cloud);
  return cloud;
}

}  // namespace pare::io
