#!/usr/bin/env bash
# What lavapipe made of deconv2's backward-data GEMM after this round's change, on Debian
# 12's and Debian 13's lavapipes (benchmarks/jit_hot.sh, as in the seventeenth round's
# gemms.sh): the samples per instruction kind and the innermost hot loop.
set -euo pipefail
cd "$(dirname "$0")/../../.."
source benchmarks/round-lib.sh
round_drivers
round_header
jit=$(mktemp -d)
for driver in 22 25-llvm19; do
  echo "== jit_hot.sh, BM_conv_transpose3d/backward_data/1, lavapipe $driver"
  bin=build/benchmarks/ptn-bench-kernels
  if [ $driver != 22 ]; then
    printf '#!/bin/sh\nexec %s %s "$@"\n' "$round_mesa/$driver/run" "$PWD/$bin" >"$jit/bench"
    chmod +x "$jit/bench"
    bin=$jit/bench
  fi
  benchmarks/jit_hot.sh "$bin" 'BM_conv_transpose3d/backward_data/1' "$jit/out" >"$jit/summary"
  head -9 "$jit/summary"
  grep 'innermost hot loop' "$jit/summary"
done
rm -rf "$jit"
date -u
