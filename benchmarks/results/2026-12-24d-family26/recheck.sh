#!/usr/bin/env bash
# Two more interleaved rounds of kernels.sh's first part, with the bias gradients: its
# first "after" round had deconv2's forward at 197 ms against 124 in the second, and the
# bias gradients (unchanged code) ran 1.4-1.9x slower than earlier in this session.
# Usage: recheck.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0 PTN_BENCH_REPETITIONS=3
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
run() { "$1" --benchmark_filter="$2" 2>&1 | grep -E '_median' | sed 's|/repeats:[0-9]*/manual_time||'; }
changed='BM_conv_transpose3d/(forward|conv_col2im)|BM_bias_grad'
for round in 3 4; do
  echo "== round $round: before"
  run "$before/benchmarks/ptn-bench-kernels" "$changed"
  echo "== round $round: after"
  run build/benchmarks/ptn-bench-kernels "$changed"
done
date -u
