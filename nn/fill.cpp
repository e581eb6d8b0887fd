#include "nn/fill.h"

#include <algorithm>
#include <bit>

#include "nn/launch.h"

namespace ptn::nn {

void fill(rt::Graph& graph, rt::BufferView y, std::uint32_t count, float value) {
  check_floats("fill", "y", y, count);
  graph.fill({y.buffer, y.offset, count * sizeof(float)}, std::bit_cast<std::uint32_t>(value), "fill");
}

void fill_reference(std::span<float> y, float value) { std::fill(y.begin(), y.end(), value); }

}  // namespace ptn::nn
