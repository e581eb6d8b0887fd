#include "nn/ptn_model.h"

#include "nn/linear.h"
#include "runtime/error.h"

namespace ptn::nn {
namespace {

bool is_encoder(const std::string& name) { return name.rfind("encoder.", 0) == 0; }

}  // namespace

void ModelConfig::validate() const {
  if (f_dim < 2 || f_dim % 2 || f_dim > 256)
    throw rt::Error("model width f_dim " + std::to_string(f_dim) + ": must be even, from 2 to 256");
  if (batch < 1) throw rt::Error("model batch must be positive");
}

PtnModel::PtnModel(rt::Context& context, const ModelConfig& config) : config_(config) {
  config.validate();
  const std::uint32_t B = config.batch, f = config.f_dim;
  const Conv2dParams enc{{2, 2}, {2, 2}};
  // Encoder: 64 -> 32 -> 16 -> 8, then three fully connected layers.
  add_layer({Layer::Conv2d, "encoder.conv1", {B, 3, 64, 64}, {B, f, 32, 32}, Activation::Relu, enc, {}}, {f, 3, 5, 5},
            3 * 25);
  add_layer({Layer::Conv2d, "encoder.conv2", {B, f, 32, 32}, {B, 2 * f, 16, 16}, Activation::Relu, enc, {}},
            {2 * f, f, 5, 5}, f * 25);
  add_layer({Layer::Conv2d, "encoder.conv3", {B, 2 * f, 16, 16}, {B, 4 * f, 8, 8}, Activation::Relu, enc, {}},
            {4 * f, 2 * f, 5, 5}, 2 * f * 25);
  const std::uint32_t flat = 4 * f * 64, fc = config.fc_dim(), z = config.z_dim();
  add_layer({Layer::Linear, "encoder.fc1", {B, flat}, {B, fc}, Activation::Relu, {}, {}}, {fc, flat}, flat);
  add_layer({Layer::Linear, "encoder.fc2", {B, fc}, {B, fc}, Activation::Relu, {}, {}}, {fc, fc}, fc);
  add_layer({Layer::Linear, "encoder.identity", {B, fc}, {B, z}, Activation::Relu, {}, {}}, {z, fc}, fc);
  // Decoder: fc to 8f x 3^3, then transposed convolutions 3 -> 6 -> 15 -> 32.
  const std::uint32_t c0 = 8 * f, c1 = 4 * f, c2 = 3 * f / 2;
  add_layer({Layer::Linear, "decoder.fc", {B, z}, {B, c0 * 27}, Activation::Relu, {}, {}}, {c0 * 27, z}, z);
  const ConvTranspose3dParams d1{{1, 1, 1}, {0, 0, 0}, {0, 0, 0}};
  const ConvTranspose3dParams d2{{2, 2, 2}, {0, 0, 0}, {0, 0, 0}};
  const ConvTranspose3dParams d3{{2, 2, 2}, {1, 1, 1}, {0, 0, 0}};
  add_layer({Layer::ConvTranspose3d, "decoder.deconv1", {B, c0, 3, 3, 3}, {B, c1, 6, 6, 6}, Activation::Relu, {}, d1},
            {c0, c1, 4, 4, 4}, c0 * 64);
  add_layer(
      {Layer::ConvTranspose3d, "decoder.deconv2", {B, c1, 6, 6, 6}, {B, c2, 15, 15, 15}, Activation::Relu, {}, d2},
      {c1, c2, 5, 5, 5}, c1 * 125 / 8);
  add_layer(
      {Layer::ConvTranspose3d, "decoder.deconv3", {B, c2, 15, 15, 15}, {B, 1, 32, 32, 32}, Activation::Sigmoid, {}, d3},
      {c2, 1, 6, 6, 6}, c2 * 216 / 8);
  params_.allocate(context);
  context.upload(params_.all_values().view, params_.initial_values(1));

  input_ = Tensor(context, layers_.front().in_shape, "input");
  for (const Layer& l : layers_) {
    acts_.emplace_back(context, l.out_shape, l.name);
    grads_.emplace_back(context, l.out_shape, "d " + l.name);
  }
}

// fan_in: the inputs feeding one output; for a transposed convolution, in_channels x
// taps / stride^3 on average.
std::vector<float> PtnModel::initial_values(std::uint64_t seed, Parameters::Init init, float output_bias) const {
  std::vector<float> v = params_.initial_values(seed, init);
  v[params_.entry("decoder.deconv3.bias").offset] = output_bias;
  return v;
}

void PtnModel::add_layer(Layer layer, Shape weight, std::uint32_t fan_in) {
  // One activation per layer: the forward kernels fuse it, the backward undoes it.
  layer.conv.activation = layer.deconv.activation = layer.activation;
  params_.add(layer.name + ".weight", std::move(weight), fan_in);
  params_.add(layer.name + ".bias", {layer.out_shape[1]}, 0);  // one per output channel or unit
  layers_.push_back(std::move(layer));
}

// Layer i's input: the previous output (or the model input) under layer i's shape.
TensorView PtnModel::in_view(std::size_t i) const {
  const rt::BufferView v = i == 0 ? input_.view().view : acts_[i - 1].view().view;
  return {v, layers_[i].in_shape};
}
TensorView PtnModel::in_grad_view(std::size_t i) const { return {grads_[i - 1].view().view, layers_[i].in_shape}; }

// The gradient flows into layer i's input unless that is the image or a frozen encoder.
bool PtnModel::needs_input_grad(std::size_t i, bool train_encoder) const {
  return i > 0 && (train_encoder || !is_encoder(layers_[i - 1].name));
}

void PtnModel::record_forward(rt::Graph& g) const {
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const Layer& l = layers_[i];
    const TensorView w = params_.value(l.name + ".weight"), b = params_.value(l.name + ".bias");
    const TensorView x = in_view(i), y = acts_[i];
    switch (l.kind) {
      case Layer::Conv2d: conv2d_forward(g, x, w, b, y, l.conv); break;
      case Layer::Linear: linear_forward(g, x, w, b, y, {l.activation}); break;
      case Layer::ConvTranspose3d: conv_transpose3d_forward(g, x, w, b, y, l.deconv); break;
    }
  }
}

void PtnModel::record_backward(rt::Graph& g, bool train_encoder) const {
  for (std::size_t i = layers_.size(); i-- > 0;) {
    const Layer& l = layers_[i];
    if (is_encoder(l.name) && !train_encoder) break;
    // d loss / d pre-activation, in place: the kernels below take it as dy.
    const TensorView dy = grads_[i];
    activation_backward(g, l.activation, acts_[i], dy, dy);
    const TensorView w = params_.value(l.name + ".weight");
    const TensorView dw = params_.grad(l.name + ".weight"), db = params_.grad(l.name + ".bias");
    const TensorView x = in_view(i);
    const bool needs_dx = needs_input_grad(i, train_encoder);
    switch (l.kind) {
      case Layer::Conv2d:
        conv2d_backward_weight(g, x, dy, dw, db, l.conv);
        if (needs_dx) conv2d_backward_data(g, dy, w, in_grad_view(i), l.conv);
        break;
      case Layer::Linear:
        linear_backward_weight(g, x, dy, dw, db, {Activation::None});
        if (needs_dx) linear_backward_data(g, dy, w, in_grad_view(i), {Activation::None});
        break;
      case Layer::ConvTranspose3d:
        conv_transpose3d_backward_weight(g, x, dy, dw, db, l.deconv);
        if (needs_dx) conv_transpose3d_backward_data(g, dy, w, in_grad_view(i), l.deconv);
        break;
    }
  }
}

std::vector<std::vector<double>> PtnModel::forward_reference(std::span<const double> values,
                                                             std::span<const double> input) const {
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const Layer& l = layers_[i];
    const Parameters::Entry &we = params_.entry(l.name + ".weight"), &be = params_.entry(l.name + ".bias");
    const std::vector<double> x = i == 0 ? std::vector<double>(input.begin(), input.end()) : out.back();
    const std::vector<double> w = entry_slice(values, we), b = entry_slice(values, be);
    switch (l.kind) {
      case Layer::Conv2d: out.push_back(conv2d_forward_reference(x, l.in_shape, w, we.shape, b, l.conv)); break;
      case Layer::Linear: out.push_back(linear_forward_reference(x, l.in_shape, w, we.shape, b, l.activation)); break;
      case Layer::ConvTranspose3d:
        out.push_back(conv_transpose3d_forward_reference(x, l.in_shape, w, we.shape, b, l.deconv));
        break;
    }
  }
  return out;
}

std::vector<double> PtnModel::backward_reference(std::span<const double> values, std::span<const double> input,
                                                 const std::vector<std::vector<double>>& outputs,
                                                 std::span<const double> dvolume, bool train_encoder) const {
  std::vector<double> grads(params_.size(), 0.0);
  std::vector<double> dy(dvolume.begin(), dvolume.end());
  for (std::size_t i = layers_.size(); i-- > 0;) {
    const Layer& l = layers_[i];
    if (is_encoder(l.name) && !train_encoder) break;
    activation_backward_reference(l.activation, outputs[i], dy, dy);
    const Parameters::Entry &we = params_.entry(l.name + ".weight"), &be = params_.entry(l.name + ".bias");
    const std::vector<double> x = i == 0 ? std::vector<double>(input.begin(), input.end()) : outputs[i - 1];
    const std::vector<double> w = entry_slice(values, we);
    std::vector<double> dw, dx;
    switch (l.kind) {
      case Layer::Conv2d:
        dw = conv2d_backward_weight_reference(x, l.in_shape, dy, we.shape, l.conv);
        if (needs_input_grad(i, train_encoder))
          dx = conv2d_backward_data_reference(dy, l.in_shape, w, we.shape, l.conv);
        break;
      case Layer::Linear:
        dw = linear_backward_weight_reference(x, l.in_shape, dy, we.shape);
        if (needs_input_grad(i, train_encoder)) dx = linear_backward_data_reference(dy, l.in_shape, w, we.shape);
        break;
      case Layer::ConvTranspose3d:
        dw = conv_transpose3d_backward_weight_reference(x, l.in_shape, dy, we.shape, l.deconv);
        if (needs_input_grad(i, train_encoder))
          dx = conv_transpose3d_backward_data_reference(dy, l.in_shape, w, we.shape, l.deconv);
        break;
    }
    std::copy(dw.begin(), dw.end(), grads.begin() + we.offset);
    // The bias gradient: dy summed over the batch and every position of its channel.
    const std::size_t channels = l.out_shape[1], positions = numel(l.out_shape) / l.out_shape[0] / channels;
    for (std::size_t k = 0; k < dy.size(); ++k) grads[be.offset + (k / positions) % channels] += dy[k];
    if (dx.empty()) break;
    dy = std::move(dx);
  }
  return grads;
}

}  // namespace ptn::nn
