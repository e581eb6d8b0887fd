#!/usr/bin/env bash
# lavapipe's FMA rate with no loads (the GEMM's register tile), an empty dispatch and copies.
set -euo pipefail
cd "$(dirname "$0")/../../.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
build/benchmarks/ptn-bench-runtime --benchmark_filter='FmaTile|EmptyDispatch|CopyBandwidth' 2>&1 | grep -E 'llvmpipe|_median'
date -u
