#!/usr/bin/env bash
# The kernels this round changed before (BEFORE, a build of c699b18) and after (build/)
# with lavapipe at 256 bits (LP_NATIVE_VECTOR_WIDTH=256, the width of a host without
# AVX-512), two rounds interleaved, medians of 3. Usage: kernels256.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0 PTN_BENCH_REPETITIONS=3 LP_NATIVE_VECTOR_WIDTH=256
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
build/benchmarks/ptn-bench-step --f-dim 16 --steps 1 --encoder frozen --profile | grep 'device 0'  # the width
run() { "$1" --benchmark_filter="$2" 2>&1 | grep -E 'llvmpipe|_median' | sed 's|/repeats:[0-9]*/manual_time||'; }
changed='BM_bias_grad|BM_perspective_projection|BM_channels_last'
for round in 1 2; do
  echo "== round $round: before"
  run "$before/benchmarks/ptn-bench-kernels" "$changed"
  echo "== round $round: after"
  run build/benchmarks/ptn-bench-kernels "$changed"
done
date -u
