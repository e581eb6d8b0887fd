#!/usr/bin/env bash
# The convolutions' GEMMs and col2im before (BEFORE, a build of b2caf71) and after this
# round (build/: the channels-last weight gradient and the epilogue's specialization
# constants), two rounds interleaved, medians of 3, lavapipe at its default width here
# (512 bits); then channels_last itself.
# Usage: kernels.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0 PTN_BENCH_REPETITIONS=3
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
run() { "$1" --benchmark_filter="$2" 2>&1 | grep -E '_median' | sed 's|/repeats:3/manual_time||'; }
changed='BM_(conv_transpose3d|conv2d/.*/[012]/)'
for round in 1 2; do
  echo "== round $round: before"
  run "$before/benchmarks/ptn-bench-kernels" "$changed"
  echo "== round $round: after"
  run build/benchmarks/ptn-bench-kernels "$changed"
done
echo "== channels_last, after"
PTN_BENCH_REPETITIONS=5 build/benchmarks/ptn-bench-kernels --benchmark_filter='BM_channels_last' 2>&1 | grep -E '_median' |
  sed 's|/repeats:5/manual_time||'
date -u
