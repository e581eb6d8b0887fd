// Helpers shared by the launchers in nn/.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>

#include "nn/tensor.h"
#include "runtime/context.h"
#include "runtime/error.h"
#include "runtime/graph.h"

namespace ptn::nn {

// Throws unless `view` holds at least `count` floats.
inline void check_floats(const char* op, const char* arg, const rt::BufferView& view, std::uint64_t count) {
  if (view.size < count * sizeof(float))
    throw rt::Error(std::string(op) + ": " + arg + " holds " + std::to_string(view.size / sizeof(float)) + " floats, " +
                    std::to_string(count) + " needed");
}

// True when the first `bytes` of a and b are the same range or do not overlap: what a
// kernel allows whose invocation i reads element i of one before writing element i of the other.
inline bool in_place_or_disjoint(const rt::BufferView& a, const rt::BufferView& b, std::uint64_t bytes) {
  if (a.buffer != b.buffer || a.offset == b.offset) return true;
  return a.offset + bytes <= b.offset || b.offset + bytes <= a.offset;
}

// The tensor's bytes of its view, for binding exactly what a kernel touches.
inline rt::BufferView exact_view(const TensorView& t) { return {t.view.buffer, t.view.offset, t.bytes()}; }

// Throws unless the views' bytes lie apart.
inline void check_no_overlap(const char* op, const char* a_arg, const rt::BufferView& a, const char* b_arg,
                             const rt::BufferView& b) {
  if (rt::overlaps(a, b)) throw rt::Error(std::string(op) + ": " + a_arg + " and " + b_arg + " overlap");
}
inline void check_no_overlap(const char* op, const char* a_arg, const TensorView& a, const char* b_arg,
                             const TensorView& b) {
  check_no_overlap(op, a_arg, exact_view(a), b_arg, exact_view(b));
}

// Throws unless `trips` loop iterations per invocation stay within the device's limit.
inline void check_loop(const char* op, const rt::Context& context, double trips) {
  if (trips > context.limits().max_loop_iterations)
    throw rt::Error(std::string(op) + ": an invocation would loop " + std::to_string(static_cast<long long>(trips)) +
                    " times, more than the device's " + std::to_string(context.limits().max_loop_iterations) +
                    " (lavapipe ends longer loops); use a smaller batch");
}

// One invocation per element: 64 wide, or the device's maximum if smaller.
inline rt::KernelSpec elementwise_spec(const rt::Context& context) {
  rt::KernelSpec spec;
  spec.workgroup = {std::min<std::uint32_t>(64, context.limits().max_workgroup_invocations), 1, 1};
  return spec;
}

// Workgroups for `units` invocations' work, at most maxComputeWorkGroupCount[0] of them (a
// dispatch the graph splits into parts binds whole views without barriers between the
// parts, which synchronization validation reports), each invocation looping over t,
// t + stride, ... within the device's loop limit.
struct StridedGroups {
  std::uint32_t groups, stride;
};
inline StridedGroups strided_groups(const char* op, const rt::Context& context, const rt::KernelSpec& spec,
                                    std::uint64_t units) {
  const std::uint64_t wg = spec.workgroup[0];
  const std::uint64_t groups =
      std::clamp<std::uint64_t>((units + wg - 1) / wg, 1, context.limits().max_workgroup_count[0]);
  check_loop(op, context, double((units + groups * wg - 1) / (groups * wg)));
  return {static_cast<std::uint32_t>(groups), static_cast<std::uint32_t>(groups * wg)};
}

// Whether a kernel's CPU build, which reads `view` as texel buffers, runs: on CPU devices
// (lavapipe loads a texel without its loop over the lanes), where the view fits one.
inline bool cpu_reads_texels(const rt::Context& context, const rt::BufferView& view) {
  return context.info().type == "CPU" && rt::fits_texel_view(context.limits(), view);
}

// Whether the device is lavapipe of Mesa 25 or later, whose code differs from Mesa 22.3's
// where the kernels' variants care: its shuffles loop over the lanes and its texel fetches
// are calls (docs/benchmarks.md).
inline bool mesa25_lavapipe(const rt::Context& context) {
  return context.info().type == "CPU" && context.info().mesa_release >= 2500;
}

// Invocations of a workgroup that is one subgroup (the lanes kernels for CPU devices), at
// most 64 and the device's maximum.
inline std::uint32_t subgroup_workgroup(const rt::Context& context) {
  return std::min(std::clamp<std::uint32_t>(context.limits().subgroup_size, 1, 64),
                  context.limits().max_workgroup_invocations);
}

}  // namespace ptn::nn
