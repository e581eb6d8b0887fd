#!/usr/bin/env bash
# lavapipe's loads, stores and copies (BM_Stream, BM_CopyBandwidth, BM_EmptyDispatch) on the
# three lavapipes of drivers.sh, one after the other, medians of 5 (memory.sh's last
# command, which was stopped while another benchmark ran beside it).
set -euo pipefail
cd "$(dirname "$0")/../../.."
source benchmarks/round-lib.sh
round_drivers
round_header
for driver in 22 25 25-llvm19; do
  echo "== lavapipe $driver"
  on $driver build/benchmarks/ptn-bench-runtime --benchmark_filter='BM_Stream|BM_CopyBandwidth|BM_EmptyDispatch' 2>&1 |
    round_medians
done
date -u
