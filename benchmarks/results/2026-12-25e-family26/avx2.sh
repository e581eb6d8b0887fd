#!/usr/bin/env bash
# Lavapipe as on a host without AVX-512 (as the family-25 Zen 3 hosts of issue 14):
# GALLIUM_OVERRIDE_CPU_CAPS=avx hides AVX-512 from Mesa 22.3's code generator, so it emits
# AVX2 code, at 256 bits (LP_NATIVE_VECTOR_WIDTH=256); oneDNN in PyTorch likewise
# (DNNL_MAX_CPU_ISA=AVX2; OpenBLAS picks its Haswell kernels on this CPU anyway). The
# eighteenth round's GEMM change before (BEFORE, a build of c6c730f) and after (build/), two
# rounds interleaved: the transposed convolutions' GEMMs, then the paper-size step at 64
# depth samples with PyTorch's beside it; then, after only, 32 depth samples, the small
# configuration and what the code generator made of deconv2's backward-data GEMM. Every
# shader is compiled afresh, into an empty cache (Mesa 22.3's shader cache would hand
# this run the code that another width or instruction set compiled).
# Usage: avx2.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
source benchmarks/round-lib.sh
export GALLIUM_OVERRIDE_CPU_CAPS=avx LP_NATIVE_VECTOR_WIDTH=256 DNNL_MAX_CPU_ISA=AVX2
export MESA_SHADER_CACHE_DIR=$round_tmp
round_header
for round in 1 2; do
  for which in before after; do
    bin=$(round_bin $which)
    echo "== round $round, $which"
    "$bin/benchmarks/ptn-bench-kernels" \
      --benchmark_filter='BM_conv_transpose3d/(forward|backward_data|backward_weight)/[012]' 2>&1 |
      round_medians
    "$bin/benchmarks/ptn-bench-step" --steps 3 --encoder both | grep -E '^device 0|step '
  done
  echo "== round $round, PyTorch"
  torch
  torch --train-encoder
done
echo "== 32 depth samples, after, then PyTorch"
build/benchmarks/ptn-bench-step --steps 3 --encoder both --depth-samples 32 | grep 'step '
torch --depth-samples 32
torch --depth-samples 32 --train-encoder
echo "== the small configuration (f_dim 16), after"
build/benchmarks/ptn-bench-step --f-dim 16 --steps 10 --encoder both | grep 'step '
for which in before after; do
  bin=$(round_bin $which)
  echo "== jit_hot.sh, BM_conv_transpose3d/backward_data/1, $which"
  round_jit 22 'BM_conv_transpose3d/backward_data/1' "$bin"
done
date -u
