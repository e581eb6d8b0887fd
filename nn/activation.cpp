#include "nn/activation.h"

#include <cmath>
#include <string>

#include "nn/launch.h"
#include "nn/stream.h"
#include "ptn_nn_shaders.h"
#include "runtime/error.h"

namespace ptn::nn {
namespace {

constexpr std::uint32_t kActivationConstantId = 3;  // kActivation in activation_*.comp

rt::KernelSpec spec_for(const rt::Context& context, Activation f) {
  rt::KernelSpec spec = elementwise_spec(context);
  spec.constants = {activation_constant(kActivationConstantId, f)};
  return spec;
}

double grad_from_output(Activation f, double y) {
  switch (f) {
    case Activation::Relu: return y > 0 ? 1 : 0;
    case Activation::Sigmoid: return y * (1 - y);
    case Activation::Tanh: return 1 - y * y;
    case Activation::None: break;
  }
  return 1;
}

}  // namespace

double activation_reference(Activation f, double x) {
  switch (f) {
    case Activation::Relu: return x > 0 ? x : 0;
    case Activation::Sigmoid: return 1 / (1 + std::exp(-x));
    case Activation::Tanh: return std::tanh(x);
    case Activation::None: break;
  }
  return x;
}

const char* to_string(Activation a) {
  switch (a) {
    case Activation::None: return "none";
    case Activation::Relu: return "relu";
    case Activation::Sigmoid: return "sigmoid";
    case Activation::Tanh: return "tanh";
  }
  return "unknown";
}

std::pair<std::uint32_t, std::uint32_t> activation_constant(std::uint32_t id, Activation a) {
  return {id, static_cast<std::uint32_t>(a)};
}

void activation_forward(rt::Graph& graph, Activation f, const TensorView& x, const TensorView& y) {
  check_shape("activation_forward", "y", y, x.shape);
  check_shape("activation_forward", "x", x, x.shape);
  if (!in_place_or_disjoint(x.view, y.view, x.bytes()))
    throw rt::Error("activation_forward: x and y overlap without being the same view");
  stream(graph, shaders::activation_forward, shaders::activation_forward_cpu, spec_for(graph.context(), f), x.numel(),
         {{rt::in(x.view)}, {rt::out(y.view)}}, shader::ActivationPush{0}, {1, 8},
         std::string("activation_forward ") + to_string(f));
}

void activation_backward(rt::Graph& graph, Activation f, const TensorView& y, const TensorView& dy,
                         const TensorView& dx) {
  check_shape("activation_backward", "y", y, y.shape);
  check_shape("activation_backward", "dy", dy, y.shape);
  check_shape("activation_backward", "dx", dx, y.shape);
  if (!in_place_or_disjoint(dx.view, y.view, y.bytes()) || !in_place_or_disjoint(dx.view, dy.view, y.bytes()))
    throw rt::Error("activation_backward: dx overlaps y or dy without being the same view");
  stream(graph, shaders::activation_backward, shaders::activation_backward_cpu, spec_for(graph.context(), f), y.numel(),
         {{rt::in(y.view)}, {rt::in(dy.view)}, {rt::out(dx.view)}}, shader::ActivationPush{0}, {2, 12},
         std::string("activation_backward ") + to_string(f));
}

void activation_forward_reference(Activation f, std::span<const double> x, std::span<double> y) {
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = activation_reference(f, x[i]);
}

void activation_backward_reference(Activation f, std::span<const double> y, std::span<const double> dy,
                                   std::span<double> dx) {
  for (std::size_t i = 0; i < dx.size(); ++i) dx[i] = dy[i] * grad_from_output(f, y[i]);
}

}  // namespace ptn::nn
