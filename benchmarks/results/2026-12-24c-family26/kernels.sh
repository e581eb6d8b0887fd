#!/usr/bin/env bash
# The GEMMs whose A rows are a multiple of 4 KiB apart, before (BEFORE, a build of 51ac333
# with this round's conv_transpose3d_bench.cpp) and after this round (build/: padded
# copies of A), two rounds interleaved, medians of 3, lavapipe at its default width here
# (512 bits); then lavapipe's loads and stores against copies (BM_Stream, BM_CopyBandwidth).
# Usage: kernels.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0 PTN_BENCH_REPETITIONS=3
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
run() { "$1" --benchmark_filter="$2" 2>&1 | grep -E '_median' | sed 's|/repeats:3/manual_time||'; }
changed='BM_conv_transpose3d/backward_data|BM_conv_transpose3d_channels|BM_conv2d/backward_weight'
for round in 1 2; do
  echo "== round $round: before"
  run "$before/benchmarks/ptn-bench-kernels" "$changed"
  echo "== round $round: after"
  run build/benchmarks/ptn-bench-kernels "$changed"
done
echo "== loads, stores and copies, after"
PTN_BENCH_REPETITIONS=5 build/benchmarks/ptn-bench-runtime --benchmark_filter='BM_Stream|BM_CopyBandwidth' 2>&1 |
  grep -E 'llvmpipe|_median' | sed 's|/repeats:5/manual_time||'
date -u
