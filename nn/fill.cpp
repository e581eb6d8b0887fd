#include "nn/fill.h"

#include <algorithm>

#include "nn/launch.h"
#include "ptn_nn_shaders.h"
#include "shaders/fill.h"

namespace ptn::nn {

void fill(rt::Graph& graph, rt::BufferView y, std::uint32_t count, float value) {
  check_floats("fill", "y", y, count);
  const rt::Kernel& k = graph.context().kernel(shaders::fill, elementwise_spec(graph.context()));
  graph.dispatch(k, k.groups_for({count, 1, 1}), {rt::out(y)}, shader::FillPush{count, value},
                 {0, 4.0 * count});
}

void fill_reference(std::span<float> y, float value) { std::fill(y.begin(), y.end(), value); }

}  // namespace ptn::nn
