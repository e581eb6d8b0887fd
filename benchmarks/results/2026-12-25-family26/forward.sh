#!/usr/bin/env bash
# The projection's forward (volume as r32f texels on CPU devices since this round) and
# forward + backward, before (BEFORE, a build of c699b18) and after (build/), four rounds
# interleaved, medians of 3. Usage: forward.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0 PTN_BENCH_REPETITIONS=3
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
run() { "$1" --benchmark_filter="$2" 2>&1 | grep -E '_median' | sed 's|/repeats:[0-9]*/manual_time||'; }
for round in 1 2 3 4; do
  echo "== round $round: before"
  run "$before/benchmarks/ptn-bench-kernels" BM_perspective_projection_forward
  echo "== round $round: after"
  run build/benchmarks/ptn-bench-kernels BM_perspective_projection_forward
done
date -u
