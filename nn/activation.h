// activation: standalone relu / sigmoid / tanh, forward y = f(x) and backward
// dx = dy * f'(y) from the output (activation_forward.comp, activation_backward.comp).
// Kernels that fuse an activation use shaders/activation.glsl and activation_constant().
#pragma once

#include <cstdint>
#include <span>
#include <utility>

#include "nn/tensor.h"
#include "runtime/graph.h"
#include "shaders/activation.h"

namespace ptn::nn {

enum class Activation : std::uint32_t {
  None = shader::kActivationNone,
  Relu = shader::kActivationRelu,
  Sigmoid = shader::kActivationSigmoid,
  Tanh = shader::kActivationTanh,
};

// "none", "relu", "sigmoid", "tanh".
const char* to_string(Activation a);

// The KernelSpec constant that sets a shader's kActivation, declared with constant_id `id`.
std::pair<std::uint32_t, std::uint32_t> activation_constant(std::uint32_t id, Activation a);

// Adds a launch writing y = f(x); x and y have one shape and are disjoint or the same view.
void activation_forward(rt::Graph& graph, Activation f, const TensorView& x, const TensorView& y);

// Adds a launch writing dx = dy * f'(y), y being the forward output; all three have
// one shape, and dx is disjoint from y and dy or the same view as dy (in place).
void activation_backward(rt::Graph& graph, Activation f, const TensorView& y, const TensorView& dy,
                         const TensorView& dx);

// CPU references in double: f(x) for one value; y = f(x), and dx = dy * f'(y) from the output y.
double activation_reference(Activation f, double x);
void activation_forward_reference(Activation f, std::span<const double> x, std::span<double> y);
void activation_backward_reference(Activation f, std::span<const double> y, std::span<const double> dy,
                                   std::span<double> dx);

}  // namespace ptn::nn
