# After the pre-training experiment, on the same host (cpu family 26), nothing else running:
# the memory-bound kernels against a copy, what lavapipe makes of loads and stores here, the
# register tile's ceiling, and where the frozen paper-size step's time goes.
set -u
export XDG_RUNTIME_DIR=/tmp PTN_VALIDATION=0
cd /work/main
O=benchmarks/results/2026-12-22-family26
date -u >> $O/date.txt
PTN_BENCH_REPETITIONS=5 build/benchmarks/ptn-bench-kernels \
  --benchmark_filter='BM_(adam|activation|scale|axpy|fill|projection_loss|volume_loss|reduce_sum|iou|perspective_projection_backward)' \
  --benchmark_out=$O/memory-bound.json --benchmark_out_format=json > $O/memory-bound.txt 2>&1
build/benchmarks/ptn-bench-runtime --benchmark_filter='BM_(Load|Stream|ShareB|FmaTile|CopyBandwidth)' \
  --benchmark_out=$O/runtime.json --benchmark_out_format=json > $O/runtime.txt 2>&1
build/benchmarks/ptn-bench-step --steps 1 --encoder frozen --profile > $O/profile-paper-frozen.txt 2>&1
date -u >> $O/date.txt
