#include "nn/iou.h"

#include <algorithm>
#include <string>

#include "nn/launch.h"
#include "nn/stream.h"
#include "ptn_nn_shaders.h"
#include "runtime/error.h"
#include "shaders/iou.h"

namespace ptn::nn {

void iou(rt::Graph& graph, const TensorView& pred, const TensorView& truth, const TensorView& out,
         rt::BufferView counts, float threshold) {
  if (pred.shape.empty() || pred.numel() == 0)
    throw rt::Error("iou: pred has shape " + to_string(pred.shape) + ", expected [N, ...] with N > 0");
  check_shape("iou", "pred", pred, pred.shape);
  check_shape("iou", "truth", truth, pred.shape);
  const std::uint32_t instances = pred.shape[0];
  check_shape("iou", "out", out, {instances});
  if (counts.size < 2ull * instances * sizeof(std::uint32_t))
    throw rt::Error("iou: counts holds " + std::to_string(counts.size / 4) + " uints, " +
                    std::to_string(2ull * instances) + " needed (intersection and union per instance)");
  const std::uint64_t size = pred.numel() / instances;
  // Counts up to 2^24 convert to float exactly.
  if (size > (1u << 24))
    throw rt::Error("iou: " + std::to_string(size) + " elements per instance, at most 2^24 supported");
  rt::Context& context = graph.context();
  rt::KernelSpec spec;
  spec.workgroup = {std::min<std::uint32_t>(256, context.limits().max_workgroup_invocations), 1, 1};
  spec.shared_memory = 2 * sizeof(std::uint32_t);
  // The CPU build reads whole rgba32f texels of each instance.
  const bool cpu = size % 4 == 0 && stream_cpu_takes(context, {pred.view, truth.view});
  check_loop("iou", context, double(size) / (cpu ? 4 : 1) / spec.workgroup[0]);
  const rt::Kernel& k = context.kernel(cpu ? shaders::iou_cpu : shaders::iou, spec);
  graph.dispatch(k, {instances, 1, 1}, {rt::in(pred.view), rt::in(truth.view), rt::out(out.view), rt::out(counts)},
                 shader::IouPush{static_cast<std::uint32_t>(size), threshold},
                 {4.0 * pred.numel(), 8.0 * pred.numel() + 12.0 * instances});
}

void iou_reference(std::span<const float> pred, std::span<const float> truth, std::uint32_t instances, float threshold,
                   std::span<double> iou, std::span<std::uint32_t> counts) {
  const std::size_t size = pred.size() / instances;
  for (std::uint32_t n = 0; n < instances; ++n) {
    std::uint32_t a = 0, u = 0;
    for (std::size_t i = n * size; i < (n + 1) * size; ++i) {
      const bool p = pred[i] > threshold, t = truth[i] > 0.5f;
      a += p && t;
      u += p || t;
    }
    counts[2 * n] = a;
    counts[2 * n + 1] = u;
    iou[n] = u == 0 ? 1.0 : double(a) / u;
  }
}

}  // namespace ptn::nn
