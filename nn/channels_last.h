// channels_last: a [batch][channels][positions] array rewritten as [batch][positions]
// [channels] (shaders/channels_last.comp). conv_weight_grad reads its A from such a copy
// on CPU devices where the positions are no multiple of 4, so that the lanes GEMM loads
// A 4 floats a texel instead of one (nn/conv_gemm.cpp).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "runtime/graph.h"

namespace ptn::nn {

// Adds a launch writing y[b][s][c] = x[b][c][s]; x and y hold batch * channels *
// positions floats each and lie apart.
void channels_last(rt::Graph& g, std::uint32_t batch, std::uint32_t channels, std::uint64_t positions, rt::BufferView x,
                   rt::BufferView y, std::string name = "channels_last");

// The same on the CPU.
std::vector<double> channels_last_reference(std::span<const double> x, std::uint32_t batch, std::uint32_t channels,
                                            std::uint64_t positions);

}  // namespace ptn::nn
