#include "nn/axpy.h"

#include "nn/launch.h"
#include "nn/stream.h"
#include "ptn_nn_shaders.h"
#include "shaders/axpy.h"

namespace ptn::nn {

void axpy(rt::Graph& graph, float alpha, rt::BufferView x, rt::BufferView y, std::uint32_t count) {
  check_floats("axpy", "x", x, count);
  check_floats("axpy", "y", y, count);
  // y is read and written in place; x partly overlapping it would let one invocation
  // read another's result.
  if (!in_place_or_disjoint(x, y, count * sizeof(float)))
    throw rt::Error("axpy: x and y overlap without being the same view");
  stream(graph, shaders::axpy, shaders::axpy_cpu, elementwise_spec(graph.context()), count,
         {{rt::in(x)}, {rt::in(y)}, {rt::out(y)}}, shader::AxpyPush{0, alpha}, {2, 12}, "axpy");
}

void axpy_reference(float alpha, std::span<const float> x, std::span<float> y) {
  for (std::size_t i = 0; i < y.size(); ++i) y[i] += alpha * x[i];
}

}  // namespace ptn::nn
