// fill: y[i] = value, as a fill command of the graph (vkCmdFillBuffer with the float's
// bits): the driver's own memset, at the memory's speed on every device, where a shader's
// stores ran at 12 % of a copy's speed on lavapipe (docs/benchmarks-history.md, sixth
// round).
#pragma once

#include <cstdint>
#include <span>

#include "runtime/graph.h"

namespace ptn::nn {

// Adds a node setting the first `count` floats of y to `value`.
void fill(rt::Graph& graph, rt::BufferView y, std::uint32_t count, float value);

// CPU reference.
void fill_reference(std::span<float> y, float value);

}  // namespace ptn::nn
