#include "nn/fill.h"

#include <algorithm>

#include "nn/launch.h"
#include "nn/stream.h"
#include "ptn_nn_shaders.h"
#include "shaders/fill.h"

namespace ptn::nn {

void fill(rt::Graph& graph, rt::BufferView y, std::uint32_t count, float value) {
  check_floats("fill", "y", y, count);
  stream(graph, shaders::fill, shaders::fill_cpu, elementwise_spec(graph.context()), count, {{rt::out(y)}},
         shader::FillPush{0, value}, {0, 4}, "fill");
}

void fill_reference(std::span<float> y, float value) { std::fill(y.begin(), y.end(), value); }

}  // namespace ptn::nn
