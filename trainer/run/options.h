// What a training run is configured by: presets ("paper", "small"), then a config file,
// then the command line (ptn-train). Stored as JSON in every checkpoint, so that
// --resume continues with exactly the settings the run started with.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "nn/camera.h"

namespace ptn::run {

struct TrainOptions {
  std::filesystem::path data;               // dataset directory (train.ptnd, val.ptnd, ...)
  std::uint32_t f_dim = 64, batch = 6;      // model width, objects per step
  std::string loss = "proj";                // proj (PTN-Proj), comb (PTN-Comb), vol (CNN-Vol)
  float lambda_proj = -1, lambda_vol = -1;  // explicit weights; negative: from `loss`
  std::string silhouettes = "rendered";     // rendered masks, or "projected" ground truth
  std::string views = "all";                // all, narrow (0..105 degrees), sparse (every 45), or "0,3,6"
  bool train_encoder = true;
  std::filesystem::path encoder;  // a checkpoint to take the encoder from; empty: initialised
  std::string init = "tf";        // tf (the TensorFlow PTN's std 0.02) or he (sqrt(2 / fan_in))
  float output_bias = 0;          // initial logit of every voxel (decoder.deconv3.bias)
  float lr = 1e-4f, weight_decay = 1e-3f;
  bool decoupled_decay = false;      // AdamW instead of the original's L2
  std::uint32_t depth_samples = 64;  // projector D' (docs/data.md)
  std::uint64_t steps = 10000, seed = 1;
  double minutes = 0;  // stop after this long (0: no limit); checkpointed
  std::uint64_t eval_every = 500, checkpoint_every = 1000, log_every = 10;
  std::uint32_t eval_objects = 64;  // validation objects per evaluation (0: all)

  // The (lambda_proj, lambda_vol) pair in effect.
  std::pair<float, float> lambdas() const;
  // Throws std::invalid_argument naming the first bad setting.
  void validate() const;

  nlohmann::json to_json() const;
  static TrainOptions from_json(const nlohmann::json& j);
};

// The view indices among `stored` views that `views` names (all, narrow, sparse or a list);
// throws std::invalid_argument for a bad list.
// `option` names the setting in the errors.
std::vector<std::uint32_t> view_subset(const std::string& views, std::uint32_t stored, double azimuth_step,
                                       const std::string& option = "--views");
// The same among a dataset's stored views, whose azimuth step is that of its first two.
std::vector<std::uint32_t> view_subset(const std::string& views, const std::vector<nn::View>& stored,
                                       const std::string& option = "--views");

// Applies a named preset: "paper" (f_dim 64, batch 6, 24 views, the original's recipe)
// or "small" (f_dim 16, batch 6, 24 views, He initialisation, output bias -3, lr 1e-3,
// no weight decay: the CPU and CI configuration); false for an unknown name.
bool apply_preset(const std::string& name, TrainOptions& o);

}  // namespace ptn::run
