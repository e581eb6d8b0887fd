// reduce_sum: out[0] = sum of x[0..count) (reduce_sum.comp: one dispatch, whose last
// workgroup to finish adds the others' partial sums).
#pragma once

#include <cstdint>
#include <span>

#include "runtime/graph.h"

namespace ptn::nn {

// Bytes of scratch reduce_sum needs for `count` inputs on this graph's device.
std::uint64_t reduce_sum_scratch_bytes(const rt::Context& context, std::uint32_t count);

// Adds the launches summing x[0..count) into out (one float).
void reduce_sum(rt::Graph& graph, rt::BufferView x, std::uint32_t count, rt::BufferView scratch, rt::BufferView out);

// CPU reference, accumulated in double.
double reduce_sum_reference(std::span<const float> x);

}  // namespace ptn::nn
