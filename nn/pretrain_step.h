// pretrain_step: one step of encoder pre-training as one recorded command graph: the
// rotator model unrolled over K steps, at each step the image loss (10 x the mean squared
// error against the true view k steps away, in [-1, 1]) and the mask loss (its mean
// squared error), backward through all steps, Adam over every parameter.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "nn/adam.h"
#include "nn/rotator_model.h"
#include "runtime/graph.h"

namespace ptn::nn {

struct PretrainConfig {
  AdamConfig adam{1e-4f, 0.9f, 0.999f, 1e-8f, 0.0f};  // the paper's RNN-1 rate; no weight decay
  float image_weight = 10.0f, mask_weight = 1.0f;
};

// A batch: input images [B, 3, 64, 64] in [-1, 1], actions [K, B, 3] one-hot, and per
// step k the true image [K, B, 3, 64, 64] in [-1, 1] and mask [K, B, 1, 64, 64] in [0, 1].
struct PretrainBatch {
  std::span<const float> images, actions, target_images, target_masks;
};

struct PretrainLosses {
  std::vector<float> image, mask;  // per step, weighted
  bool parameters_finite = true;   // false when Adam made a weight NaN or Inf
  float total() const;
};

class PretrainStep {
 public:
  PretrainStep(rt::Context& context, RotatorModel& model, const PretrainConfig& config);

  // Uploads the batch, replays the step as Adam step `step` (from 1) and returns its
  // losses (before the update).
  PretrainLosses run(std::uint32_t step, const PretrainBatch& batch);
  rt::Graph& graph() { return graph_; }

  // The loss of one prediction in double: weight x mean squared error.
  static double loss_reference(std::span<const double> pred, std::span<const float> target, double weight);

 private:
  rt::Context& context_;
  RotatorModel& model_;
  PretrainConfig config_;
  std::vector<Tensor> target_images_, target_masks_;
  rt::Buffer losses_, hyper_;
  rt::Graph graph_;
};

}  // namespace ptn::nn
