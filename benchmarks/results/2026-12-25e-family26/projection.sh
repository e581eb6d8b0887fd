#!/usr/bin/env bash
# The projection's forward from storage buffers on Mesa 25's lavapipes (where each texel
# fetch is a call) against its r32f texel build: before (BEFORE, a build of c1aaecc) and
# after (build/), on Debian 12's lavapipe (unchanged there), bookworm-backports' Mesa 25
# (LLVM 15) and Debian 13's (LLVM 19), two rounds interleaved: the projection's
# benchmarks, then the paper-size step (64 depth samples) with the forward's profile row.
# Usage: projection.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
source benchmarks/round-lib.sh
round_drivers
round_header
for round in 1 2; do
  for driver in 22 25 25-llvm19; do
    for which in before after; do
      bin=$(round_bin $which)
      echo "== round $round, lavapipe $driver, $which"
      on $driver "$bin/benchmarks/ptn-bench-kernels" --benchmark_filter='BM_perspective_projection_forward' 2>&1 |
        round_medians
      on $driver "$bin/benchmarks/ptn-bench-step" --steps 3 --encoder both --profile |
        grep -E 'step |^  perspective_projection_forward'
    done
  done
done
date -u
