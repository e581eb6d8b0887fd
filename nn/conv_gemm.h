// Launchers of the convolution GEMM shaders (conv_gather, conv_col, conv_col2im,
// conv_weight_grad, bias_grad) that conv2d, conv_transpose3d and linear are built
// from. The geometry is a regular 3-D convolution between a "large" and a "small"
// side: large = small * stride - pad + tap, per axis (see shaders/conv.h).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "nn/activation.h"
#include "runtime/graph.h"

namespace ptn::nn {

// How the GEMM core runs (shaders/gemm.glsl): Auto picks Tiled on GPUs, and on CPU
// devices Lanes, or Columns for GEMMs of fewer than 32 rows (a Lanes workgroup covers 8 x lanes).
enum class GemmVariant { Auto, Lanes, Tiled, Columns };
// The variant that runs for `v` on this device, for a GEMM of `rows` rows (M): Auto
// resolved, Lanes where the device lacks Tiled's workgroup size or shared memory.
GemmVariant resolve_variant(const rt::Context& ctx, GemmVariant v, std::uint64_t rows = UINT64_MAX);

using Dims3 = std::array<std::uint32_t, 3>;

struct ConvGeometry {
  std::uint32_t batch = 1, small_c = 1, large_c = 1;
  Dims3 small{1, 1, 1}, large{1, 1, 1}, kernel{1, 1, 1}, stride{1, 1, 1}, pad{0, 0, 0};

  std::uint64_t small_size() const { return std::uint64_t{small[0]} * small[1] * small[2]; }
  std::uint64_t large_size() const { return std::uint64_t{large[0]} * large[1] * large[2]; }
  std::uint64_t taps() const { return std::uint64_t{kernel[0]} * kernel[1] * kernel[2]; }
  // Multiply-adds of the convolution (every tap of every small position).
  double macs() const { return double(batch) * small_c * large_c * double(small_size()) * double(taps()); }
};

struct ConvOptions {
  Activation activation = Activation::None;
  bool accumulate = false;  // add to the output instead of overwriting it
  GemmVariant variant = GemmVariant::Auto;
  std::string name;   // node name in profiles
  bool flip = false;  // conv_gather: weight [large_c][small_c][taps], taps reversed
};

// Options for a launch of a layer whose params carry a GemmVariant `variant`.
template <class Params>
ConvOptions conv_options(const Params& p, const char* name, bool accumulate = false,
                         Activation activation = Activation::None) {
  return {activation, accumulate, p.variant, name};
}

// out_small = act(bias + sum W * large) (bias may be an empty view); with o.flip, the
// weight read transposed and flipped (the backward-data of a stride-1 convolution).
void conv_gather(rt::Graph& g, const ConvGeometry& geo, rt::BufferView weight, rt::BufferView large,
                 rt::BufferView bias, rt::BufferView out_small, const ConvOptions& o);
// large = act(bias + transposed convolution of small), through a column buffer the graph keeps.
void conv_scatter(rt::Graph& g, const ConvGeometry& geo, rt::BufferView weight, rt::BufferView small,
                  rt::BufferView bias, rt::BufferView out_large, const ConvOptions& o);
// grad (+)= sum over batch and positions of small * shifted large: the weight gradient.
void conv_weight_grad(rt::Graph& g, const ConvGeometry& geo, rt::BufferView small, rt::BufferView large,
                      rt::BufferView grad, const ConvOptions& o);
// db (+)= sum over batch and positions of dy, dy being [batch][channels][positions].
void bias_grad(rt::Graph& g, std::uint32_t batch, std::uint32_t channels, std::uint64_t positions, rt::BufferView dy,
               rt::BufferView db, bool accumulate, std::string name);

}  // namespace ptn::nn
