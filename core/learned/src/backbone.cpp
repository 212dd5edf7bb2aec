#include "backbone.hpp"

#include <pare/error.hpp>

#include <chrono>
#include <map>

namespace pare::learned {

namespace {

constexpr int64_t kInitDim = 96;  // backbone.init_dim: stage widths 32/64, 128, 256

void require(bool ok, const std::string& what) {
  if (!ok) throw InvalidInput("PARE-Net backbone: " + what);
}

void checkTable(const torch::Tensor& t, int64_t rows, int64_t cols, const std::string& name) {
  require(t.defined() && t.dim() == 2 && t.size(0) == rows &&
              (cols < 0 ? t.size(1) > 0 : t.size(1) == cols),
          name + " has the wrong shape");
}

void checkPyramid(const PyramidTensors& p) {
  for (int l = 0; l < 4; ++l) {
    require(p.points[l].defined() && p.points[l].dim() == 2 && p.points[l].size(1) == 3,
            "points[" + std::to_string(l) + "] must be [N, 3]");
  }
  for (int l = 1; l <= 3; ++l) {
    checkTable(p.neighbors[l - 1], p.points[l].size(0), -1,
               "neighbors[" + std::to_string(l - 1) + "]");
    checkTable(p.subsampling[l - 1], p.points[l].size(0), -1,
               "subsampling[" + std::to_string(l - 1) + "]");
  }
  for (int l = 0; l < 2; ++l) {
    checkTable(p.upsampling[l], p.points[l + 1].size(0), 1,
               "upsampling[" + std::to_string(l) + "]");
  }
}

torch::Tensor channelFirst(const torch::Tensor& cl) { return cl.transpose(1, 2).contiguous(); }

class StageTimer {
public:
  explicit StageTimer(std::vector<std::pair<std::string, double>>& out) : out_(out) {}
  void lap(const std::string& name) {
    const auto now = std::chrono::steady_clock::now();
    out_.emplace_back(name, std::chrono::duration<double>(now - last_).count());
    last_ = now;
  }

private:
  std::vector<std::pair<std::string, double>>& out_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

BackboneImpl::BackboneImpl(const ParenetConfig& config) {
  const int64_t k = config.numKernels;
  const int64_t c1 = kInitDim / 3, c2 = 2 * kInitDim / 3, c3 = 4 * kInitDim / 3,
                c4 = 8 * kInitDim / 3;
  const int64_t fine = config.fineChannels();
  encoder2_1 = register_module("encoder2_1", PareConvBlock(c1, k));
  encoder2_2 = register_module("encoder2_2", PareConvResBlock(c1, c2, true, k));
  encoder2_3 = register_module("encoder2_3", PareConvResBlock(c2, c2, false, k));
  encoder3_1 = register_module("encoder3_1", PareConvResBlock(c2, c3, true, k));
  encoder3_2 = register_module("encoder3_2", PareConvResBlock(c3, c3, false, k));
  encoder3_3 = register_module("encoder3_3", PareConvResBlock(c3, c3, false, k));
  encoder4_1 = register_module("encoder4_1", PareConvResBlock(c3, c4, true, k));
  encoder4_2 = register_module("encoder4_2", PareConvResBlock(c4, c4, false, k));
  encoder4_3 = register_module("encoder4_3", PareConvResBlock(c4, c4, false, k));
  coarse_RI_head = register_module("coarse_RI_head", VNLinear(c4, c4));
  coarse_std_feature = register_module("coarse_std_feature", VNStdFeature(c4));
  decoder3 = register_module("decoder3", VNLinearLeakyReLU(c4 + c3, c3));
  decoder2 = register_module("decoder2", VNLinearLeakyReLU(c3 + c2, fine));
  RI_head = register_module("RI_head", VNLinear(fine, fine));
  RE_head = register_module("RE_head", VNLinear(fine, fine));
  fine_std_feature = register_module("fine_std_feature", VNStdFeature(fine));
  matching_score_proj = register_module("matching_score_proj", torch::nn::Linear(3 * fine, 1));
  for (PareConvBase* block : convBlocks()) block->setQueryChunk(config.queryChunk);
}

std::vector<PareConvBase*> BackboneImpl::convBlocks() {
  return {encoder2_1.get(), encoder2_2.get(), encoder2_3.get(), encoder3_1.get(), encoder3_2.get(),
          encoder3_3.get(), encoder4_1.get(), encoder4_2.get(), encoder4_3.get()};
}

void BackboneImpl::setConvImplementation(ConvImplementation impl) {
  for (PareConvBase* block : convBlocks()) block->setImplementation(impl);
}

BackboneOutput BackboneImpl::forward(const PyramidTensors& pyramid, BackboneTaps* taps) {
  checkPyramid(pyramid);
  timings_.clear();
  const torch::Tensor f1 = encodeStageCl(1, pyramid, {}, taps);
  const torch::Tensor f2 = encodeStageCl(2, pyramid, f1, taps);
  const torch::Tensor f3 = encodeStageCl(3, pyramid, f2, taps);
  return headsCl(pyramid, f1, f2, f3, taps);
}

torch::Tensor BackboneImpl::encodeStageCl(int level, const PyramidTensors& pyramid,
                                          const torch::Tensor& inputCl, BackboneTaps* taps) {
  require(level >= 1 && level <= 3, "encoder level must be 1, 2 or 3");
  const torch::Tensor& query = pyramid.points[level];
  const torch::Tensor& coarser = pyramid.points[level - 1];
  const torch::Tensor& down = pyramid.subsampling[level - 1];
  const torch::Tensor& self = pyramid.neighbors[level - 1];
  const int tap = 3 * (level - 1);
  StageTimer timer(timings_);
  const std::string prefix = "encoder" + std::to_string(level + 1) + "_";
  torch::Tensor x;
  if (level == 1) {
    x = encoder2_1->forwardCl(query, coarser, down);
  } else {
    x = (level == 2 ? encoder3_1 : encoder4_1)->forwardCl(query, coarser, inputCl, down);
  }
  timer.lap(prefix + "1");
  if (taps != nullptr) taps->encoderOut[tap] = channelFirst(x);
  std::array<PareConvResBlock, 2> rest = level == 1   ? std::array{encoder2_2, encoder2_3}
                                         : level == 2 ? std::array{encoder3_2, encoder3_3}
                                                      : std::array{encoder4_2, encoder4_3};
  for (int b = 0; b < 2; ++b) {
    x = rest[b]->forwardCl(query, query, x, self);
    timer.lap(prefix + std::to_string(b + 2));
    if (taps != nullptr) taps->encoderOut[tap + 1 + b] = channelFirst(x);
  }
  return x;
}

BackboneOutput BackboneImpl::headsCl(const PyramidTensors& pyramid, const torch::Tensor& f1Cl,
                                     const torch::Tensor& f2Cl, const torch::Tensor& f3Cl,
                                     BackboneTaps* taps) {
  StageTimer timer(timings_);
  BackboneOutput out;
  out.featsL1 = channelFirst(f1Cl);
  out.featsL2 = channelFirst(f2Cl);
  out.featsL3 = channelFirst(f3Cl);
  // Coarse invariant head.
  const torch::Tensor coarse = coarse_RI_head->forwardCl(f3Cl);
  const VnStdResult coarseStd = coarse_std_feature->forwardCl(coarse);
  out.riFeatsC = coarseStd.xStd.reshape({coarseStd.xStd.size(0), -1});
  timer.lap("coarse_head");
  // Decoder: nearest upsampling, concatenation [upsampled ; skip], one VN block per level.
  const torch::Tensor u2 =
      decoder3->forwardUpsampledCl(f3Cl, pyramid.upsampling[1].select(1, 0), f2Cl);
  const torch::Tensor u1 =
      decoder2->forwardUpsampledCl(u2, pyramid.upsampling[0].select(1, 0), f1Cl);
  timer.lap("decoder");
  // Fine heads.
  const torch::Tensor ri = RI_head->forwardCl(u1);
  const VnStdResult fineStd = fine_std_feature->forwardCl(ri);
  out.riFeatsF = fineStd.xStd.reshape({fineStd.xStd.size(0), -1});
  out.reFeatsF = channelFirst(RE_head->forwardCl(u1));
  const torch::Tensor logits = matching_score_proj->forward(out.riFeatsF);
  out.mScores = torch::sigmoid(logits).squeeze(1);
  timer.lap("fine_heads");
  if (taps != nullptr) {
    taps->coarseRiHeadOut = channelFirst(coarse);
    taps->coarseFrame = coarseStd.frame;
    taps->decoder3Out = channelFirst(u2);
    taps->decoder2Out = channelFirst(u1);
    taps->riHeadOut = channelFirst(ri);
    taps->fineFrame = fineStd.frame;
    taps->matchingLogits = logits;
  }
  return out;
}

std::vector<std::pair<std::string, int64_t>> BackboneImpl::parameterCounts() const {
  std::vector<std::pair<std::string, int64_t>> rows;
  for (const auto& child : named_children())
    rows.emplace_back(child.key(), countParameters(*child.value()));
  return rows;
}

int64_t BackboneImpl::parameterCount(bool includeSaliencyHead) const {
  const int64_t all = countParameters(*this);
  return includeSaliencyHead ? all : all - countParameters(*matching_score_proj);
}

std::string backboneModuleLabel(const std::string& name) {
  static const std::map<std::string, std::string> kLabels = {
      {"encoder2_1", "S1.1 geometric conv (L0->L1)"},
      {"encoder2_2", "S1.2 ResBlock 32->64"},
      {"encoder2_3", "S1.3 ResBlock 64->64"},
      {"encoder3_1", "S2.1 strided ResBlock 64->128"},
      {"encoder3_2", "S2.2 ResBlock 128->128"},
      {"encoder3_3", "S2.3 ResBlock 128->128"},
      {"encoder4_1", "S3.1 strided ResBlock 128->256"},
      {"encoder4_2", "S3.2 ResBlock 256->256"},
      {"encoder4_3", "S3.3 ResBlock 256->256"},
      {"coarse_RI_head", "coarse VN-Linear 256"},
      {"coarse_std_feature", "coarse invariant layer 256"},
      {"decoder3", "decoder 384->128"},
      {"decoder2", "decoder 192->fine"},
      {"RI_head", "RI head (VN-Linear fine)"},
      {"RE_head", "RE head (VN-Linear fine)"},
      {"fine_std_feature", "fine invariant layer"},
      {"matching_score_proj", "saliency head 3*fine->1"}};
  const auto it = kLabels.find(name);
  return it == kLabels.end() ? name : it->second;
}

}  // namespace pare::learned
