#!/usr/bin/env bash
# The memory-bound kernels before (BEFORE, a build of ba2e844, 256-bit vectors) and after
# this round (build/, 256 and 512 bits), medians of 5; then an empty dispatch and copies.
# Usage: kernels.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
filter='BM_(adam|activation|axpy|fill|projection_loss|volume_loss|reduce_sum|iou|perspective_projection_backward|bias_grad|conv_transpose3d/conv_col2im)'
run() { "$1" --benchmark_filter="$filter" 2>&1 | grep -E '_median' | sed 's|/repeats:5/manual_time||'; }
echo "== before, 256 bits"
LP_NATIVE_VECTOR_WIDTH=256 run "$before/benchmarks/ptn-bench-kernels"
for bits in 256 512; do
  echo "== after, $bits bits"
  LP_NATIVE_VECTOR_WIDTH=$bits run build/benchmarks/ptn-bench-kernels
done
echo "== runtime, 512 bits"
build/benchmarks/ptn-bench-runtime --benchmark_filter='EmptyDispatch|CopyBandwidth' 2>&1 | grep -E '_median'
date -u
