#include "nn/concat.h"

#include <algorithm>
#include <string>
#include <vector>

#include "nn/launch.h"
#include "ptn_nn_shaders.h"
#include "runtime/error.h"
#include "shaders/concat.h"

namespace ptn::nn {
namespace {

// Checks that t is [batch, width > 0] (batch 0: any batch > 0) and returns the width.
std::uint32_t check_matrix(const char* op, const char* arg, const TensorView& t, std::uint32_t batch) {
  const Shape& s = t.shape;
  if (s.size() != 2 || s[0] == 0 || s[1] == 0 || (batch && s[0] != batch))
    throw rt::Error(std::string(op) + ": " + arg + " has shape " + to_string(s) + ", expected " +
                    (batch ? "[" + std::to_string(batch) + ", width] with width > 0" : "[B, width] with B, width > 0"));
  // The shaders' 32-bit indices and loop steps stay below 2^31.
  if (t.numel() >= (1ull << 30))
    throw rt::Error(std::string(op) + ": " + arg + " has " + std::to_string(t.numel()) +
                    " elements, at most 2^30 - 1 supported");
  check_shape(op, arg, t, s);
  return s[1];
}

bool aligned(const TensorView& t) { return t.view.offset % 16 == 0; }

// One launch of `units` invocations' work (strided_groups).
template <class Push>
void launch(rt::Graph& graph, const char* op, const rt::ShaderCode& code, bool wide, bool accumulate,
            std::uint64_t units, std::vector<rt::Arg> args, Push push, rt::Work work, std::string name) {
  rt::Context& context = graph.context();
  rt::KernelSpec spec = elementwise_spec(context);
  spec.constants = {{3, wide ? 1u : 0u}};
  if (accumulate) spec.constants.push_back({4, 1u});  // kAccumulate, the backward's only
  const StridedGroups s = strided_groups(op, context, spec, units);
  push.stride = s.stride;
  graph.dispatch(context.kernel(code, spec), {s.groups, 1, 1}, std::move(args), push, work, std::move(name));
}

// dx (+)= dy's columns [offset, offset + dx's width), in units of 4 floats where all line up.
void backward_one(rt::Graph& graph, const TensorView& dy, const TensorView& dx, std::uint32_t offset, bool accumulate,
                  const char* name) {
  const std::uint32_t row = dy.shape[1], width = dx.shape[1];
  const bool wide = row % 4 == 0 && width % 4 == 0 && offset % 4 == 0 && aligned(dy) && aligned(dx);
  const std::uint32_t unit = wide ? 4 : 1;
  const shader::ConcatBackwardPush push{static_cast<std::uint32_t>(dx.numel() / unit), width / unit, row / unit,
                                        offset / unit, 0};
  launch(graph, "concat_backward", shaders::concat_backward, wide, accumulate, push.count,
         {rt::in(exact_view(dy)), accumulate ? rt::inout(exact_view(dx)) : rt::out(exact_view(dx))}, push,
         {accumulate ? double(dx.numel()) : 0.0, double((accumulate ? 3 : 2) * dx.bytes())}, name);
}

}  // namespace

void concat_forward(rt::Graph& graph, const TensorView& x1, const TensorView& x2, const TensorView& y) {
  const char* op = "concat_forward";
  const std::uint32_t a = check_matrix(op, "x1", x1, 0), batch = x1.shape[0];
  const std::uint32_t c = check_matrix(op, "x2", x2, batch);
  check_matrix(op, "y", y, batch);
  check_shape(op, "y", y, {batch, a + c});
  check_no_overlap(op, "y", y, "x1", x1);
  check_no_overlap(op, "y", y, "x2", x2);
  const bool wide = a % 4 == 0 && c % 4 == 0 && aligned(x1) && aligned(x2) && aligned(y);
  const std::uint32_t unit = wide ? 4 : 1;
  const shader::ConcatPush push{static_cast<std::uint32_t>(y.numel() / unit),
                                static_cast<std::uint32_t>(x1.numel() / unit), a / unit, c / unit, 0};
  launch(graph, op, shaders::concat_forward, wide, false, push.count,
         {rt::in(exact_view(x1)), rt::in(exact_view(x2)), rt::out(exact_view(y))}, push, {0, 2.0 * y.bytes()}, op);
}

void concat_backward(rt::Graph& graph, const TensorView& dy, const TensorView& dx1, const TensorView& dx2,
                     bool accumulate1, bool accumulate2) {
  const char* op = "concat_backward";
  const std::uint32_t d = check_matrix(op, "dy", dy, 0), batch = dy.shape[0];
  const bool want1 = dx1.view.buffer != nullptr, want2 = dx2.view.buffer != nullptr;
  const std::uint32_t a = want1 ? check_matrix(op, "dx1", dx1, batch) : 0;
  const std::uint32_t c = want2 ? check_matrix(op, "dx2", dx2, batch) : 0;
  if (want1 && want2 && a + c != d)
    throw rt::Error(std::string(op) + ": dy has shape " + to_string(dy.shape) + ", expected " +
                    to_string({batch, a + c}) + " (dx1's width + dx2's)");
  if (!(want1 && want2) && std::max(a, c) >= d)
    throw rt::Error(std::string(op) + ": dy has shape " + to_string(dy.shape) + ", expected [" + std::to_string(batch) +
                    ", D] with D > " + std::to_string(std::max(a, c)) + " (" + (want1 ? "dx1" : "dx2") +
                    "'s width, and the other's > 0)");
  if (want1) check_no_overlap(op, "dx1", dx1, "dy", dy);
  if (want2) check_no_overlap(op, "dx2", dx2, "dy", dy);
  if (want1 && want2) check_no_overlap(op, "dx1", dx1, "dx2", dx2);
  if (want1) backward_one(graph, dy, dx1, 0, accumulate1, "concat_backward dx1");
  if (want2) backward_one(graph, dy, dx2, d - c, accumulate2, "concat_backward dx2");
}

void concat_forward_reference(std::span<const double> x1, std::span<const double> x2, std::uint32_t batch,
                              std::span<double> y) {
  const std::size_t a = x1.size() / batch, c = x2.size() / batch;
  for (std::size_t b = 0; b < batch; ++b) {
    std::copy_n(x1.begin() + b * a, a, y.begin() + b * (a + c));
    std::copy_n(x2.begin() + b * c, c, y.begin() + b * (a + c) + a);
  }
}

void concat_backward_reference(std::span<const double> dy, std::uint32_t batch, std::span<double> dx1,
                               std::span<double> dx2) {
  const std::size_t a = dx1.size() / batch, c = dx2.size() / batch;
  for (std::size_t b = 0; b < batch; ++b) {
    std::copy_n(dy.begin() + b * (a + c), a, dx1.begin() + b * a);
    std::copy_n(dy.begin() + b * (a + c) + a, c, dx2.begin() + b * c);
  }
}

}  // namespace ptn::nn
