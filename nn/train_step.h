// train_step: one PTN training step as one recorded command graph: encode, decode,
// project into K views per object, losses, backward, Adam. The host hands over each
// batch (images, masks, target volumes) and the graph is replayed; nothing is re-recorded.
// Steps are pipelined: a small feed graph, queued behind the step in flight, copies that
// step's losses out and the next batch in, so the device goes from one step to the next
// without waiting for the host to read losses or upload.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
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
  // The masks are made on the device, at the step's start, by projecting the target
  // volumes with the same projector (the original code's targets); the batch's masks are unused.
  bool project_masks = false;
  // Data parallelism (trainer/dist): when set, a step stops after the backward pass and hands
  // `exchange` the trained parameters' gradient followed by the projection and volume loss, all
  // as floats; it replaces each by its mean over the replicas, and Adam applies what it returns.
  // Steps are then not pipelined: submit() returns after the exchange.
  std::function<void(std::span<float>)> exchange;
};

// A batch in the layouts of TrainStep's images(), masks() and volumes().
struct StepBatch {
  std::span<const float> images, masks, volumes;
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

  // The device tensors a batch is copied into: images [B, 3, 64, 64] in [-1, 1] (the
  // model's input), masks [B, V, H', W'] in [0, 1], volumes [B, 1, 32, 32, 32] (0/1, read
  // only when lambda_vol > 0 or project_masks).
  const Tensor& images() const { return model_.input(); }
  const Tensor& masks() const { return masks_; }
  const Tensor& volumes() const { return volumes_; }
  const std::vector<std::uint32_t>& views() const { return views_; }

  // Queues `batch` and the step as Adam step `step` (from 1) behind the step in flight, if
  // any; the batch is copied before this returns. At most two steps are in flight: a third
  // submit() before a collect() is an error. Returns after the step before it has finished.
  void submit(std::uint32_t step, const StepBatch& batch);
  // Waits for the oldest step submitted and not yet collected, and returns its losses.
  StepLosses collect();
  std::size_t in_flight() const { return pending_.size(); }
  // At most two steps in flight (false with an exchange: one).
  bool pipelined() const { return !config_.exchange; }
  // submit() and collect() of one step, with nothing else in flight.
  StepLosses run(std::uint32_t step, const StepBatch& batch);

  // The predicted silhouettes [B, K, H', W'] of the last step finished.
  const Tensor& silhouettes() const { return silhouettes_; }
  // The step's graph; its profile is that of the last step finished.
  rt::Graph& graph() { return graph_; }

 private:
  // One of two feed graphs, used in turn: host-written staging for a batch and Adam's
  // hyperparameters, and where the losses of the step before it land.
  struct Feed {
    rt::Buffer images, masks, volumes, hyper, losses;
    std::unique_ptr<rt::Graph> graph;
  };
  struct Pending {
    int feed;       // the feed that brought this step's batch in
    int losses_in;  // the feed that copied this step's losses out; -1: none yet (read losses_)
  };
  Feed& feed(int i);
  static StepLosses read_losses(const std::vector<float>& words);
  // The trained part of a flat parameter tensor (all of it, or the decoder's with a frozen encoder).
  TensorView trained(const TensorView& flat) const;
  // After the step's backward pass: the gradient and losses out, exchanged, and back in.
  void exchange();

  rt::Context& context_;
  PtnModel& model_;
  TrainConfig config_;
  std::vector<std::uint32_t> views_;
  Tensor masks_, volumes_, cameras_, silhouettes_, silhouette_grad_, all_cameras_;
  rt::Buffer views_buffer_, argmax_, truth_argmax_, scratch_, losses_, hyper_;
  rt::Graph graph_;
  // With an exchange: graph_ ends by copying gradient and losses to exchange_out_; update_
  // takes them from exchange_in_ and runs Adam.
  rt::Buffer exchange_out_, exchange_in_;
  std::vector<float> exchanged_;
  std::unique_ptr<rt::Graph> update_;
  std::unique_ptr<Feed> feeds_[2];
  std::deque<Pending> pending_;
};

}  // namespace ptn::nn
