# The commands behind this folder's files (docs/benchmarks-history.md, sixth round), as run on
# 2026-12-21 from /work/main with the build in build/ and, in /tmp/old, a worktree of 61a50d8
# (the code before the round) with its own build/.
export XDG_RUNTIME_DIR=/tmp PTN_VALIDATION=0
cd /work/main
O=/tmp/final
date -u > $O/date.txt; grep -m4 -E 'family|^model' /proc/cpuinfo >> $O/date.txt
build/benchmarks/ptn-bench-runtime --benchmark_filter='Stream|CopyBandwidth' --benchmark_out=$O/runtime.json --benchmark_out_format=json > $O/runtime.txt 2>&1
PTN_BENCH_REPETITIONS=5 build/benchmarks/ptn-bench-kernels --benchmark_filter='adam|activation|scale|reduce|loss|fill|axpy|iou|projection' --benchmark_out=$O/mem.json --benchmark_out_format=json > $O/mem.txt 2>&1
PTN_BENCH_REPETITIONS=3 build/benchmarks/ptn-bench-kernels --benchmark_filter='conv|linear' --benchmark_out=$O/gemm.json --benchmark_out_format=json > $O/gemm.txt 2>&1
LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread /usr/bin/python3 benchmarks/ptn_torch.py layers --ours $O/gemm.json > $O/layers.md 2>&1
for depth in 64 32; do
  echo "== depth $depth: before (61a50d8)"; /tmp/old/build/benchmarks/ptn-bench-step --steps 3 --depth-samples $depth
  echo "== depth $depth: after"; build/benchmarks/ptn-bench-step --steps 3 --depth-samples $depth --profile
  for enc in "" --train-encoder; do
    echo "== depth $depth: torch $enc"
    LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread /usr/bin/python3 benchmarks/ptn_torch.py bench --threads 2 --steps 3 --depth-samples $depth $enc
  done
done > $O/step.txt 2>&1
echo "== small (f_dim 16), before" >> $O/step.txt; /tmp/old/build/benchmarks/ptn-bench-step --f-dim 16 --steps 10 --depth-samples 64 >> $O/step.txt 2>&1
echo "== small (f_dim 16), after" >> $O/step.txt; build/benchmarks/ptn-bench-step --f-dim 16 --steps 10 --depth-samples 64 >> $O/step.txt 2>&1
date -u >> $O/date.txt
