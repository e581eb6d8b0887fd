// rotator_model: the network that pre-trains PTN's encoder (the paper's first stage,
// after Yang et al. 2015; docs/training.md, "Encoder pre-training"). The PTN encoder
// (the same encoder.* tensors as PtnModel's, so that ptn-train --encoder takes them)
// with a viewpoint head; a recurrent rotator that turns the viewpoint code by one action
// (-15 degrees, no turn, +15 degrees of azimuth) per step,
//   h_k = ReLU(Bilinear(h_{k-1}, a_k)), one Bilinear(8f, 3 -> 8f) shared by all steps;
// a mixer of the identity code and h_k (concat, fc 16f, fc 16f); and two decoders that
// draw the view k steps away: its image (fc -> 4f x 8 x 8, then three times nearest
// upsampling by 2 and a 5x5 convolution to 2f, f and 3 channels, tanh at the end) and its
// mask (fc -> 2f x 8 x 8, then f, f/2 and 1 channels, sigmoid). K steps are unrolled
// into one command graph; backward runs through all of them.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "nn/layer_chain.h"
#include "nn/parameters.h"
#include "nn/tensor.h"
#include "runtime/graph.h"

namespace ptn::nn {

struct RotatorConfig {
  std::uint32_t f_dim = 64;  // width, as PtnModel's (paper: 64)
  std::uint32_t batch = 32;
  std::uint32_t steps = 1;  // K, the unrolled rotations: the curriculum's RNN-K
  // Throws rt::Error for a width, batch or step count the model cannot take.
  void validate() const;
};

inline constexpr std::uint32_t kActions = 3;  // one-hot: turn by -15 degrees, none, +15 degrees

// Everything the CPU reference computes, for its backward.
struct RotatorReference {
  std::vector<std::vector<double>> trunk, identity, viewpoint;       // each chain's layer outputs
  std::vector<std::vector<double>> h;                                // h_0 .. h_K
  std::vector<std::vector<double>> concat;                           // [identity | h_k], k = 1 .. K
  std::vector<std::vector<std::vector<double>>> mixer, image, mask;  // per step k = 1 .. K
};

class RotatorModel {
 public:
  // Declares the parameters (state_dict names encoder.*, encoder.viewpoint, rotator,
  // mixer.fc1, mixer.fc2, image_decoder.*, mask_decoder.*), allocates them and every
  // activation of the K steps.
  RotatorModel(rt::Context& context, const RotatorConfig& config);

  const RotatorConfig& config() const { return config_; }
  Parameters& parameters() { return params_; }
  const Parameters& parameters() const { return params_; }

  // Input images [B, 3, 64, 64] in [-1, 1]; step k's (0-based) actions [B, 3], one-hot per object.
  const Tensor& input() const { return input_; }
  const Tensor& actions(std::uint32_t k) const { return actions_[k]; }
  // Step k's (0-based) predicted image [B, 3, 64, 64] in [-1, 1] and mask [B, 1, 64, 64],
  // and d loss / d each, filled by the caller's loss before backward (overwritten there).
  const Tensor& image(std::uint32_t k) const { return images_[k].out(); }
  const Tensor& mask(std::uint32_t k) const { return masks_[k].out(); }
  const Tensor& image_grad(std::uint32_t k) const { return images_[k].out_grad(); }
  const Tensor& mask_grad(std::uint32_t k) const { return masks_[k].out_grad(); }

  void record_forward(rt::Graph& graph) const;
  // Into the parameter gradients, overwritten (not accumulated over calls).
  void record_backward(rt::Graph& graph) const;

  // CPU references in double: parameters flat in the layout of parameters(), actions
  // [K, B, 3]. backward takes d loss / d image and mask per step and returns the
  // parameter gradients, flat.
  RotatorReference forward_reference(std::span<const double> values, std::span<const double> input,
                                     std::span<const double> actions) const;
  std::vector<double> backward_reference(std::span<const double> values, std::span<const double> input,
                                         std::span<const double> actions, const RotatorReference& fwd,
                                         const std::vector<std::vector<double>>& dimages,
                                         const std::vector<std::vector<double>>& dmasks) const;

 private:
  std::vector<double> action_reference(std::span<const double> actions, std::uint32_t k) const;

  RotatorConfig config_;
  Parameters params_;
  LayerChain trunk_, identity_, viewpoint_, mixer_, image_, mask_;
  Tensor input_;
  std::vector<Tensor> actions_;  // one per step: any device can bind each on its own
  ChainBuffers trunk_b_, identity_b_, viewpoint_b_;
  std::vector<Tensor> h_, dh_, concat_, dconcat_;  // h_1 .. h_K (h_0 is the viewpoint head's output)
  std::vector<ChainBuffers> mixers_, images_, masks_;
};

}  // namespace ptn::nn
