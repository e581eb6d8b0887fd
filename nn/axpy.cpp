#include "nn/axpy.h"

#include "nn/launch.h"
#include "ptn_nn_shaders.h"
#include "shaders/axpy.h"

namespace ptn::nn {

void axpy(rt::Graph& graph, float alpha, rt::BufferView x, rt::BufferView y, std::uint32_t count) {
  check_floats("axpy", "x", x, count);
  check_floats("axpy", "y", y, count);
  const rt::Kernel& k = graph.context().kernel(shaders::axpy, elementwise_spec(graph.context()));
  graph.dispatch(k, k.groups_for({count, 1, 1}), {rt::in(x), rt::inout(y)}, shader::AxpyPush{count, alpha},
                 {2.0 * count, 12.0 * count});
}

void axpy_reference(float alpha, std::span<const float> x, std::span<float> y) {
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += alpha * x[i];
}

}  // namespace ptn::nn
