# The commands behind this folder's files (docs/benchmarks-history.md, seventh round), as run on
# 2026-12-21 from /work/main with the build in build/ and, in /tmp/old, a worktree of
# 5760fd6 (steps run one at a time, before the pipelined TrainStep) with its own build/.
set -u
export XDG_RUNTIME_DIR=/tmp PTN_VALIDATION=0
cd /work/main
O=benchmarks/results/2026-12-21b-family25
torch() { LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread /usr/bin/python3 benchmarks/ptn_torch.py "$@"; }
date -u > $O/date.txt; grep -m4 -E 'family|^model' /proc/cpuinfo >> $O/date.txt
# The register tile's ceiling beside the transposed convolutions, ours and PyTorch's.
build/benchmarks/ptn-bench-runtime --benchmark_filter='FmaTile' --benchmark_out=$O/fma.json --benchmark_out_format=json > $O/fma.txt 2>&1
PTN_BENCH_REPETITIONS=3 build/benchmarks/ptn-bench-kernels --benchmark_filter='conv_transpose3d' --benchmark_out=$O/deconv.json --benchmark_out_format=json > $O/deconv.txt 2>&1
torch layers --ours $O/deconv.json > $O/layers.md 2>&1
build/benchmarks/ptn-bench-runtime --benchmark_filter='FmaTile' --benchmark_out=$O/fma-after.json --benchmark_out_format=json > $O/fma-after.txt 2>&1
# Steps one at a time (before) against pipelined (after), interleaved, twice.
for round in 1 2; do
  for f in 16 64; do
    echo "== round $round, f_dim $f: before (5760fd6)"; /tmp/old/build/benchmarks/ptn-bench-step --f-dim $f --steps 10 --encoder frozen
    echo "== round $round, f_dim $f: after"; build/benchmarks/ptn-bench-step --f-dim $f --steps 10 --encoder frozen
  done
done > $O/step.txt 2>&1
date -u >> $O/date.txt
# Then (after the bench reported the mean of its pipelined steps): the step against PyTorch.
for depth in 64 32; do
  echo "== depth $depth: ours"; build/benchmarks/ptn-bench-step --steps 3 --depth-samples $depth
  for enc in "" --train-encoder; do
    echo "== depth $depth: torch $enc"; torch bench --threads 2 --steps 3 --depth-samples $depth $enc
  done
done > $O/torch.txt 2>&1
echo "== small (f_dim 16)" >> $O/torch.txt; build/benchmarks/ptn-bench-step --f-dim 16 --steps 10 >> $O/torch.txt 2>&1
date -u >> $O/date.txt
