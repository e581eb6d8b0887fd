#include "nn/reduce_sum.h"

#include <algorithm>
#include <vector>

#include "nn/launch.h"
#include "nn/stream.h"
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

std::uint32_t groups_for(const rt::KernelSpec& spec, std::uint32_t count) {
  const std::uint32_t span = group_span(spec);
  return std::max<std::uint32_t>(1, count / span + (count % span != 0));
}

// Scratch: the count of workgroups done, then one partial sum per workgroup.
std::uint64_t counter_bytes(const rt::Context& context) {
  return std::max<std::uint64_t>(sizeof(std::uint32_t), context.limits().min_storage_buffer_offset_alignment);
}

}  // namespace

std::uint64_t reduce_sum_scratch_bytes(const rt::Context& context, std::uint32_t count) {
  return counter_bytes(context) + groups_for(reduce_spec(context), count) * sizeof(float);
}

void reduce_sum(rt::Graph& graph, rt::BufferView x, std::uint32_t count, rt::BufferView scratch, rt::BufferView out) {
  rt::Context& context = graph.context();
  check_floats("reduce_sum", "x", x, count);
  check_floats("reduce_sum", "out", out, 1);
  if (scratch.size < reduce_sum_scratch_bytes(context, count))
    throw rt::Error("reduce_sum: scratch of " + std::to_string(scratch.size) + " bytes, " +
                    std::to_string(reduce_sum_scratch_bytes(context, count)) + " needed");
  const rt::KernelSpec spec = reduce_spec(context);
  const std::uint32_t groups = groups_for(spec, count);
  const rt::BufferView xs{x.buffer, x.offset, std::uint64_t{count} * sizeof(float)};
  // The CPU build reads whole rgba32f texels.
  const bool cpu = count % 4 == 0 && stream_cpu_takes(context, {xs});
  const rt::Kernel& k = context.kernel(cpu ? shaders::reduce_sum_cpu : shaders::reduce_sum, spec);
  const rt::BufferView done{scratch.buffer, scratch.offset, sizeof(std::uint32_t)};
  const rt::BufferView partials{scratch.buffer, scratch.offset + counter_bytes(context), groups * sizeof(float)};
  // The kernel leaves the count at 0 for its next run.
  context.upload(done, std::vector<std::uint32_t>{0});
  graph.dispatch(k, {groups, 1, 1},
                 {rt::in(xs), rt::out(rt::BufferView{out.buffer, out.offset, sizeof(float)}), rt::inout(partials),
                  rt::inout(done)},
                 shader::ReduceSumPush{count, groups}, {double(count), 4.0 * count}, "reduce_sum");
}

double reduce_sum_reference(std::span<const float> x) {
  double s = 0;
  for (float v : x) s += v;
  return s;
}

}  // namespace ptn::nn
