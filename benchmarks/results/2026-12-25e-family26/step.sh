#!/usr/bin/env bash
# The paper-size step at 32 and 64 depth samples after the eighteenth round's GEMM change, on
# Debian 12's lavapipe (Mesa 22.3.6) and Debian 13's (Mesa 25.0.7, LLVM 19), with PyTorch's
# beside it, two rounds; then one frozen step's profile at 64 depth samples on each driver.
set -euo pipefail
cd "$(dirname "$0")/../../.."
source benchmarks/round-lib.sh
round_drivers
round_header
for round in 1 2; do
  for depth in 32 64; do
    for driver in 22 25-llvm19; do
      echo "== round $round, $depth depth samples, lavapipe $driver"
      on $driver build/benchmarks/ptn-bench-step --steps 3 --encoder both --depth-samples $depth | grep 'step '
    done
    echo "== round $round, $depth depth samples, PyTorch"
    torch --depth-samples $depth
    torch --depth-samples $depth --train-encoder
  done
done
for driver in 22 25-llvm19; do
  echo "== profile of one frozen step, 64 depth samples, lavapipe $driver"
  on $driver build/benchmarks/ptn-bench-step --steps 1 --encoder frozen --profile
done
date -u
