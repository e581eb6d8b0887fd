// train_step: one PTN training step as one recorded command graph: encode, decode,
// project into K views per object, losses, backward, Adam. The host writes the batch
// (images, masks, target volumes) and replays the graph; nothing is re-recorded.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "nn/adam.h"
#include "nn/camera.h"
#include "nn/ptn_model.h"
#include "runtime/graph.h"

namespace ptn::nn {

struct TrainConfig {
  Camera camera = camera_preset();
  std::vector<View> stored_views = view_set();  // the V views each object's masks hold
  std::vector<std::uint32_t> views;             // the K of them supervising (indices < V); empty: all
  std::uint32_t depth_samples = 64;             // D' (docs/data.md: 32 skips thin parts)
  std::uint32_t mask_size = 32;                 // H' = W'
  float lambda_proj = 1.0f, lambda_vol = 0.0f;  // PTN-Proj 1/0, PTN-Comb 1/1, CNN-Vol 0/1
  bool train_encoder = true;
  AdamConfig adam;
  WeightDecay decay = WeightDecay::L2;
  bool update = true;  // false: no Adam (gradients only, for checks)
};

struct StepLosses {
  float projection = 0, volume = 0;
  // False when Adam made a weight NaN or Inf in this step (nn/adam.h).
  bool parameters_finite = true;
  float total() const { return projection + volume; }
};

class TrainStep {
 public:
  TrainStep(rt::Context& context, PtnModel& model, const TrainConfig& config);

  // What the host fills before run(): images [B, 3, 64, 64] in [-1, 1] (the model's
  // input), masks [B, V, H', W'] in [0, 1], volumes [B, 1, 32, 32, 32] (0/1, read only
  // when lambda_vol > 0).
  const Tensor& images() const { return model_.input(); }
  const Tensor& masks() const { return masks_; }
  const Tensor& volumes() const { return volumes_; }
  const std::vector<std::uint32_t>& views() const { return views_; }

  // Replays the step as Adam step `step` (from 1) and returns its losses.
  StepLosses run(std::uint32_t step);
  // The predicted silhouettes [B, K, H', W'] of the last run.
  const Tensor& silhouettes() const { return silhouettes_; }
  rt::Graph& graph() { return graph_; }

 private:
  rt::Context& context_;
  PtnModel& model_;
  TrainConfig config_;
  std::vector<std::uint32_t> views_;
  Tensor masks_, volumes_, cameras_, silhouettes_, silhouette_grad_;
  rt::Buffer views_buffer_, argmax_, scratch_, losses_, hyper_;
  rt::Graph graph_;
};

}  // namespace ptn::nn
