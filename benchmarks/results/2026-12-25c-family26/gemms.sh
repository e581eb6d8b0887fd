#!/usr/bin/env bash
# The transposed convolutions' GEMMs (and col2im) on the three lavapipes of drivers.sh, and
# what each made of deconv2's backward-data GEMM (benchmarks/jit_hot.sh: the samples per
# instruction kind and the innermost hot loop's multiplies and stack operands).
set -euo pipefail
cd "$(dirname "$0")/../../.."
source benchmarks/round-lib.sh
round_drivers
round_header
for driver in 22 25 25-llvm19; do
  echo "== GEMMs and col2im, lavapipe $driver"
  on $driver build/benchmarks/ptn-bench-kernels --benchmark_filter='BM_conv_transpose3d/(forward|backward_data|backward_weight)/[012]' 2>&1 |
    round_medians
done
date -u
for driver in 22 25 25-llvm19; do
  echo "== jit_hot.sh, BM_conv_transpose3d/backward_data/1, lavapipe $driver"
  round_jit $driver 'BM_conv_transpose3d/backward_data/1'
done
date -u
