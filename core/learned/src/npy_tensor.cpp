#include "npy_tensor.hpp"

#include <pare/error.hpp>
#include <pare/io/npy.hpp>

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace pare::learned {
namespace {

torch::Dtype dtypeOf(const io::NpyLayout& h, const std::filesystem::path& file) {
  const auto is = [&h](char kind, std::size_t size) {
    return h.kind == kind && h.itemSize == size;
  };
  if (is('f', 4)) return torch::kFloat32;
  if (is('f', 8)) return torch::kFloat64;
  if (is('i', 4)) return torch::kInt32;
  if (is('i', 8)) return torch::kInt64;
  if (is('u', 1)) return torch::kUInt8;
  if (is('b', 1)) return torch::kBool;
  throw IoError(file, std::string("unsupported npy dtype for a tensor: kind '") + h.kind + "', " +
                          std::to_string(h.itemSize) + " bytes (need f4, f8, i4, i8, u1 or b1)");
}

}  // namespace

torch::Tensor loadNpyTensor(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file, "cannot open file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const io::NpyLayout h = io::parseNpyLayout(file, bytes);
  if (h.swap) throw IoError(file, "big-endian npy arrays are not supported as tensors");
  const torch::Dtype dtype = dtypeOf(h, file);
  std::vector<int64_t> shape(h.shape.begin(), h.shape.end());
  torch::Tensor t = torch::empty(shape, torch::TensorOptions().dtype(dtype));
  std::memcpy(t.data_ptr(), bytes.data() + h.dataOffset,
              static_cast<std::size_t>(t.numel()) * h.itemSize);
  return t;
}

}  // namespace pare::learned
