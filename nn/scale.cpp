#include "nn/scale.h"

#include "nn/launch.h"
#include "nn/stream.h"
#include "ptn_nn_shaders.h"
#include "runtime/error.h"
#include "shaders/scale.h"

namespace ptn::nn {

void scale(rt::Graph& graph, const TensorView& x, const TensorView& y, float alpha) {
  check_shape("scale", "x", x, x.shape);
  check_shape("scale", "y", y, x.shape);
  // A partial overlap would let one invocation overwrite another's input.
  if (!in_place_or_disjoint(x.view, y.view, x.bytes()))
    throw rt::Error("scale: x and y overlap without being the same view; pass one view for in place");
  stream(graph, shaders::scale, shaders::scale_cpu, elementwise_spec(graph.context()), x.numel(),
         {{rt::in(x.view)}, {rt::out(y.view)}}, shader::ScalePush{0, alpha}, {1, 8}, "scale");
}

void scale_reference(float alpha, std::span<const float> x, std::span<float> y) {
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = alpha * x[i];
}

}  // namespace ptn::nn
