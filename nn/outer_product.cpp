#include "nn/outer_product.h"

#include <string>

#include "nn/launch.h"
#include "ptn_nn_shaders.h"
#include "runtime/error.h"
#include "shaders/outer_product.h"

namespace ptn::nn {
namespace {

struct OuterDims {
  std::uint32_t batch, rows, cols;  // B, I, J
};

OuterDims dims(const char* op, const TensorView& x1, const TensorView& x2) {
  const Shape &a = x1.shape, &b = x2.shape;
  if (a.size() != 2 || b.size() != 2 || a[0] != b[0] || a[0] == 0 || a[1] == 0 || b[1] == 0)
    throw rt::Error(std::string(op) + ": x1 and x2 must be [B, I] and [B, J] with B, I, J > 0, got " + to_string(a) +
                    " and " + to_string(b));
  if (std::uint64_t{a[0]} * a[1] * b[1] > UINT32_MAX)
    throw rt::Error(std::string(op) + ": B*I*J of " + to_string(a) + " and " + to_string(b) + " exceeds 2^32-1");
  check_shape(op, "x1", x1, a);
  check_shape(op, "x2", x2, b);
  return {a[0], a[1], b[1]};
}

// Workgroup row y is the batch entry. A count beyond the device's would be split by the
// graph into dispatches binding whole views without barriers between them, which
// synchronization validation reports, so it is an error instead.
std::array<std::uint32_t, 3> groups(const char* op, const rt::Kernel& k, const rt::Context& ctx,
                                    std::uint32_t per_entry, std::uint32_t batch) {
  const std::array<std::uint32_t, 3> g = k.groups_for({per_entry, batch, 1});
  const auto& max = ctx.limits().max_workgroup_count;
  if (g[0] > max[0] || g[1] > max[1])
    throw rt::Error(std::string(op) + ": needs " + std::to_string(g[0]) + " x " + std::to_string(g[1]) +
                    " workgroups, more than the device's " + std::to_string(max[0]) + " x " + std::to_string(max[1]) +
                    " (maxComputeWorkGroupCount); use a smaller batch");
  return g;
}

// Throws unless `trips` loop iterations stay within the device's limit (check_loop's
// advice, a smaller batch, does not apply: the loops run over a factor's floats).
void check_trips(const char* op, const rt::Context& ctx, std::uint32_t trips, const char* over) {
  if (trips > ctx.limits().max_loop_iterations)
    throw rt::Error(std::string(op) + ": an invocation would loop " + std::to_string(trips) + " times over " + over +
                    ", more than the device's " + std::to_string(ctx.limits().max_loop_iterations) +
                    " (lavapipe ends longer loops)");
}

// dx[b][p] (+)= sum_q dz[b][p*stride_p + q*stride_q] * other[b][q] (outer_product.h).
void backward_pass(rt::Graph& graph, const char* name, const TensorView& dz, const TensorView& other,
                   const TensorView& dx, shader::OuterProductBackwardPush push, bool accumulate, const char* over) {
  rt::Context& ctx = graph.context();
  check_trips(name, ctx, push.terms, over);
  rt::KernelSpec spec = elementwise_spec(ctx);
  spec.constants = {{3, accumulate ? 1u : 0u}};
  const rt::Kernel& k = ctx.kernel(shaders::outer_product_backward, spec);
  const double batch = dx.shape[0], n = double(dz.numel());
  graph.dispatch(k, groups(name, k, ctx, push.count, dx.shape[0]),
                 {rt::in(dz.view), rt::in(other.view), accumulate ? rt::inout(dx.view) : rt::out(dx.view)}, push,
                 {2 * n, 4 * (n + batch * push.terms + double(dx.numel()) * (accumulate ? 2 : 1))}, name);
}

}  // namespace

void outer_product_forward(rt::Graph& graph, const TensorView& x1, const TensorView& x2, const TensorView& z) {
  const char* op = "outer_product_forward";
  const OuterDims d = dims(op, x1, x2);
  check_shape(op, "z", z, {d.batch, d.rows * d.cols});
  check_no_overlap(op, "z", z, "x1", x1);
  check_no_overlap(op, "z", z, "x2", x2);
  rt::Context& ctx = graph.context();
  check_trips(op, ctx, d.cols, "J");
  const rt::Kernel& k = ctx.kernel(shaders::outer_product_forward, elementwise_spec(ctx));
  const double n = double(z.numel());
  graph.dispatch(k, groups(op, k, ctx, d.rows, d.batch), {rt::in(x1.view), rt::in(x2.view), rt::out(z.view)},
                 shader::OuterProductForwardPush{d.rows, d.cols},
                 {n, 4 * (n + double(x1.numel()) + double(x2.numel()))}, op);
}

void outer_product_backward(rt::Graph& graph, const TensorView& dz, const TensorView& x1, const TensorView& x2,
                            const TensorView& dx1, const TensorView& dx2, OuterProductAccumulate accumulate) {
  const char* op = "outer_product_backward";
  const OuterDims d = dims(op, x1, x2);
  check_shape(op, "dz", dz, {d.batch, d.rows * d.cols});
  const bool want1 = dx1.view.buffer != nullptr, want2 = dx2.view.buffer != nullptr;
  auto check_grad = [&](const char* name, const TensorView& dx, const Shape& shape) {
    check_shape(op, name, dx, shape);
    check_no_overlap(op, name, dx, "dz", dz);
    check_no_overlap(op, name, dx, "x1", x1);
    check_no_overlap(op, name, dx, "x2", x2);
  };
  if (want1) check_grad("dx1", dx1, x1.shape);
  if (want2) check_grad("dx2", dx2, x2.shape);
  if (want1 && want2) check_no_overlap(op, "dx1", dx1, "dx2", dx2);
  if (want1)
    backward_pass(graph, "outer_product_backward dx1", dz, x2, dx1, {d.rows, d.cols, d.cols, 1}, accumulate.dx1, "J");
  if (want2)
    backward_pass(graph, "outer_product_backward dx2", dz, x1, dx2, {d.cols, d.rows, 1, d.cols}, accumulate.dx2, "I");
}

std::vector<double> outer_product_forward_reference(const std::vector<double>& x1, const std::vector<double>& x2,
                                                    std::uint32_t batch) {
  const std::size_t I = x1.size() / batch, J = x2.size() / batch;
  std::vector<double> z(batch * I * J);
  for (std::size_t b = 0; b < batch; ++b)
    for (std::size_t i = 0; i < I; ++i)
      for (std::size_t j = 0; j < J; ++j) z[(b * I + i) * J + j] = x1[b * I + i] * x2[b * J + j];
  return z;
}

OuterProductReferenceGrads outer_product_backward_reference(const std::vector<double>& dz,
                                                            const std::vector<double>& x1,
                                                            const std::vector<double>& x2, std::uint32_t batch) {
  const std::size_t I = x1.size() / batch, J = x2.size() / batch;
  OuterProductReferenceGrads g{std::vector<double>(x1.size(), 0.0), std::vector<double>(x2.size(), 0.0)};
  for (std::size_t b = 0; b < batch; ++b)
    for (std::size_t i = 0; i < I; ++i)
      for (std::size_t j = 0; j < J; ++j) {
        const double d = dz[(b * I + i) * J + j];
        g.dx1[b * I + i] += d * x2[b * J + j];
        g.dx2[b * J + j] += d * x1[b * I + i];
      }
  return g;
}

}  // namespace ptn::nn
