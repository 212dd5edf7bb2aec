#include "correlation_net.hpp"

#include <pare/error.hpp>

#include <cmath>

namespace pare::learned {

CorrelationNetImpl::CorrelationNetImpl(int64_t kernels) : kernels_(kernels) {
  vn_layer = register_module("vn_layer", VNLinearLeakyReLU(3, 2 * kernels));
  mlp_convs_hidden = register_module("mlp_convs_hidden", torch::nn::ModuleList());
  mlp_convs_hidden->push_back(
      torch::nn::Conv1d(torch::nn::Conv1dOptions(2 * kernels, kernels, 1).bias(false)));
  mlp_convs_hidden->push_back(
      torch::nn::Conv1d(torch::nn::Conv1dOptions(kernels, kernels, 1).bias(true)));
  mlp_bns_hidden = register_module("mlp_bns_hidden", torch::nn::ModuleList());
  mlp_bns_hidden->push_back(torch::nn::BatchNorm1d(kernels));
}

torch::Tensor CorrelationNetImpl::forward(const torch::Tensor& descriptors) {
  if (descriptors.dim() != 4 || descriptors.size(1) != 3 || descriptors.size(2) != 3) {
    throw InvalidInput("CorrelationNet expects descriptors [N, 3, 3, K]");
  }
  const int64_t n = descriptors.size(0);
  const int64_t k = descriptors.size(3);
  // [N, C, 3, K] -> [N, K, 3, C] -> [N*K, 3, 3]
  const torch::Tensor edges = descriptors.permute({0, 3, 2, 1}).reshape({n * k, 3, 3});
  return scoresCl(edges).view({n, k, kernels_}).permute({0, 2, 1});
}

torch::Tensor CorrelationNetImpl::scoresCl(const torch::Tensor& descriptors) {
  const torch::Tensor a = vnNormCl(vn_layer->forwardCl(descriptors));  // [M, 2k] invariant
  const auto& conv0 = mlp_convs_hidden[0]->as<torch::nn::Conv1d>()->weight;
  const auto* conv1 = mlp_convs_hidden[1]->as<torch::nn::Conv1d>();
  torch::Tensor hidden = torch::matmul(a, conv0.squeeze(-1).t());
  hidden = torch::relu(mlp_bns_hidden[0]->as<torch::nn::BatchNorm1d>()->forward(hidden));
  const torch::Tensor logits = torch::addmm(conv1->bias, hidden, conv1->weight.squeeze(-1).t());
  return torch::softmax(logits, 1);
}

CorrelationWeights CorrelationNetImpl::foldedWeights() const {
  if (kernels_ != kCorrKernels) throw InvalidInput("fused PARE-Conv kernels need 4 shadow kernels");
  torch::NoGradGuard noGrad;
  CorrelationWeights w{};
  const auto f32 = [](const torch::Tensor& t) { return t.detach().to(torch::kFloat).contiguous(); };
  const torch::Tensor feat = f32(vn_layer->map_to_feat->weight);  // [8, 3]
  const torch::Tensor dir = f32(vn_layer->map_to_dir->weight);
  const torch::Tensor hid =
      f32(mlp_convs_hidden->at<torch::nn::Conv1dImpl>(0).weight.squeeze(-1));  // [4, 8]
  const auto& conv1 = mlp_convs_hidden->at<torch::nn::Conv1dImpl>(1);
  const torch::Tensor out = f32(conv1.weight.squeeze(-1));  // [4, 4]
  const torch::Tensor outBias = f32(conv1.bias);
  const auto& bn = mlp_bns_hidden->at<torch::nn::BatchNorm1dImpl>(0);
  const torch::Tensor mean = bn.running_mean.to(torch::kDouble);
  const torch::Tensor var = bn.running_var.to(torch::kDouble);
  const torch::Tensor gamma = bn.weight.detach().to(torch::kDouble);
  const torch::Tensor beta = bn.bias.detach().to(torch::kDouble);
  const double eps = bn.options.eps();
  for (int c = 0; c < 3; ++c) {
    for (int o = 0; o < kCorrHidden; ++o) {
      w.feat[c][o] = feat[o][c].item<float>();
      w.dir[c][o] = dir[o][c].item<float>();
    }
  }
  for (int k = 0; k < kCorrKernels; ++k) {
    for (int c = 0; c < kCorrHidden; ++c) w.hidden[c][k] = hid[k][c].item<float>();
    for (int c = 0; c < kCorrKernels; ++c) w.out[c][k] = out[k][c].item<float>();
    w.outBias[k] = outBias[k].item<float>();
    const double scale = gamma[k].item<double>() / std::sqrt(var[k].item<double>() + eps);
    w.bnScale[k] = static_cast<float>(scale);
    w.bnShift[k] = static_cast<float>(beta[k].item<double>() - mean[k].item<double>() * scale);
  }
  return w;
}

torch::Tensor localDescriptorsCl(const torch::Tensor& queries, const torch::Tensor& support,
                                 const torch::Tensor& neighbors) {
  const int64_t nq = neighbors.size(0);
  const int64_t k = neighbors.size(1);
  const torch::Tensor rel = support.index_select(0, neighbors.reshape({-1})).view({nq, k, 3}) -
                            queries.unsqueeze(1);  // [Nq, K, 3]
  const torch::Tensor centre = rel.mean(1, /*keepdim=*/true).expand_as(rel);
  const torch::Tensor cross = torch::cross(rel, centre, /*dim=*/2);
  return torch::stack({rel, centre, cross}, 3);  // [Nq, K, xyz, channel]
}

}  // namespace pare::learned
