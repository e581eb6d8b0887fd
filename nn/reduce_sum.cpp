#include "nn/reduce_sum.h"

#include <algorithm>
#include <vector>

#include "nn/launch.h"
#include "ptn_nn_shaders.h"
#include "shaders/reduce_sum.h"

namespace ptn::nn {
namespace {

// vec4s each invocation adds before the tree (64 floats), which amortises the tree and
// the workgroup: on lavapipe 147456 floats take 0.19 ms instead of 1.1 with one each.
constexpr std::uint32_t kVec4PerInvocation = 16;

// Workgroup of up to 256; shared slots for the smallest subgroup size the device may use.
rt::KernelSpec reduce_spec(const rt::Context& context) {
  const rt::Limits& l = context.limits();
  rt::KernelSpec spec;
  const std::uint32_t wg = std::min<std::uint32_t>(256, l.max_workgroup_invocations);
  const std::uint32_t slots = std::max<std::uint32_t>(1, wg / std::max<std::uint32_t>(1, l.min_subgroup_size));
  spec.workgroup = {wg, 1, 1};
  spec.constants = {{3, slots}, {4, kVec4PerInvocation}};
  spec.shared_memory = slots * sizeof(float);
  return spec;
}

// Inputs one workgroup sums.
std::uint32_t group_span(const rt::KernelSpec& spec) { return spec.workgroup[0] * 4 * kVec4PerInvocation; }

// Sizes of the partial-sum arrays of each pass but the last, which writes `out`.
std::vector<std::uint32_t> pass_sizes(std::uint32_t count, std::uint32_t span) {
  std::vector<std::uint32_t> sizes;
  for (std::uint32_t n = (count + span - 1) / span; n > 1; n = (n + span - 1) / span) sizes.push_back(n);
  return sizes;
}

std::uint64_t align_floats(std::uint64_t floats, std::uint64_t alignment_bytes) {
  const std::uint64_t a = std::max<std::uint64_t>(1, alignment_bytes / sizeof(float));
  return (floats + a - 1) / a * a;
}

}  // namespace

std::uint64_t reduce_sum_scratch_bytes(const rt::Context& context, std::uint32_t count) {
  std::uint64_t floats = 0;
  for (std::uint32_t n : pass_sizes(count, group_span(reduce_spec(context))))
    floats += align_floats(n, context.limits().min_storage_buffer_offset_alignment);
  return std::max<std::uint64_t>(floats, 1) * sizeof(float);
}

void reduce_sum(rt::Graph& graph, rt::BufferView x, std::uint32_t count, rt::BufferView scratch, rt::BufferView out) {
  rt::Context& context = graph.context();
  check_floats("reduce_sum", "x", x, count);
  check_floats("reduce_sum", "out", out, 1);
  if (scratch.size < reduce_sum_scratch_bytes(context, count))
    throw rt::Error("reduce_sum: scratch of " + std::to_string(scratch.size) + " bytes, " +
                    std::to_string(reduce_sum_scratch_bytes(context, count)) + " needed");
  const rt::Kernel& k = context.kernel(shaders::reduce_sum, reduce_spec(context));
  rt::BufferView src = x;
  std::uint32_t n = count;
  std::uint64_t offset = scratch.offset;
  for (std::uint32_t partials : pass_sizes(count, group_span(k.spec()))) {
    const rt::BufferView dst{scratch.buffer, offset, partials * sizeof(float)};
    graph.dispatch(k, {partials, 1, 1}, {rt::in(src), rt::out(dst)}, shader::ReduceSumPush{n}, {double(n), 4.0 * n},
                   "reduce_sum");
    offset += align_floats(partials, context.limits().min_storage_buffer_offset_alignment) * sizeof(float);
    src = dst;
    n = partials;
  }
  graph.dispatch(k, {1, 1, 1}, {rt::in(src), rt::out(rt::BufferView{out.buffer, out.offset, sizeof(float)})},
                 shader::ReduceSumPush{n}, {double(n), 4.0 * n}, "reduce_sum");
}

double reduce_sum_reference(std::span<const float> x) {
  double s = 0;
  for (float v : x) s += v;
  return s;
}

}  // namespace ptn::nn
