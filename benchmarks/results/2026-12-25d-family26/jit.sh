#!/usr/bin/env bash
# What lavapipe made of deconv2's backward-data GEMM after this round's change, on Debian
# 12's and Debian 13's lavapipes (benchmarks/jit_hot.sh, as in the seventeenth round's
# gemms.sh): the samples per instruction kind and the innermost hot loop.
set -euo pipefail
cd "$(dirname "$0")/../../.."
source benchmarks/round-lib.sh
round_drivers
round_header
for driver in 22 25-llvm19; do
  echo "== jit_hot.sh, BM_conv_transpose3d/backward_data/1, lavapipe $driver"
  round_jit $driver 'BM_conv_transpose3d/backward_data/1'
done
date -u
