#!/usr/bin/env bash
# The lanes GEMM's FMAs accumulator by accumulator (4 k steps each in a row) against step
# by step: before (BEFORE, a build of c6c730f) and after (build/), on Debian 12's lavapipe
# (Mesa 22.3.6) and Debian 13's (Mesa 25.0.7, LLVM 19; scripts/fetch-mesa25.sh), two
# rounds interleaved: the transposed convolutions' GEMMs, then the paper-size step with
# PyTorch's beside it; then the small configuration after on both.
# Usage: order.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
source benchmarks/round-lib.sh
round_drivers
round_header
for round in 1 2; do
  for driver in 22 25-llvm19; do
    for which in before after; do
      bin=$(round_bin $which)
      echo "== round $round, lavapipe $driver, $which"
      on $driver "$bin/benchmarks/ptn-bench-kernels" \
        --benchmark_filter='BM_conv_transpose3d/(forward|backward_data|backward_weight)/[012]' 2>&1 |
        round_medians
      on $driver "$bin/benchmarks/ptn-bench-step" --steps 3 --encoder both | grep 'step '
    done
  done
  torch
  torch --train-encoder
done
for driver in 22 25-llvm19; do
  echo "== the small configuration (f_dim 16), lavapipe $driver, after"
  on $driver build/benchmarks/ptn-bench-step --f-dim 16 --steps 10 --encoder both | grep 'step '
done
date -u
