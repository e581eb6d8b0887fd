#!/usr/bin/env bash
# col2im and the bias gradients before (BEFORE, a build of 5271597) and after this round
# (build/), then the other memory-bound kernels after, medians of 5, lavapipe at its
# default width here (512 bits); then an empty dispatch and copies.
# Usage: kernels.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
run() { "$1" --benchmark_filter="$2" 2>&1 | grep -E '_median' | sed 's|/repeats:5/manual_time||'; }
changed='BM_(bias_grad|conv_transpose3d/conv_col2im)'
for round in 1 2; do
  echo "== round $round: before"
  run "$before/benchmarks/ptn-bench-kernels" "$changed"
  echo "== round $round: after"
  run build/benchmarks/ptn-bench-kernels "$changed"
done
echo "== the others, after"
run build/benchmarks/ptn-bench-kernels \
  'BM_(adam|activation|axpy|fill|projection_loss|volume_loss|reduce_sum|iou|perspective_projection_backward)'
echo "== runtime"
build/benchmarks/ptn-bench-runtime --benchmark_filter='EmptyDispatch|CopyBandwidth' 2>&1 | grep -E '_median'
date -u
