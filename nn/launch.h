// Helpers shared by the launchers in nn/.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>

#include "runtime/context.h"
#include "runtime/error.h"
#include "runtime/graph.h"

namespace ptn::nn {

// Throws unless `view` holds at least `count` floats.
inline void check_floats(const char* op, const char* arg, const rt::BufferView& view, std::uint64_t count) {
  if (view.size < count * sizeof(float))
    throw rt::Error(std::string(op) + ": " + arg + " holds " + std::to_string(view.size / sizeof(float)) +
                    " floats, " + std::to_string(count) + " needed");
}

// True when the first `bytes` of a and b are the same range or do not overlap: what a
// kernel allows whose invocation i reads element i of one before writing element i of the other.
inline bool in_place_or_disjoint(const rt::BufferView& a, const rt::BufferView& b, std::uint64_t bytes) {
  if (a.buffer != b.buffer || a.offset == b.offset) return true;
  return a.offset + bytes <= b.offset || b.offset + bytes <= a.offset;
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

// Invocations of a workgroup that is one subgroup (the lanes kernels for CPU devices), at
// most 64 and the device's maximum.
inline std::uint32_t subgroup_workgroup(const rt::Context& context) {
  return std::min(std::clamp<std::uint32_t>(context.limits().subgroup_size, 1, 64),
                  context.limits().max_workgroup_invocations);
}

}  // namespace ptn::nn
