// Push constants of the convolution kernels (conv_gather, conv_col, conv_col2im,
// conv_weight_grad, bias_grad), shared by conv2d, conv_transpose3d and linear.
//
// Every one of those is written with the geometry of a regular 3-D convolution
// between a "large" side and a "small" side: large position = small position *
// stride - pad + tap, per axis. conv2d (depth 1) reads large x and writes small y;
// conv_transpose3d reads small x and writes large y; linear is 1x1x1 with one
// position. Weights are [small channels][large channels][kd][kh][kw] in both
// cases, which is PyTorch's Conv2d [out, in, kh, kw] and ConvTranspose3d
// [in, out, kd, kh, kw].
#ifndef PTN_CONV_H
#define PTN_CONV_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct ConvPush {
  uint batch;
  uint small_c, small_d, small_h, small_w;
  uint large_c, large_d, large_h, large_w;
  uint k_d, k_h, k_w;
  uint s_d, s_h, s_w;
  uint p_d, p_h, p_w;
  uint activation;   // kActivation* of the output (forward kernels; activation.h)
  uint flags;        // CONV_FLAG_*
  uint k_begin;      // GEMM kernels: the part [k_begin, k_begin + k_count) of the sum
  uint k_count;      // this dispatch adds (lavapipe caps loops at 65535 iterations)
  uint n_tiles;      // GEMM lanes variant: 8-column tiles per workgroup
  uint batch_begin;  // conv_col and conv_col2im: the objects [batch_begin, batch_begin + batch)
};
PTN_SHADER_NAMESPACE_END

#define CONV_FLAG_BIAS 1u            // add bias[channel of the output]
#define CONV_FLAG_ACCUMULATE 2u      // out = act(out + sum + bias) instead of act(sum + bias)
#define CONV_FLAG_DIRECT 4u          // conv_col: 1x1x1 kernel, stride 1, no pad: write the large tensor directly
#define CONV_FLAG_FLIP 8u            // conv_gather: weight [large_c][small_c][taps], taps reversed
#define CONV_FLAG_CHANNELS_LAST 16u  // conv_weight_grad: small as [batch][positions][small_c]
#define CONV_FLAG_PADDED_A 32u       // conv_gather, conv_weight_grad: A's rows CONV_A_PAD floats longer
#define CONV_A_PAD 16u
// Floats of a block of conv_col's blocked columns (kColBlocks): k_w x small_w entries,
// rounded up to whole rgba32f texels.
#define CONV_COL_BLOCK(k_w, small_w) (((k_w) * (small_w) + 3) / 4 * 4)

#endif
