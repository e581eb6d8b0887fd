// fill: y[i] = value (fill.comp).
#pragma once

#include <cstdint>
#include <span>

#include "runtime/graph.h"

namespace ptn::nn {

// Adds a launch setting the first `count` floats of y to `value`.
void fill(rt::Graph& graph, rt::BufferView y, std::uint32_t count, float value);

// CPU reference.
void fill_reference(std::span<float> y, float value);

}  // namespace ptn::nn
