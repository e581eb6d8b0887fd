// scale: y = alpha * x (scale.comp), out of place or in place.
#pragma once

#include <cstdint>
#include <span>

#include "nn/tensor.h"
#include "runtime/graph.h"

namespace ptn::nn {

// Adds a launch writing y = alpha * x. x and y have one shape and are either
// disjoint or the same view (in place: scale(g, t, t, a)).
void scale(rt::Graph& graph, const TensorView& x, const TensorView& y, float alpha);

// CPU reference; x and y may be the same span.
void scale_reference(float alpha, std::span<const float> x, std::span<float> y);

}  // namespace ptn::nn
