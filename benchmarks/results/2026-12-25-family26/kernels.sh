#!/usr/bin/env bash
# The kernels this round changed (bias_grad, the projection backward and its resolve pass,
# channels_last) before (BEFORE, a build of c699b18) and after (build/), four rounds
# interleaved, medians of 3; then every memory-bound kernel once, after, medians of 5,
# with lavapipe's loads and stores against copies (BM_Stream, BM_CopyBandwidth).
# lavapipe at its default width here. Usage: kernels.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0 PTN_BENCH_REPETITIONS=3
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
run() { "$1" --benchmark_filter="$2" 2>&1 | grep -E 'llvmpipe|_median' | sed 's|/repeats:[0-9]*/manual_time||'; }
changed='BM_bias_grad|BM_perspective_projection_backward|BM_channels_last'
for round in 1 2 3 4; do
  echo "== round $round: before"
  run "$before/benchmarks/ptn-bench-kernels" "$changed"
  echo "== round $round: after"
  run build/benchmarks/ptn-bench-kernels "$changed"
done
export PTN_BENCH_REPETITIONS=5
echo "== memory-bound kernels, after"
run build/benchmarks/ptn-bench-kernels \
  'BM_adam|BM_activation|BM_axpy|BM_fill|BM_iou|BM_reduce_sum|BM_projection_loss|BM_volume_loss|BM_perspective_projection_backward|BM_bias_grad|BM_channels_last|conv_col2im'
echo "== loads, stores and copies, after"
run build/benchmarks/ptn-bench-runtime 'BM_Stream|BM_CopyBandwidth|BM_EmptyDispatch'
date -u
