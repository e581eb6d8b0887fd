#!/usr/bin/env bash
# Every memory-bound kernel, and lavapipe's loads, stores and copies (BM_Stream,
# BM_CopyBandwidth, BM_EmptyDispatch), on the three lavapipes of drivers.sh, one after
# the other, medians of 3.
set -euo pipefail
cd "$(dirname "$0")/../../.."
source benchmarks/round-lib.sh
round_drivers
round_header
run() { on "$1" "$2" --benchmark_filter="$3" 2>&1 | round_medians; }
for round in 1; do
  for driver in 22 25 25-llvm19; do
    echo "== round $round, lavapipe $driver"
    run $driver build/benchmarks/ptn-bench-kernels \
      'BM_adam|BM_activation|BM_axpy|BM_fill|BM_iou|BM_reduce_sum|BM_projection_loss|BM_volume_loss|BM_perspective_projection_backward|BM_bias_grad|BM_channels_last|conv_col2im'
    run $driver build/benchmarks/ptn-bench-runtime 'BM_Stream|BM_CopyBandwidth|BM_EmptyDispatch'
  done
done
date -u
