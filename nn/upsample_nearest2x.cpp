#include "nn/upsample_nearest2x.h"

#include <algorithm>
#include <string>
#include <vector>

#include "nn/launch.h"
#include "ptn_nn_shaders.h"
#include "runtime/error.h"
#include "shaders/upsample_nearest2x.h"

namespace ptn::nn {
namespace {

// Checks that `small` (x or dx) is [B, C, H, W] and `large` (y or dy) its upsampled shape, disjoint.
void check_shapes(const char* op, const char* small_arg, const TensorView& small, const char* large_arg,
                  const TensorView& large) {
  const Shape& s = small.shape;
  if (s.size() != 4 || std::count(s.begin(), s.end(), 0u))
    throw rt::Error(std::string(op) + ": " + small_arg + " has shape " + to_string(s) +
                    ", expected [B, C, H, W] with every dimension > 0");
  // The shaders' 32-bit indices and loop steps stay below 2^31.
  if (small.numel() >= (1ull << 29))
    throw rt::Error(std::string(op) + ": " + small_arg + " has " + std::to_string(small.numel()) +
                    " elements, at most 2^29 - 1 supported");
  check_shape(op, small_arg, small, s);
  check_shape(op, large_arg, large, upsample_nearest2x_shape(s));
  check_no_overlap(op, small_arg, small, large_arg, large);
}

// One launch over the units of `small` (x or dx) (strided_groups).
void launch(rt::Graph& graph, const char* op, const rt::ShaderCode& code, const TensorView& small,
            const TensorView& large, std::vector<rt::Arg> args, bool accumulate, rt::Work work) {
  rt::Context& context = graph.context();
  const std::uint32_t w = small.shape[3];
  // vec4s where rows are whole vec4s and both views start on one.
  const bool wide = w % 4 == 0 && small.view.offset % 16 == 0 && large.view.offset % 16 == 0;
  rt::KernelSpec spec = elementwise_spec(context);
  spec.constants = {{3, wide ? 1u : 0u}};
  if (accumulate) spec.constants.push_back({4, 1u});  // kAccumulate, the backward's only
  const std::uint64_t units = wide ? small.numel() / 4 : small.numel();
  const StridedGroups s = strided_groups(op, context, spec, units);
  const shader::UpsampleNearest2xPush push{static_cast<std::uint32_t>(units), w, s.stride};
  graph.dispatch(context.kernel(code, spec), {s.groups, 1, 1}, std::move(args), push, work, op);
}

}  // namespace

Shape upsample_nearest2x_shape(const Shape& x) {
  if (x.size() != 4) throw rt::Error("upsample_nearest2x: shape " + to_string(x) + " is not [B, C, H, W]");
  return {x[0], x[1], 2 * x[2], 2 * x[3]};
}

void upsample_nearest2x_forward(rt::Graph& graph, const TensorView& x, const TensorView& y) {
  const char* op = "upsample_nearest2x_forward";
  check_shapes(op, "x", x, "y", y);
  launch(graph, op, shaders::upsample_nearest2x_forward, x, y, {rt::in(exact_view(x)), rt::out(exact_view(y))}, false,
         {0, double(x.bytes() + y.bytes())});
}

void upsample_nearest2x_backward(rt::Graph& graph, const TensorView& dy, const TensorView& dx, bool accumulate) {
  const char* op = "upsample_nearest2x_backward";
  check_shapes(op, "dx", dx, "dy", dy);
  launch(graph, op, shaders::upsample_nearest2x_backward, dx, dy,
         {rt::in(exact_view(dy)), accumulate ? rt::inout(exact_view(dx)) : rt::out(exact_view(dx))}, accumulate,
         {(accumulate ? 4.0 : 3.0) * dx.numel(), double(dy.bytes() + (accumulate ? 2 : 1) * dx.bytes())});
}

void upsample_nearest2x_forward_reference(std::span<const double> x, const Shape& xs, std::span<double> y) {
  const std::size_t rows = std::size_t{xs[0]} * xs[1] * xs[2], w = xs[3];
  for (std::size_t r = 0; r < 2 * rows; ++r)
    for (std::size_t j = 0; j < 2 * w; ++j) y[r * 2 * w + j] = x[r / 2 * w + j / 2];
}

void upsample_nearest2x_backward_reference(std::span<const double> dy, const Shape& xs, std::span<double> dx) {
  const std::size_t rows = std::size_t{xs[0]} * xs[1] * xs[2], w = xs[3];
  std::fill(dx.begin(), dx.end(), 0.0);
  for (std::size_t r = 0; r < 2 * rows; ++r)
    for (std::size_t j = 0; j < 2 * w; ++j) dx[r / 2 * w + j / 2] += dy[r * 2 * w + j];
}

}  // namespace ptn::nn
