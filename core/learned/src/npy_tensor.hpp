#pragma once
// Private: .npy files <-> torch tensors (fixtures and reference-implementation weights).

#include <torch/torch.h>

#include <filesystem>

namespace pare::learned {

/// Loads an .npy file (v1-v3, C order, little-endian `<f4 <f8 <i4 <i8 <u1 |u1 |b1`) as a CPU
/// tensor of the matching dtype (float32, float64, int32, int64, uint8, bool).
/// @throws pare::IoError naming the file: bad magic, unsupported dtype, Fortran order, truncation.
torch::Tensor loadNpyTensor(const std::filesystem::path& file);

}  // namespace pare::learned
