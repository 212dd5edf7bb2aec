#include "parity_support.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "npy_tensor.hpp"

namespace pare::test {

std::filesystem::path parityDir() { return sharedRoot() / "fixtures" / "parity"; }

torch::Tensor fixture(const std::string& rel) {
  torch::Tensor t = learned::loadNpyTensor(parityDir() / rel);
  if (t.scalar_type() == torch::kInt32) return t.to(torch::kLong);
  if (t.scalar_type() == torch::kUInt8) return t.to(torch::kBool);
  return t;
}

namespace {

/// key -> file from a weights/index.json ({"key": {"shape": [...], "dtype": "...", "file":
/// "..."}}).
std::map<std::string, std::string> readWeightsIndex(const std::filesystem::path& indexFile) {
  std::ifstream in(indexFile);
  if (!in) throw std::runtime_error("cannot open " + indexFile.string());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::map<std::string, std::string> out;
  const std::regex entry(R"re("([^"]+)"\s*:\s*\{[^{}]*?"file"\s*:\s*"([^"]+)")re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), entry);
       it != std::sregex_iterator(); ++it) {
    out[(*it)[1].str()] = (*it)[2].str();
  }
  return out;
}

}  // namespace

void loadFixtureWeights(torch::nn::Module& module, const std::filesystem::path& folder,
                        const std::string& prefix) {
  const auto index = readWeightsIndex(folder / "weights" / "index.json");
  torch::NoGradGuard noGrad;
  const auto assign = [&](const std::string& name, torch::Tensor& target) {
    const auto it = index.find(prefix + name);
    if (it == index.end()) throw std::runtime_error("fixture weights lack key " + prefix + name);
    torch::Tensor value = learned::loadNpyTensor(folder / it->second);
    // The fixtures store 0-d tensors (BatchNorm's num_batches_tracked) as shape (1,), like the
    // library's importer reads them.
    if (target.dim() == 0 && value.dim() == 1 && value.numel() == 1) value = value.reshape({});
    if (value.sizes() != target.sizes()) {
      std::ostringstream msg;
      msg << "shape mismatch for " << prefix << name << ": module " << target.sizes()
          << ", fixture " << value.sizes();
      throw std::runtime_error(msg.str());
    }
    target.copy_(value.to(target.scalar_type()));
  };
  for (auto& p : module.named_parameters(true)) assign(p.key(), p.value());
  for (auto& b : module.named_buffers(true)) assign(b.key(), b.value());
}

double maxAbsDiff(const torch::Tensor& a, const torch::Tensor& b) {
  if (a.sizes() != b.sizes()) return std::numeric_limits<double>::infinity();
  if (a.numel() == 0) return 0.0;
  return (a.to(torch::kDouble) - b.to(torch::kDouble)).abs().max().item<double>();
}

std::string describeDiff(const torch::Tensor& actual, const torch::Tensor& expected) {
  std::ostringstream s;
  s << "shape " << actual.sizes() << " vs " << expected.sizes();
  if (actual.sizes() == expected.sizes() && actual.numel() > 0) {
    const torch::Tensor d =
        (actual.to(torch::kDouble) - expected.to(torch::kDouble)).abs().flatten();
    const auto idx = d.argmax().item<int64_t>();
    s << ", max |diff| " << d[idx].item<double>() << " at flat index " << idx << " (actual "
      << actual.flatten()[idx].item<double>() << ", expected "
      << expected.flatten()[idx].item<double>() << ")";
  }
  return s.str();
}

torch::Tensor cloudRows(const torch::Tensor& stacked, const torch::Tensor& lengths, bool ref) {
  const int64_t nRef = lengths[0].item<int64_t>();
  return ref ? stacked.narrow(0, 0, nRef) : stacked.narrow(0, nRef, lengths[1].item<int64_t>());
}

torch::Tensor padded(const torch::Tensor& t) {
  std::vector<int64_t> shape(t.sizes().begin(), t.sizes().end());
  shape[0] = 1;
  return torch::cat({t, torch::zeros(shape, t.options())}, 0);
}

torch::Tensor gatherPaddedRows(const torch::Tensor& paddedRows, const torch::Tensor& indices) {
  std::vector<int64_t> shape = {indices.size(0), indices.size(1)};
  for (int64_t d = 1; d < paddedRows.dim(); ++d) shape.push_back(paddedRows.size(d));
  return paddedRows.index_select(0, indices.reshape({-1})).reshape(shape);
}

std::string finiteDifferenceMismatch(const std::function<torch::Tensor()>& objective,
                                     const std::vector<torch::Tensor>& inputs,
                                     const std::vector<torch::Tensor>& analytic,
                                     const std::function<std::vector<int64_t>(int64_t)>& entries,
                                     double h, double tol, int& checked) {
  torch::NoGradGuard noGrad;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    torch::Tensor flat = inputs[i].view({-1});
    for (const int64_t j : entries(flat.numel())) {
      const double x0 = flat[j].item<double>();
      flat[j] = x0 + h;
      const double up = objective().item<double>();
      flat[j] = x0 - h;
      const double down = objective().item<double>();
      flat[j] = x0;
      const double numeric = (up - down) / (2 * h),
                   exact = analytic[i].view({-1})[j].item<double>();
      ++checked;
      if (!(std::abs(numeric - exact) <= tol * std::max(1.0, std::abs(numeric)))) {
        return "input " + std::to_string(i) + " entry " + std::to_string(j) + ": analytic " +
               std::to_string(exact) + ", numeric " + std::to_string(numeric);
      }
    }
  }
  return "";
}

}  // namespace pare::test
