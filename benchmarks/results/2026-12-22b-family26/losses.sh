#!/usr/bin/env bash
# The losses' CPU build (default on lavapipe) against their storage build (forced by a
# texel-buffer limit of 1, which only the losses' choice of build reads here), same run.
cd "$(dirname "$0")/../../.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
for limits in "" "texel_buffer_elements=1"; do
  echo "== PTN_LIMITS=$limits"
  PTN_LIMITS=$limits build/benchmarks/ptn-bench-kernels --benchmark_filter='BM_(projection_loss|volume_loss)' \
    --benchmark_repetitions=5 --benchmark_report_aggregates_only=true 2>&1 | grep -E "median"
done
