// ptn_model: the network of Perspective Transformer Nets (docs/paper.md, docs/training.md):
// an image encoder to a 512-d identity code, and a voxel decoder to a 32^3 occupancy
// volume, with the original Torch decoder sizes 3 -> 6 -> 15 -> 32.
// forward and backward are recorded into a command graph, layer by layer.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nn/activation.h"
#include "nn/conv2d.h"
#include "nn/conv_transpose3d.h"
#include "nn/parameters.h"
#include "nn/tensor.h"
#include "runtime/graph.h"

namespace ptn::nn {

struct ModelConfig {
  std::uint32_t f_dim = 64;  // width: encoder channels f, 2f, 4f; decoder 8f, 4f, 3f/2 (paper: 64)
  std::uint32_t batch = 6;

  std::uint32_t fc_dim() const { return 16 * f_dim; }  // encoder fc1, fc2 (1024 at paper size)
  std::uint32_t z_dim() const { return 8 * f_dim; }    // identity code (512)
  // Throws rt::Error for a width the layer sizes cannot take.
  void validate() const;
};

inline constexpr std::uint32_t kImageSize = 64, kVoxels = 32;

class PtnModel {
 public:
  // Declares the parameters (PyTorch state_dict names: encoder.conv1.weight, ...,
  // decoder.deconv3.bias), allocates them and every activation for `config.batch`.
  PtnModel(rt::Context& context, const ModelConfig& config);

  const ModelConfig& config() const { return config_; }
  Parameters& parameters() { return params_; }
  // Parameters::initial_values with the output layer's bias (decoder.deconv3.bias, a
  // logit) set to `output_bias`: a negative one starts from a mostly empty volume.
  std::vector<float> initial_values(std::uint64_t seed, Parameters::Init init, float output_bias = 0.0f) const;
  const Parameters& parameters() const { return params_; }
  // The first decoder parameter's offset in the flat buffers: the encoder lies before it.
  std::uint64_t decoder_offset() const { return params_.entry("decoder.fc.weight").offset; }

  // Input images [B, 3, 64, 64], already scaled to [-1, 1] (x * 2 - 1) by the caller.
  const Tensor& input() const { return input_; }
  // The predicted volume [B, 1, 32, 32, 32] (sigmoid probabilities) after forward.
  const Tensor& volume() const { return acts_.back(); }
  // d loss / d volume, filled by the caller's loss before backward; backward leaves
  // it overwritten (it holds the gradient before the sigmoid afterwards).
  const Tensor& volume_grad() const { return grads_.back(); }

  // Records the forward pass input -> volume.
  void record_forward(rt::Graph& graph) const;
  // Records the backward pass from volume_grad() into the parameter gradients
  // (overwritten, not accumulated). With train_encoder false it stops at the identity
  // code and leaves the encoder's gradients alone.
  void record_backward(rt::Graph& graph, bool train_encoder) const;

  // CPU reference in double, from the kernels' references. Parameters are flat, in the
  // layout of parameters(); returns every layer's output, the volume last.
  std::vector<std::vector<double>> forward_reference(std::span<const double> values,
                                                     std::span<const double> input) const;
  // The parameter gradients (flat layout, zero where not trained) for d loss / d volume,
  // given the outputs forward_reference returned.
  std::vector<double> backward_reference(std::span<const double> values, std::span<const double> input,
                                         const std::vector<std::vector<double>>& outputs,
                                         std::span<const double> dvolume, bool train_encoder) const;

 private:
  // One layer: y = act(op(x, weight) + bias), x the previous layer's output (or the input).
  struct Layer {
    enum Kind { Conv2d, Linear, ConvTranspose3d } kind;
    std::string name;           // "encoder.conv1": parameters name.weight and name.bias
    Shape in_shape, out_shape;  // as this layer sees them (a reshape of the previous output)
    Activation activation;
    Conv2dParams conv;
    ConvTranspose3dParams deconv;
  };
  void add_layer(Layer layer, Shape weight, std::uint32_t fan_in);
  TensorView in_view(std::size_t i) const;
  bool needs_input_grad(std::size_t i, bool train_encoder) const;
  TensorView in_grad_view(std::size_t i) const;

  ModelConfig config_;
  Parameters params_;
  Tensor input_;
  std::vector<Layer> layers_;
  std::vector<Tensor> acts_, grads_;  // the output of layer i and d loss / d that output
};

}  // namespace ptn::nn
