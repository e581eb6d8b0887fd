// layer_chain: layers applied one after the other, y = act(op(x) + bias) of the previous
// output: 2D convolutions, linear layers and nearest upsampling by 2. Recorded forward and
// backward into a command graph, with a CPU reference in double. The rotator model's trunk,
// mixer and decoders are chains; one chain runs at every unrolled step with activations of
// its own (ChainBuffers), and shared weights add up their gradients over the steps.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nn/activation.h"
#include "nn/conv2d.h"
#include "nn/parameters.h"
#include "nn/tensor.h"
#include "runtime/graph.h"

namespace ptn::nn {

struct ChainLayer {
  enum Kind { Conv2d, Linear, Upsample2x } kind;
  std::string name;           // parameters name.weight, name.bias (none for Upsample2x)
  Shape in_shape, out_shape;  // as this layer sees them (a reshape of the previous output)
  Activation activation = Activation::None;
  std::uint32_t kernel = 0;  // Conv2d: the square kernel's size
  Conv2dParams conv;         // Conv2d: stride and padding
};

// The output and d loss / d output of every layer, for one use of a chain.
struct ChainBuffers {
  std::vector<Tensor> acts, grads;
  const Tensor& out() const { return acts.back(); }
  const Tensor& out_grad() const { return grads.back(); }
};

class LayerChain {
 public:
  // Appends a layer and declares its parameters in `params` (before it is allocated).
  void add(Parameters& params, ChainLayer layer);
  const std::vector<ChainLayer>& layers() const { return layers_; }
  const Shape& out_shape() const { return layers_.back().out_shape; }

  ChainBuffers allocate(rt::Context& context, const std::string& tag) const;

  // x (the first layer's in_shape) -> b.out().
  void record_forward(rt::Graph& g, const Parameters& p, const TensorView& x, const ChainBuffers& b) const;
  // From b.out_grad(), filled by the caller and overwritten here, into the parameter
  // gradients (added to them with `accumulate`: weights shared between steps) and, where
  // dx is not empty, into dx (added to it with accumulate_dx: an input that feeds several chains).
  void record_backward(rt::Graph& g, const Parameters& p, const TensorView& x, const ChainBuffers& b,
                       const TensorView& dx, bool accumulate, bool accumulate_dx) const;

  // CPU references in double, parameters flat in the layout of `p`. forward returns every
  // layer's output; backward adds the parameter gradients into `grads` and returns dx.
  std::vector<std::vector<double>> forward_reference(const Parameters& p, std::span<const double> values,
                                                     std::span<const double> x) const;
  std::vector<double> backward_reference(const Parameters& p, std::span<const double> values, std::span<const double> x,
                                         const std::vector<std::vector<double>>& outputs, std::span<const double> dy,
                                         std::span<double> grads) const;

 private:
  TensorView in_view(std::size_t i, const TensorView& x, const ChainBuffers& b) const;
  std::vector<ChainLayer> layers_;
};

}  // namespace ptn::nn
