#!/usr/bin/env bash
# Two column tiles per subgroup for GEMMs of 64 rows or fewer (kGemmGroups), before
# (BEFORE, a build of the padded-A commit that precedes it) and after (build/), two
# rounds interleaved: every conv2d and conv_transpose3d layer and direction (medians of
# 3), the paper-size step (frozen and trained encoder, 64 depth samples) and the encoder
# pre-training step (RNN-1, batch 32, f_dim 16 and 64).
# Usage: groups.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0 PTN_BENCH_REPETITIONS=3
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
for round in 1 2; do
  for which in before after; do
    bin=$before; [ $which = after ] && bin=build
    echo "== round $round: $which"
    "$bin/benchmarks/ptn-bench-kernels" --benchmark_filter='BM_(conv2d|conv_transpose3d)/(forward|backward)' 2>&1 |
      grep -E '_median' | sed 's|/repeats:3/manual_time||'
    "$bin/benchmarks/ptn-bench-step" --steps 3 --encoder both | grep 'step '
    for f in 16 64; do "$bin/benchmarks/ptn-bench-step" --rotator-turns 1 --batch 32 --f-dim $f --steps 2 | grep 'step '; done
  done
done
date -u
