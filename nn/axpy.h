// axpy: y[i] += alpha * x[i] (axpy.comp).
#pragma once

#include <cstdint>
#include <span>

#include "runtime/graph.h"

namespace ptn::nn {

// Adds the launches over the first `count` floats; x and y are the same view or do not overlap.
void axpy(rt::Graph& graph, float alpha, rt::BufferView x, rt::BufferView y, std::uint32_t count);

// CPU reference.
void axpy_reference(float alpha, std::span<const float> x, std::span<float> y);

}  // namespace ptn::nn
