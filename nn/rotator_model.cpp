#include "nn/rotator_model.h"

#include <array>

#include "nn/bilinear.h"
#include "nn/concat.h"
#include "nn/ptn_model.h"
#include "runtime/error.h"

namespace ptn::nn {
namespace {

ChainLayer linear(std::string name, std::uint32_t batch, std::uint32_t in, std::uint32_t out) {
  return {ChainLayer::Linear, std::move(name), {batch, in}, {batch, out}, Activation::Relu, 0, {}};
}

// Three times nearest upsampling by 2 and a 5x5 convolution (pad 2) from `channels[0]` x 8 x 8
// to channels[3] x 64 x 64, ReLU between, `last` at the end.
void add_drawing(LayerChain& chain, Parameters& p, const std::string& name, std::uint32_t batch,
                 std::array<std::uint32_t, 4> channels, Activation last) {
  std::uint32_t size = 8;
  for (std::uint32_t i = 0; i < 3; ++i, size *= 2) {
    const Shape in{batch, channels[i], size, size}, up{batch, channels[i], 2 * size, 2 * size};
    chain.add(p, {ChainLayer::Upsample2x, name + ".up" + std::to_string(i + 1), in, up, Activation::None, 0, {}});
    chain.add(p, {ChainLayer::Conv2d,
                  name + ".conv" + std::to_string(i + 1),
                  up,
                  {batch, channels[i + 1], 2 * size, 2 * size},
                  i == 2 ? last : Activation::Relu,
                  5,
                  {{1, 1}, {2, 2}}});
  }
}

}  // namespace

void RotatorConfig::validate() const {
  ModelConfig{f_dim, batch}.validate();
  if (steps < 1 || steps > 64) throw rt::Error("rotator steps " + std::to_string(steps) + ": must be 1 to 64");
}

RotatorModel::RotatorModel(rt::Context& context, const RotatorConfig& config) : config_(config) {
  config.validate();
  const std::uint32_t B = config.batch, f = config.f_dim, K = config.steps;
  const ModelConfig m{f, B};
  const std::uint32_t fc = m.fc_dim(), z = m.z_dim(), flat = 4 * f * 64;
  // The trunk and identity head are PtnModel's encoder, layer for layer.
  const Conv2dParams enc{{2, 2}, {2, 2}};
  trunk_.add(params_, {ChainLayer::Conv2d, "encoder.conv1", {B, 3, 64, 64}, {B, f, 32, 32}, Activation::Relu, 5, enc});
  trunk_.add(params_,
             {ChainLayer::Conv2d, "encoder.conv2", {B, f, 32, 32}, {B, 2 * f, 16, 16}, Activation::Relu, 5, enc});
  trunk_.add(params_,
             {ChainLayer::Conv2d, "encoder.conv3", {B, 2 * f, 16, 16}, {B, 4 * f, 8, 8}, Activation::Relu, 5, enc});
  trunk_.add(params_, linear("encoder.fc1", B, flat, fc));
  trunk_.add(params_, linear("encoder.fc2", B, fc, fc));
  identity_.add(params_, linear("encoder.identity", B, fc, z));
  viewpoint_.add(params_, linear("encoder.viewpoint", B, fc, z));
  params_.add("rotator.weight", {z, z, kActions}, z);  // a one-hot action: z inputs feed an output
  params_.add("rotator.bias", {z}, 0);
  mixer_.add(params_, linear("mixer.fc1", B, 2 * z, fc));
  mixer_.add(params_, linear("mixer.fc2", B, fc, fc));
  image_.add(params_, linear("image_decoder.fc", B, fc, 4 * f * 64));
  add_drawing(image_, params_, "image_decoder", B, {4 * f, 2 * f, f, 3}, Activation::Tanh);
  mask_.add(params_, linear("mask_decoder.fc", B, fc, 2 * f * 64));
  add_drawing(mask_, params_, "mask_decoder", B, {2 * f, f, f / 2, 1}, Activation::Sigmoid);
  params_.allocate(context);

  input_ = Tensor(context, {B, 3, kImageSize, kImageSize}, "input");
  trunk_b_ = trunk_.allocate(context, "trunk");
  identity_b_ = identity_.allocate(context, "identity");
  viewpoint_b_ = viewpoint_.allocate(context, "viewpoint");
  for (std::uint32_t k = 0; k < K; ++k) {
    const std::string s = "step " + std::to_string(k + 1);
    actions_.emplace_back(context, Shape{B, kActions}, s + " actions");
    h_.emplace_back(context, Shape{B, z}, s + " h");
    dh_.emplace_back(context, Shape{B, z}, s + " d h");
    concat_.emplace_back(context, Shape{B, 2 * z}, s + " identity and h");
    dconcat_.emplace_back(context, Shape{B, 2 * z}, s + " d identity and h");
    mixers_.push_back(mixer_.allocate(context, s));
    images_.push_back(image_.allocate(context, s));
    masks_.push_back(mask_.allocate(context, s));
  }
}

void RotatorModel::record_forward(rt::Graph& g) const {
  const Parameters& p = params_;
  trunk_.record_forward(g, p, input_, trunk_b_);
  identity_.record_forward(g, p, trunk_b_.out(), identity_b_);
  viewpoint_.record_forward(g, p, trunk_b_.out(), viewpoint_b_);
  for (std::uint32_t k = 0; k < config_.steps; ++k) {
    const TensorView previous = k == 0 ? viewpoint_b_.out().view() : h_[k - 1].view();
    bilinear_forward(g, previous, actions_[k], p.value("rotator.weight"), p.value("rotator.bias"), h_[k],
                     {Activation::Relu});
    concat_forward(g, identity_b_.out(), h_[k], concat_[k]);
    mixer_.record_forward(g, p, concat_[k], mixers_[k]);
    image_.record_forward(g, p, mixers_[k].out(), images_[k]);
    mask_.record_forward(g, p, mixers_[k].out(), masks_[k]);
  }
}

void RotatorModel::record_backward(rt::Graph& g) const {
  const Parameters& p = params_;
  for (std::uint32_t k = config_.steps; k-- > 0;) {
    // Weights shared by the steps hold the later steps' gradients already: add to them.
    // So do d identity and d h_k (the rotator's next step wrote its part of d h_k).
    const bool later = k + 1 < config_.steps;
    const TensorView mixed = mixers_[k].out(), dmixed = mixers_[k].out_grad();
    image_.record_backward(g, p, mixed, images_[k], dmixed, later, false);
    mask_.record_backward(g, p, mixed, masks_[k], dmixed, later, true);
    mixer_.record_backward(g, p, concat_[k], mixers_[k], dconcat_[k], later, false);
    concat_backward(g, dconcat_[k], identity_b_.out_grad(), dh_[k], later, later);
    activation_backward(g, Activation::Relu, h_[k], dh_[k], dh_[k]);
    const TensorView previous = k == 0 ? viewpoint_b_.out().view() : h_[k - 1].view();
    const TensorView dprevious = k == 0 ? viewpoint_b_.out_grad().view() : dh_[k - 1].view();
    bilinear_backward(g, previous, actions_[k], p.value("rotator.weight"), dh_[k],
                      {dprevious, {}, p.grad("rotator.weight"), p.grad("rotator.bias"), false, false, later});
  }
  viewpoint_.record_backward(g, p, trunk_b_.out(), viewpoint_b_, trunk_b_.out_grad(), false, false);
  identity_.record_backward(g, p, trunk_b_.out(), identity_b_, trunk_b_.out_grad(), false, true);
  trunk_.record_backward(g, p, input_, trunk_b_, {}, false, false);
}

std::vector<double> RotatorModel::action_reference(std::span<const double> actions, std::uint32_t k) const {
  const std::size_t n = std::size_t{config_.batch} * kActions;
  return {actions.begin() + k * n, actions.begin() + (k + 1) * n};
}

RotatorReference RotatorModel::forward_reference(std::span<const double> values, std::span<const double> input,
                                                 std::span<const double> actions) const {
  const Parameters& p = params_;
  const std::uint32_t B = config_.batch;
  const Parameters::Entry &we = p.entry("rotator.weight"), &be = p.entry("rotator.bias");
  RotatorReference r;
  r.trunk = trunk_.forward_reference(p, values, input);
  r.identity = identity_.forward_reference(p, values, r.trunk.back());
  r.viewpoint = viewpoint_.forward_reference(p, values, r.trunk.back());
  r.h.push_back(r.viewpoint.back());
  for (std::uint32_t k = 0; k < config_.steps; ++k) {
    r.h.push_back(bilinear_forward_reference(r.h.back(), action_reference(actions, k), entry_slice(values, we),
                                             we.shape, entry_slice(values, be), Activation::Relu));
    std::vector<double> c(r.identity.back().size() + r.h.back().size());
    concat_forward_reference(r.identity.back(), r.h.back(), B, c);
    r.concat.push_back(std::move(c));
    r.mixer.push_back(mixer_.forward_reference(p, values, r.concat.back()));
    r.image.push_back(image_.forward_reference(p, values, r.mixer.back().back()));
    r.mask.push_back(mask_.forward_reference(p, values, r.mixer.back().back()));
  }
  return r;
}

std::vector<double> RotatorModel::backward_reference(std::span<const double> values, std::span<const double> input,
                                                     std::span<const double> actions, const RotatorReference& r,
                                                     const std::vector<std::vector<double>>& dimages,
                                                     const std::vector<std::vector<double>>& dmasks) const {
  const Parameters& p = params_;
  const std::uint32_t B = config_.batch;
  const Parameters::Entry &we = p.entry("rotator.weight"), &be = p.entry("rotator.bias");
  std::vector<double> grads(p.size(), 0.0), didentity(r.identity.back().size(), 0.0), dnext;
  for (std::uint32_t k = config_.steps; k-- > 0;) {
    const std::vector<double>& mixed = r.mixer[k].back();
    std::vector<double> dmixed = image_.backward_reference(p, values, mixed, r.image[k], dimages[k], grads);
    const std::vector<double> from_mask = mask_.backward_reference(p, values, mixed, r.mask[k], dmasks[k], grads);
    for (std::size_t i = 0; i < dmixed.size(); ++i) dmixed[i] += from_mask[i];
    const std::vector<double> dc = mixer_.backward_reference(p, values, r.concat[k], r.mixer[k], dmixed, grads);
    std::vector<double> did(didentity.size()), dh(r.h[k + 1].size());
    concat_backward_reference(dc, B, did, dh);
    for (std::size_t i = 0; i < did.size(); ++i) didentity[i] += did[i];
    for (std::size_t i = 0; i < dnext.size(); ++i) dh[i] += dnext[i];
    activation_backward_reference(Activation::Relu, r.h[k + 1], dh, dh);
    const BilinearReferenceGrads bg =
        bilinear_backward_reference(r.h[k], action_reference(actions, k), entry_slice(values, we), we.shape, dh);
    for (std::size_t i = 0; i < bg.dweight.size(); ++i) grads[we.offset + i] += bg.dweight[i];
    for (std::size_t i = 0; i < bg.dbias.size(); ++i) grads[be.offset + i] += bg.dbias[i];
    dnext = bg.dx1;
  }
  std::vector<double> dtrunk = viewpoint_.backward_reference(p, values, r.trunk.back(), r.viewpoint, dnext, grads);
  const std::vector<double> from_identity =
      identity_.backward_reference(p, values, r.trunk.back(), r.identity, didentity, grads);
  for (std::size_t i = 0; i < dtrunk.size(); ++i) dtrunk[i] += from_identity[i];
  trunk_.backward_reference(p, values, input, r.trunk, dtrunk, grads);
  return grads;
}

}  // namespace ptn::nn
