// Model creation, our weights format (save/load), reference-weights import, parameter counts.
#include <pare/error.hpp>

#include <torch/serialize.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "npy_tensor.hpp"
#include "parenet_model.hpp"

namespace pare {
namespace {

constexpr const char* kFormatTag = "pare-workbench parenet weights";
/// 2 adds "pare.checksum" (version 1 files, without it, still load).
constexpr int kFormatVersion = 2;

/// A torch error's message without the C++ backtrace torch appends, on one line.
std::string messageOf(const std::exception& e) {
  const auto* torchError = dynamic_cast<const c10::Error*>(&e);
  std::string m = torchError ? torchError->what_without_backtrace() : e.what();
  if (const auto newline = m.find('\n'); newline != std::string::npos) m.resize(newline);
  return m;
}

/// FNV-1a (64 bit) over the config text and every tensor's key, shape and bytes, in the model's
/// order: a flipped byte anywhere in the weights changes it.
std::string modelChecksum(const std::string& configText, learned::ParenetNetImpl& net);

/// Every config field that changes the network or its behaviour, as "key=value" lines.
// (clang-format 14 reflows this list differently on every run.)
// clang-format off
#define PARE_CONFIG_FIELDS(X) \
  X(initVoxelSize) \
  X(voxelRatio) \
  X(numNeighbors) \
  X(numKernels) \
  X(outputDim) \
  X(transformerInputDim) \
  X(transformerHiddenDim) \
  X(transformerOutputDim) \
  X(numHeads) \
  X(sigmaD) \
  X(sigmaA) \
  X(angleK) \
  X(numPointsInPatch) \
  X(numCorrespondences) \
  X(fineTopK) \
  X(confidenceThreshold) \
  X(numHypotheses) \
  X(acceptanceRadius) \
  X(numRefinementSteps) \
  X(gtMatchingRadius) \
  X(evalInlierRadius)
// clang-format on

std::string serializeConfig(const ParenetConfig& c) {
  std::ostringstream s;
  s.precision(17);
  s << "name=" << c.name << "\n";
#define X(f) s << #f << "=" << c.f << "\n";
  PARE_CONFIG_FIELDS(X)
#undef X
  return s.str();
}

ParenetConfig parseConfig(const std::string& text, const std::filesystem::path& file) {
  std::map<std::string, std::string> kv;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  ParenetConfig c;
  try {
    c = parenetConfigByName(kv.at("name"));
#define X(f) c.f = static_cast<decltype(c.f)>(std::stod(kv.at(#f)));
    PARE_CONFIG_FIELDS(X)
#undef X
  } catch (const std::exception& e) {
    throw ModelLoadError(file,
                         std::string("model config is incomplete or invalid (") + e.what() + ")");
  }
  return c;
}

template <typename Fn>
void forEachTensor(learned::ParenetNetImpl& net, Fn&& fn) {
  for (auto& p : net.named_parameters(true)) fn(p.key(), p.value(), false);
  for (auto& b : net.named_buffers(true)) fn(b.key(), b.value(), true);
}

std::string modelChecksum(const std::string& configText, learned::ParenetNetImpl& net) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  mix(configText.data(), configText.size());
  forEachTensor(net, [&](const std::string& key, torch::Tensor& t, bool) {
    mix(key.data(), key.size());
    for (const auto d : t.sizes()) mix(&d, sizeof d);
    const torch::Tensor c = t.contiguous();
    mix(c.data_ptr(), static_cast<std::size_t>(c.numel()) * c.element_size());
  });
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

void assignChecked(const std::string& key, torch::Tensor& target, torch::Tensor value,
                   const std::filesystem::path& file) {
  // Scalars (BatchNorm's num_batches_tracked) are stored as shape (1,) by some exporters.
  if (target.dim() == 0 && value.numel() == 1) value = value.reshape({});
  if (value.sizes() != target.sizes()) {
    std::ostringstream m;
    m << "tensor '" << key << "' has shape " << value.sizes() << ", the model expects "
      << target.sizes();
    throw ModelLoadError(file, m.str());
  }
  torch::NoGradGuard g;
  target.copy_(value.to(target.scalar_type()));
}

}  // namespace

std::shared_ptr<ParenetModel> makeParenetModel(const ParenetConfig& config, std::uint64_t seed) {
  if (const auto p = validate(config); !p.empty())
    throw InvalidInput("PARE-Net config: " + p.front());
  torch::manual_seed(seed);
  return std::make_shared<ParenetModel>(config);
}

const ParenetConfig& modelConfig(const ParenetModel& model) { return model.net->config; }

void saveParenetModel(const ParenetModel& model, const std::filesystem::path& file) {
  torch::serialize::OutputArchive archive;
  archive.write("pare.format", c10::IValue(std::string(kFormatTag)));
  archive.write("pare.version", c10::IValue(static_cast<int64_t>(kFormatVersion)));
  const std::string configText = serializeConfig(model.net->config);
  archive.write("pare.config", c10::IValue(configText));
  archive.write("pare.checksum", c10::IValue(modelChecksum(configText, *model.net)));
  forEachTensor(*model.net, [&](const std::string& key, torch::Tensor& t, bool buffer) {
    archive.write(key, t, buffer);
  });
  const std::filesystem::path tmp = file.string() + ".tmp-save";
  try {
    archive.save_to(tmp.string());
    std::filesystem::rename(tmp, file);
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw IoError(file, "cannot write model: " + messageOf(e));
  }
}

bool isParenetModelFile(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return false;
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(file.string());
    c10::IValue tag;
    return archive.try_read("pare.format", tag) && tag.isString() &&
           tag.toStringRef() == kFormatTag;
  } catch (const std::exception&) {
    return false;
  }
}

std::shared_ptr<ParenetModel> loadParenetModel(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) throw ModelLoadError(file, "model file not found");
  torch::serialize::InputArchive archive;
  c10::IValue tag, version, configText, checksum;
  try {
    archive.load_from(file.string());
    if (!archive.try_read("pare.format", tag) || !tag.isString() ||
        tag.toStringRef() != kFormatTag) {
      throw ModelLoadError(file,
                           "not a PARE Workbench PARE-Net model (use `pare convert-weights` for "
                           "reference checkpoints)");
    }
    archive.read("pare.version", version);
    archive.read("pare.config", configText);
    if (!version.isInt() || !configText.isString())
      throw ModelLoadError(file, "corrupt model header");
    if (version.toInt() < 1 || version.toInt() > kFormatVersion) {
      throw ModelLoadError(file, "model format version " + std::to_string(version.toInt()) +
                                     ", this build reads 1 to " + std::to_string(kFormatVersion));
    }
    if (version.toInt() >= 2 &&
        (!archive.try_read("pare.checksum", checksum) || !checksum.isString())) {
      throw ModelLoadError(file, "model file lacks its checksum: it is damaged");
    }
  } catch (const ModelLoadError&) {
    throw;
  } catch (const std::exception& e) {
    throw ModelLoadError(file, "corrupt or unreadable model file (" + messageOf(e) + ")");
  }
  const ParenetConfig config = parseConfig(configText.toStringRef(), file);
  if (const auto problems = validate(config); !problems.empty()) {
    throw ModelLoadError(file, "the model's stored settings are invalid (" + problems.front() +
                                   "): the file is damaged or edited");
  }
  auto model = std::make_shared<ParenetModel>(config);
  try {
    forEachTensor(*model->net, [&](const std::string& key, torch::Tensor& t, bool buffer) {
      torch::Tensor value;
      if (!archive.try_read(key, value, buffer))
        throw ModelLoadError(file, "model lacks tensor '" + key + "'");
      assignChecked(key, t, value, file);
      if (t.is_floating_point() && !torch::isfinite(t).all().item<bool>()) {
        throw ModelLoadError(file,
                             "tensor '" + key + "' holds NaN or Inf values: the file is damaged");
      }
    });
  } catch (const ModelLoadError&) {
    throw;
  } catch (const std::exception& e) {
    throw ModelLoadError(file, "corrupt or unreadable model file (" + messageOf(e) + ")");
  }
  if (version.toInt() >= 2 &&
      checksum.toStringRef() != modelChecksum(configText.toStringRef(), *model->net)) {
    throw ModelLoadError(file, "checksum mismatch: the weights are damaged (copy the file again)");
  }
  model->net->eval();
  model->file = file;
  return model;
}

namespace {

std::map<std::string, std::filesystem::path> referenceNpyFiles(const std::filesystem::path& dir) {
  std::map<std::string, std::filesystem::path> files;
  const auto index = dir / "weights" / "index.json";
  if (std::filesystem::exists(index)) {
    std::ifstream in(index);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    const std::regex entry(R"re("([^"]+)"\s*:\s*\{[^{}]*?"file"\s*:\s*"([^"]+)")re");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), entry);
         it != std::sregex_iterator(); ++it) {
      files[(*it)[1].str()] = dir / (*it)[2].str();
    }
    return files;
  }
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".npy") files[e.path().stem().string()] = e.path();
  }
  return files;
}

std::map<std::string, torch::Tensor> referenceCheckpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  c10::IValue value;
  try {
    value = torch::pickle_load(bytes);
  } catch (const std::exception& e) {
    throw ModelLoadError(file, "not a readable PyTorch checkpoint (" + messageOf(e) + ")");
  }
  if (!value.isGenericDict()) throw ModelLoadError(file, "checkpoint is not a dict");
  for (const char* nested : {"model", "state_dict"}) {
    for (const auto& item : value.toGenericDict()) {
      if (item.key().isString() && item.key().toStringRef() == nested &&
          item.value().isGenericDict()) {
        value = item.value();
      }
    }
  }
  std::map<std::string, torch::Tensor> out;
  for (const auto& item : value.toGenericDict()) {
    if (item.key().isString() && item.value().isTensor()) {
      std::string key = item.key().toStringRef();
      if (key.rfind("module.", 0) == 0) key = key.substr(7);  // DataParallel prefix
      out[key] = item.value().toTensor();
    }
  }
  return out;
}

}  // namespace

std::shared_ptr<ParenetModel> importReferenceWeights(const std::filesystem::path& source,
                                                     const ParenetConfig& config) {
  if (!std::filesystem::exists(source)) throw ModelLoadError(source, "not found");
  auto model = std::make_shared<ParenetModel>(config);
  std::size_t used = 0, available = 0;
  if (std::filesystem::is_directory(source)) {
    const auto files = referenceNpyFiles(source);
    available = files.size();
    forEachTensor(*model->net, [&](const std::string& key, torch::Tensor& t, bool) {
      const auto it = files.find(key);
      if (it == files.end()) throw ModelLoadError(source, "reference weights lack '" + key + "'");
      assignChecked(key, t, learned::loadNpyTensor(it->second), it->second);
      ++used;
    });
  } else {
    const auto tensors = referenceCheckpoint(source);
    available = tensors.size();
    forEachTensor(*model->net, [&](const std::string& key, torch::Tensor& t, bool) {
      const auto it = tensors.find(key);
      if (it == tensors.end()) throw ModelLoadError(source, "checkpoint lacks '" + key + "'");
      assignChecked(key, t, it->second, source);
      ++used;
    });
  }
  if (used != available) {
    throw ModelLoadError(source, std::to_string(available - used) +
                                     " reference tensors have no place in the " + config.name +
                                     " model (wrong config?)");
  }
  model->net->eval();
  return model;
}

std::vector<ModuleParameterCount> parameterCounts(const ParenetModel& model) {
  std::vector<ModuleParameterCount> out;
  for (const auto& p : model.net->named_parameters(true)) {
    // Group by the first two name components: "backbone.encoder2_1", "transformer.in_proj", ...
    const std::string& key = p.key();
    const auto a = key.find('.');
    const auto b = a == std::string::npos ? a : key.find('.', a + 1);
    std::string module = key.substr(0, b);
    if (module.rfind("transformer.transformer", 0) == 0) {  // one row per attention layer
      const auto c = key.find('.', key.find("layers.") + 7);
      module = key.substr(0, c);
    }
    if (out.empty() || out.back().module != module) out.push_back({module, 0});
    out.back().count += p.value().numel();
  }
  return out;
}

std::int64_t totalParameterCount(const ParenetModel& model) {
  std::int64_t total = 0;
  for (const auto& m : parameterCounts(model)) total += m.count;
  return total;
}

}  // namespace pare
