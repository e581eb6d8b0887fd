#!/usr/bin/env bash
# The lanes GEMM with 8 k steps a trip of its loop (each accumulator's 8 FMAs in a row)
# against 4: BEFORE (a build of 7b9f19a, 4 steps) and build/ (a build of 4bb3c65, the
# 8-step experiment, which c285b78 reverts), two rounds interleaved:
# every conv and linear GEMM (medians of 3), the paper-size step at 64 depth samples (mean
# of 3 steps) and the small configuration; then benchmarks/jit_hot.sh on deconv2's
# backward-data GEMM for each. Usage: trip.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
source benchmarks/round-lib.sh
round_header
for round in 1 2; do
  for which in before after; do
    bin=$(round_bin $which)
    echo "== round $round, $which"
    $bin/benchmarks/ptn-bench-kernels --benchmark_filter='BM_(conv2d|conv_transpose3d|linear)/(forward|backward)' 2>&1 |
      round_medians
    $bin/benchmarks/ptn-bench-step --steps 3 --encoder both | grep -E 'step '
    $bin/benchmarks/ptn-bench-step --f-dim 16 --steps 10 --encoder both | grep -E 'step '
  done
done
for which in before after; do
  bin=$(round_bin $which)
  echo "== $which: jit_hot.sh, deconv2's backward-data GEMM"
  round_jit 22 'BM_conv_transpose3d/backward_data/1/' "$bin"
done
date -u
