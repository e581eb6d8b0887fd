#include "nn/layer_chain.h"

#include "nn/linear.h"
#include "nn/upsample_nearest2x.h"
#include "runtime/error.h"

namespace ptn::nn {

void LayerChain::add(Parameters& params, ChainLayer l) {
  if (!layers_.empty() && numel(l.in_shape) != numel(layers_.back().out_shape))
    throw rt::Error("layer chain: " + l.name + " takes " + to_string(l.in_shape) + " after " +
                    to_string(layers_.back().out_shape));
  l.conv.activation = l.activation;
  switch (l.kind) {
    case ChainLayer::Conv2d: {
      const Shape w{l.out_shape[1], l.in_shape[1], l.kernel, l.kernel};
      if (l.kernel == 0 || conv2d_output_shape(l.in_shape, w, l.conv) != l.out_shape)
        throw rt::Error("layer chain: " + l.name + " does not map " + to_string(l.in_shape) + " to " +
                        to_string(l.out_shape));
      params.add(l.name + ".weight", w, l.in_shape[1] * l.kernel * l.kernel);
      params.add(l.name + ".bias", {l.out_shape[1]}, 0);
      break;
    }
    case ChainLayer::Linear:
      params.add(l.name + ".weight", {l.out_shape[1], l.in_shape[1]}, l.in_shape[1]);
      params.add(l.name + ".bias", {l.out_shape[1]}, 0);
      break;
    case ChainLayer::Upsample2x:
      if (l.out_shape != upsample_nearest2x_shape(l.in_shape))
        throw rt::Error("layer chain: " + l.name + " upsamples " + to_string(l.in_shape) + " to " +
                        to_string(l.out_shape));
      break;
  }
  layers_.push_back(std::move(l));
}

ChainBuffers LayerChain::allocate(rt::Context& context, const std::string& tag) const {
  ChainBuffers b;
  for (const ChainLayer& l : layers_) {
    b.acts.emplace_back(context, l.out_shape, tag + " " + l.name);
    b.grads.emplace_back(context, l.out_shape, tag + " d " + l.name);
  }
  return b;
}

TensorView LayerChain::in_view(std::size_t i, const TensorView& x, const ChainBuffers& b) const {
  return {i == 0 ? x.view : b.acts[i - 1].view().view, layers_[i].in_shape};
}

void LayerChain::record_forward(rt::Graph& g, const Parameters& p, const TensorView& x, const ChainBuffers& b) const {
  check_shape("layer chain", "x", x, layers_.front().in_shape);
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const ChainLayer& l = layers_[i];
    const TensorView in = in_view(i, x, b), y = b.acts[i];
    switch (l.kind) {
      case ChainLayer::Conv2d:
        conv2d_forward(g, in, p.value(l.name + ".weight"), p.value(l.name + ".bias"), y, l.conv);
        break;
      case ChainLayer::Linear:
        linear_forward(g, in, p.value(l.name + ".weight"), p.value(l.name + ".bias"), y, {l.activation});
        break;
      case ChainLayer::Upsample2x: upsample_nearest2x_forward(g, in, y); break;
    }
  }
}

void LayerChain::record_backward(rt::Graph& g, const Parameters& p, const TensorView& x, const ChainBuffers& b,
                                 const TensorView& dx, bool accumulate, bool accumulate_dx) const {
  if (dx.view.buffer) check_shape("layer chain", "dx", dx, layers_.front().in_shape);
  for (std::size_t i = layers_.size(); i-- > 0;) {
    const ChainLayer& l = layers_[i];
    const TensorView dy = b.grads[i];  // d loss / d pre-activation, in place
    if (l.activation != Activation::None) activation_backward(g, l.activation, b.acts[i], dy, dy);
    const bool first = i == 0;
    if (first && !dx.view.buffer && l.kind == ChainLayer::Upsample2x) break;
    const TensorView target = first ? dx : TensorView{b.grads[i - 1].view().view, l.in_shape};
    const bool add = first && accumulate_dx, wants_dx = !first || dx.view.buffer;
    switch (l.kind) {
      case ChainLayer::Conv2d:
        conv2d_backward_weight(g, in_view(i, x, b), dy, p.grad(l.name + ".weight"), p.grad(l.name + ".bias"), l.conv,
                               accumulate);
        if (add) throw rt::Error("layer chain: " + l.name + ": a convolution cannot add to its input gradient");
        if (wants_dx) conv2d_backward_data(g, dy, p.value(l.name + ".weight"), target, l.conv);
        break;
      case ChainLayer::Linear:
        linear_backward_weight(g, in_view(i, x, b), dy, p.grad(l.name + ".weight"), p.grad(l.name + ".bias"),
                               {Activation::None}, accumulate);
        if (wants_dx) linear_backward_data(g, dy, p.value(l.name + ".weight"), target, {Activation::None}, add);
        break;
      case ChainLayer::Upsample2x: upsample_nearest2x_backward(g, dy, target, add); break;
    }
  }
}

std::vector<std::vector<double>> LayerChain::forward_reference(const Parameters& p, std::span<const double> values,
                                                               std::span<const double> x) const {
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const ChainLayer& l = layers_[i];
    const std::vector<double> in = i == 0 ? std::vector<double>(x.begin(), x.end()) : out.back();
    if (l.kind == ChainLayer::Upsample2x) {
      out.emplace_back(numel(l.out_shape));
      upsample_nearest2x_forward_reference(in, l.in_shape, out.back());
      continue;
    }
    const Parameters::Entry &we = p.entry(l.name + ".weight"), &be = p.entry(l.name + ".bias");
    const std::vector<double> w = entry_slice(values, we), bias = entry_slice(values, be);
    out.push_back(l.kind == ChainLayer::Conv2d
                      ? conv2d_forward_reference(in, l.in_shape, w, we.shape, bias, l.conv)
                      : linear_forward_reference(in, l.in_shape, w, we.shape, bias, l.activation));
  }
  return out;
}

std::vector<double> LayerChain::backward_reference(const Parameters& p, std::span<const double> values,
                                                   std::span<const double> x,
                                                   const std::vector<std::vector<double>>& outputs,
                                                   std::span<const double> dout, std::span<double> grads) const {
  std::vector<double> dy(dout.begin(), dout.end());
  for (std::size_t i = layers_.size(); i-- > 0;) {
    const ChainLayer& l = layers_[i];
    activation_backward_reference(l.activation, outputs[i], dy, dy);
    const std::vector<double> in = i == 0 ? std::vector<double>(x.begin(), x.end()) : outputs[i - 1];
    std::vector<double> dx(numel(l.in_shape));
    if (l.kind == ChainLayer::Upsample2x) {
      upsample_nearest2x_backward_reference(dy, l.in_shape, dx);
    } else {
      const Parameters::Entry &we = p.entry(l.name + ".weight"), &be = p.entry(l.name + ".bias");
      const std::vector<double> w = entry_slice(values, we);
      const bool conv = l.kind == ChainLayer::Conv2d;
      const std::vector<double> dw = conv ? conv2d_backward_weight_reference(in, l.in_shape, dy, we.shape, l.conv)
                                          : linear_backward_weight_reference(in, l.in_shape, dy, we.shape);
      dx = conv ? conv2d_backward_data_reference(dy, l.in_shape, w, we.shape, l.conv)
                : linear_backward_data_reference(dy, l.in_shape, w, we.shape);
      for (std::size_t k = 0; k < dw.size(); ++k) grads[we.offset + k] += dw[k];
      // The bias gradient: dy summed over the batch and every position of its channel.
      const std::size_t channels = l.out_shape[1], positions = numel(l.out_shape) / l.out_shape[0] / channels;
      for (std::size_t k = 0; k < dy.size(); ++k) grads[be.offset + (k / positions) % channels] += dy[k];
    }
    dy = std::move(dx);
  }
  return dy;
}

}  // namespace ptn::nn
