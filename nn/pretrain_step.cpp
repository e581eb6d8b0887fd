#include "nn/pretrain_step.h"

#include <cstring>

#include "nn/losses.h"
#include "runtime/error.h"

namespace ptn::nn {
namespace {

// Each loss value and Adam's flag 256 bytes apart: any device can bind each on its own.
constexpr std::uint64_t kSlot = 256;

// volume_loss computes weight / (2 B) x the sum of squares; this weight makes it
// `weight` x the mean over the N elements of pred.
float mse_weight(const Tensor& pred, float weight) {
  return static_cast<float>(2.0 * pred.shape()[0] * weight / double(pred.numel()));
}

}  // namespace

float PretrainLosses::total() const {
  float t = 0;
  for (std::size_t k = 0; k < image.size(); ++k) t += image[k] + mask[k];
  return t;
}

double PretrainStep::loss_reference(std::span<const double> pred, std::span<const float> target, double weight) {
  double sum = 0;
  for (std::size_t i = 0; i < pred.size(); ++i) sum += (pred[i] - target[i]) * (pred[i] - target[i]);
  return weight * sum / double(pred.size());
}

PretrainStep::PretrainStep(rt::Context& context, RotatorModel& model, const PretrainConfig& config)
    : context_(context), model_(model), config_(config), graph_(context) {
  const std::uint32_t K = model.config().steps;
  losses_ = context.buffer((2 * K + 1) * kSlot, rt::MemoryKind::Device, "pretrain losses");
  hyper_ = context.buffer(kAdamHyperBytes, rt::MemoryKind::Device, "adam hyperparameters");
  const rt::BufferView nonfinite = losses_.view(2 * K * kSlot, sizeof(std::uint32_t));
  graph_.fill(nonfinite, 0, "clear the non-finite flag");
  model.record_forward(graph_);
  for (std::uint32_t k = 0; k < K; ++k) {  // all before any launch binds one (they move as the vectors grow)
    const std::string s = "step " + std::to_string(k + 1);
    target_images_.emplace_back(context, model.image(k).shape(), s + " target image");
    target_masks_.emplace_back(context, model.mask(k).shape(), s + " target mask");
  }
  for (std::uint32_t k = 0; k < K; ++k) {
    volume_loss(graph_, model.image(k), target_images_[k], model.image_grad(k),
                losses_.view(2 * k * kSlot, sizeof(float)), {mse_weight(model.image(k), config.image_weight), false});
    volume_loss(graph_, model.mask(k), target_masks_[k], model.mask_grad(k),
                losses_.view((2 * k + 1) * kSlot, sizeof(float)),
                {mse_weight(model.mask(k), config.mask_weight), false});
  }
  model.record_backward(graph_);
  const Parameters& p = model.parameters();
  adam(graph_, p.all_values(), p.all_grads(), p.all_m(), p.all_v(), hyper_, nonfinite, WeightDecay::L2);
}

PretrainLosses PretrainStep::run(std::uint32_t step, const PretrainBatch& batch) {
  const std::uint32_t K = model_.config().steps;
  const std::uint64_t per_action = model_.actions(0).numel();
  const std::uint64_t per_image = model_.image(0).numel(), per_mask = model_.mask(0).numel();
  auto check = [](const char* what, std::span<const float> data, std::uint64_t want) {
    if (data.size() != want)
      throw rt::Error(std::string("PretrainStep::run: ") + what + " hold " + std::to_string(data.size()) + " floats, " +
                      std::to_string(want) + " expected");
  };
  check("images", batch.images, model_.input().numel());
  check("actions", batch.actions, K * per_action);
  check("target images", batch.target_images, K * per_image);
  check("target masks", batch.target_masks, K * per_mask);
  context_.upload(model_.input().buffer(), batch.images.data());
  for (std::uint32_t k = 0; k < K; ++k) {
    context_.upload(model_.actions(k).buffer(), batch.actions.data() + k * per_action);
    context_.upload(target_images_[k].buffer(), batch.target_images.data() + k * per_image);
    context_.upload(target_masks_[k].buffer(), batch.target_masks.data() + k * per_mask);
  }
  adam_write_step(context_, hyper_, config_.adam, step);
  graph_.run();
  const std::vector<float> l = context_.download<float>(losses_);
  constexpr std::size_t slot = kSlot / sizeof(float);
  PretrainLosses out;
  for (std::uint32_t k = 0; k < K; ++k) {
    out.image.push_back(l[2 * k * slot]);
    out.mask.push_back(l[(2 * k + 1) * slot]);
  }
  std::uint32_t flag = 0;
  std::memcpy(&flag, &l[2 * K * slot], sizeof flag);
  out.parameters_finite = flag == 0;
  return out;
}

}  // namespace ptn::nn
