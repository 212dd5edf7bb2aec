#include "npy_tensor.hpp"

#include <pare/error.hpp>

#include <cstring>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

namespace pare::learned {
namespace {

struct NpyHeader {
  std::string descr;
  bool fortran = false;
  std::vector<int64_t> shape;
};

std::string between(const std::string& h, const std::string& key, char open, char close) {
  const auto k = h.find("'" + key + "'");
  if (k == std::string::npos) return {};
  const auto a = h.find(open, k + key.size() + 2);
  const auto b = h.find(close, a + 1);
  if (a == std::string::npos || b == std::string::npos) return {};
  return h.substr(a + 1, b - a - 1);
}

NpyHeader parseHeader(const std::string& h, const std::filesystem::path& file) {
  NpyHeader out;
  out.descr = between(h, "descr", '\'', '\'');
  out.fortran = h.find("'fortran_order': True") != std::string::npos;
  const std::string shape = between(h, "shape", '(', ')');
  std::size_t pos = 0;
  while (pos < shape.size()) {
    const auto comma = shape.find(',', pos);
    const std::string tok = shape.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    if (tok.find_first_of("0123456789") != std::string::npos) out.shape.push_back(std::stoll(tok));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (out.descr.empty()) throw IoError(file, "npy header has no descr");
  return out;
}

torch::Dtype dtypeOf(const std::string& descr, const std::filesystem::path& file) {
  if (descr == "<f4") return torch::kFloat32;
  if (descr == "<f8") return torch::kFloat64;
  if (descr == "<i4") return torch::kInt32;
  if (descr == "<i8") return torch::kInt64;
  if (descr == "|u1" || descr == "<u1") return torch::kUInt8;
  if (descr == "|b1") return torch::kBool;
  throw IoError(file, "unsupported npy dtype '" + descr + "'");
}

}  // namespace

torch::Tensor loadNpyTensor(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file, "cannot open file");
  char magic[8] = {};
  in.read(magic, 8);
  if (!in || std::memcmp(magic, "\x93NUMPY", 6) != 0) throw IoError(file, "not an .npy file (bad magic)");
  std::uint32_t headerLen = 0;
  if (magic[6] == 1) {
    std::uint16_t len16 = 0;
    in.read(reinterpret_cast<char*>(&len16), 2);
    headerLen = len16;
  } else {
    in.read(reinterpret_cast<char*>(&headerLen), 4);
  }
  if (!in || headerLen > (1u << 20)) throw IoError(file, "truncated or oversized npy header");
  std::string header(headerLen, '\0');
  in.read(header.data(), headerLen);
  if (!in) throw IoError(file, "truncated npy header");
  const NpyHeader h = parseHeader(header, file);
  if (h.fortran) throw IoError(file, "Fortran-ordered npy arrays are not supported");
  const torch::Dtype dtype = dtypeOf(h.descr, file);
  torch::Tensor t = torch::empty(h.shape, torch::TensorOptions().dtype(dtype));
  const auto bytes = static_cast<std::streamsize>(t.numel() * t.element_size());
  in.read(static_cast<char*>(t.data_ptr()), bytes);
  if (in.gcount() != bytes) {
    throw IoError(file, "truncated npy data: expected " + std::to_string(bytes) + " bytes, got " +
                            std::to_string(in.gcount()));
  }
  return t;
}

}  // namespace pare::learned
