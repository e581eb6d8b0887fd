#!/usr/bin/env bash
# One build on three lavapipes: Debian 12's Mesa 22.3.6 (installed), Mesa 25.0.7 from
# bookworm-backports (LLVM 15) and Debian 13's Mesa 25.0.7 (LLVM 19, on Debian 13's C
# library), the two downloaded by scripts/fetch-mesa25.sh, not installed. Two rounds,
# interleaved: the paper-size step at 64 and 32 depth samples, both encoder modes, and
# PyTorch's beside it; then the transposed convolutions' GEMMs and the small configuration
# on each, and the frozen step's profile on Debian 13's.
set -euo pipefail
cd "$(dirname "$0")/../../.."
source benchmarks/round-lib.sh
round_drivers
drivers='22 25 25-llvm19'
round_header
for round in 1 2; do
  for depth in 64 32; do
    for driver in $drivers; do
      echo "== round $round, $depth depth samples, lavapipe $driver"
      on $driver build/benchmarks/ptn-bench-step --steps 3 --encoder both --depth-samples $depth | grep -E 'Mesa|step '
    done
    torch --depth-samples $depth
    torch --depth-samples $depth --train-encoder
  done
done
date -u
for driver in $drivers; do
  echo "== GEMMs and col2im, lavapipe $driver"
  on $driver build/benchmarks/ptn-bench-kernels --benchmark_filter='BM_conv_transpose3d/(forward|backward_data|backward_weight)/[012]' 2>&1 |
    round_medians
  echo "== the small configuration (f_dim 16), lavapipe $driver"
  on $driver build/benchmarks/ptn-bench-step --f-dim 16 --steps 10 --encoder both | grep 'step '
done
echo "== profile, frozen, 64 depth samples, lavapipe 25-llvm19"
on 25-llvm19 build/benchmarks/ptn-bench-step --steps 2 --encoder frozen --profile | grep -v '^   '
date -u
