#include "nn/losses.h"

#include <string>

#include "nn/launch.h"
#include "nn/reduce_sum.h"
#include "nn/stream.h"
#include "ptn_nn_shaders.h"
#include "runtime/error.h"
#include "shaders/losses.h"

namespace ptn::nn {
namespace {

// The elements of pred split as [batch, predictions, plane] against targets [batch, stored, plane].
struct LossGrid {
  std::uint32_t batch, predictions, stored, plane;
};

void check_grad(const char* op, const TensorView& pred, const TensorView& grad) {
  check_shape(op, "grad", grad, pred.shape);
  if (grad.view.buffer == pred.view.buffer && grad.view.offset < pred.view.offset + pred.bytes() &&
      pred.view.offset < grad.view.offset + grad.bytes())
    throw rt::Error(std::string(op) + ": grad overlaps pred");
}

// The loss kernel, then reduce_sum of its terms into `loss`: the CPU build (one term for 8 to
// 64 elements) where the planes are whole chunks of 8 and the views suit it, else the storage
// build (one term an element).
void launch(rt::Graph& graph, const char* op, const LossGrid& g, const TensorView& pred, const TensorView& target,
            rt::BufferView views, bool gather, const TensorView& grad, rt::BufferView loss, const LossOptions& o) {
  check_floats(op, "loss", loss, 1);
  if (pred.numel() > UINT32_MAX || target.numel() > UINT32_MAX)
    throw rt::Error(std::string(op) + ": tensors of more than 2^32-1 elements are not supported");
  rt::Context& context = graph.context();
  const bool cpu = g.plane % 8 == 0 && stream_cpu_takes(context, {pred.view, target.view, grad.view});
  // Chunks of 8 elements an invocation (CPU build): up to 8, while a plane keeps a workgroup's
  // 64 invocations busy.
  std::uint32_t chunks = 8;
  while (chunks > 1 && (g.plane % (8 * chunks) != 0 || g.plane / (8 * chunks) < 64)) chunks /= 2;
  rt::KernelSpec spec = elementwise_spec(context);
  spec.constants = {{3, gather ? 1u : 0u}, {4, o.accumulate ? 1u : 0u}};
  if (cpu) spec.constants.push_back({5, chunks});
  const rt::Kernel& k = context.kernel(cpu ? shaders::losses_cpu : shaders::losses, spec);
  const auto n = static_cast<std::uint32_t>(pred.numel());
  const std::uint32_t terms_count = cpu ? n / (8 * chunks) : n;
  const double bk = double(g.batch) * g.predictions;
  const shader::LossesPush push{g.plane, g.predictions, g.stored, static_cast<float>(o.weight / bk),
                                static_cast<float>(o.weight / (2 * bk))};
  const rt::BufferView terms = graph.scratch(terms_count * sizeof(float), std::string(op) + " terms");
  std::vector<rt::Arg> args{rt::in(pred.view), rt::in(target.view), rt::in(views),
                            o.accumulate ? rt::inout(grad.view) : rt::out(grad.view), rt::out(terms)};
  if (cpu) {
    args[3] = rt::out(grad.view);
    args.push_back(rt::in(grad.view));  // grad_in, read with accumulate: the same floats
  }
  graph.dispatch(k, k.groups_for({cpu ? g.plane / (8 * chunks) : g.plane, g.predictions, g.batch}), std::move(args),
                 push, {5.0 * n, (o.accumulate ? 16.0 : 12.0) * n + 4.0 * terms_count}, op);
  const rt::BufferView scratch =
      graph.scratch(reduce_sum_scratch_bytes(context, terms_count), std::string(op) + " sum");
  reduce_sum(graph, terms, terms_count, scratch, loss);
}

}  // namespace

void projection_loss(rt::Graph& graph, const TensorView& pred, const TensorView& masks, rt::BufferView views,
                     const TensorView& grad, rt::BufferView loss, const LossOptions& options) {
  const char* op = "projection_loss";
  if (pred.shape.size() != 4)
    throw rt::Error("projection_loss: pred has shape " + to_string(pred.shape) + ", expected [B, K, H, W]");
  const Shape& p = pred.shape;
  if (masks.shape.size() != 4 || masks.shape[0] != p[0] || masks.shape[2] != p[2] || masks.shape[3] != p[3] ||
      masks.shape[1] == 0)
    throw rt::Error("projection_loss: masks have shape " + to_string(masks.shape) + ", expected [" +
                    std::to_string(p[0]) + ", V, " + std::to_string(p[2]) + ", " + std::to_string(p[3]) + "]");
  check_shape(op, "pred", pred, p);
  check_shape(op, "masks", masks, masks.shape);
  check_grad(op, pred, grad);
  if (views.size < p[1] * sizeof(std::uint32_t))
    throw rt::Error("projection_loss: views holds " + std::to_string(views.size / 4) + " indices, " +
                    std::to_string(p[1]) + " needed (one per projection)");
  launch(graph, op, {p[0], p[1], masks.shape[1], p[2] * p[3]}, pred, masks, views, true, grad, loss, options);
}

void volume_loss(rt::Graph& graph, const TensorView& pred, const TensorView& target, const TensorView& grad,
                 rt::BufferView loss, const LossOptions& options) {
  const char* op = "volume_loss";
  if (pred.shape.empty() || pred.numel() == 0)
    throw rt::Error("volume_loss: pred has shape " + to_string(pred.shape) + ", expected [B, ...] with B > 0");
  check_shape(op, "pred", pred, pred.shape);
  check_shape(op, "target", target, pred.shape);
  check_grad(op, pred, grad);
  const std::uint32_t batch = pred.shape[0];
  // No gathering: binding 2 takes the target's view, which the kernel does not read as indices.
  launch(graph, op, {batch, 1, 1, static_cast<std::uint32_t>(pred.numel() / batch)}, pred, target, target.view, false,
         grad, loss, options);
}

double projection_loss_reference(std::span<const double> pred, const Shape& pred_shape, std::span<const float> masks,
                                 const Shape& masks_shape, std::span<const std::uint32_t> views, double weight,
                                 std::span<double> grad) {
  const std::uint64_t B = pred_shape[0], K = pred_shape[1], V = masks_shape[1], plane = pred_shape[2] * pred_shape[3];
  const double c = weight / (2.0 * B * K);
  double sum = 0;
  for (std::uint64_t b = 0; b < B; ++b)
    for (std::uint64_t k = 0; k < K; ++k)
      for (std::uint64_t p = 0; p < plane; ++p) {
        const std::uint64_t i = (b * K + k) * plane + p;
        const double d = pred[i] - masks[(b * V + views[k]) * plane + p];
        grad[i] = 2 * c * d;
        sum += d * d;
      }
  return c * sum;
}

double volume_loss_reference(std::span<const double> pred, std::uint32_t batch, std::span<const float> target,
                             double weight, std::span<double> grad) {
  const double c = weight / (2.0 * batch);
  double sum = 0;
  for (std::size_t i = 0; i < pred.size(); ++i) {
    const double d = pred[i] - target[i];
    grad[i] = 2 * c * d;
    sum += d * d;
  }
  return c * sum;
}

}  // namespace ptn::nn
