#!/usr/bin/env bash
# Where a dispatch's fixed cost goes on Debian 12's lavapipe (Mesa 22.3): llvmpipe runs a
# dispatch's workgroups on a pool of LP_NUM_THREADS worker threads (one per core, default)
# that the queue's thread wakes and then waits for; LP_NUM_THREADS=0 runs them on the
# queue's own thread. Empty dispatches, submits and a 64 KiB copy at the default, 1 and 0
# threads; perf's share per library of 1000 empty dispatches at the default; the small
# memory-bound kernels at the default and 0; the small and paper-size steps at both.
set -euo pipefail
cd "$(dirname "$0")/../../.."
source benchmarks/round-lib.sh
round_header
dir=$round_tmp
threads() { if [ "$1" = default ]; then env -u LP_NUM_THREADS "${@:2}"; else env LP_NUM_THREADS="$1" "${@:2}"; fi; }
for n in default 1 0; do
  echo "== LP_NUM_THREADS=$n: runtime"
  threads $n build/benchmarks/ptn-bench-runtime \
    --benchmark_filter='BM_EmptyDispatch|BM_Dispatches1000|BM_SubmitWait|BM_CopyBandwidth/65536' 2>&1 | round_medians
done
echo "== perf of BM_Dispatches1000, default threads: samples per library"
perf record -q -o "$dir/perf.data" build/benchmarks/ptn-bench-runtime \
  --benchmark_filter='BM_Dispatches1000' --benchmark_repetitions=1 >/dev/null 2>&1
perf report -i "$dir/perf.data" --stdio --no-children --sort dso 2>/dev/null | grep -E '^ +[0-9.]+%' | head -8
for n in default 0; do
  echo "== LP_NUM_THREADS=$n: small memory-bound kernels"
  threads $n build/benchmarks/ptn-bench-kernels \
    --benchmark_filter='BM_reduce_sum|BM_iou|BM_projection_loss|BM_volume_loss|BM_bias_grad|BM_fill|BM_activation_backward/1' 2>&1 | round_medians
done
for n in default 0; do
  echo "== LP_NUM_THREADS=$n: steps"
  threads $n build/benchmarks/ptn-bench-step --f-dim 16 --steps 10 --encoder both | grep -E '^device 0|step '
  threads $n build/benchmarks/ptn-bench-step --steps 3 --encoder frozen | grep -E 'step '
done
date -u
