# The commands behind this folder's files (docs/benchmarks-history.md, eighth round), as run on
# 2026-12-22 from /work/main with the build in build/ (0cdecbe: the columns variant and the
# flipped backward-data) and, in /tmp/x, a clone of ac97968 (before them) with its own build/.
set -u
export XDG_RUNTIME_DIR=/tmp PTN_VALIDATION=0
cd /work/main
O=benchmarks/results/2026-12-22-family26
old=/tmp/x/build
torch() { LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread /usr/bin/python3 benchmarks/ptn_torch.py "$@"; }
date -u > $O/date.txt; grep -m4 -E 'family|^model' /proc/cpuinfo >> $O/date.txt
# The pre-training step before and after, interleaved, twice.
for round in 1 2; do
  for cfg in "16 32 1" "16 2 16" "64 32 1" "64 2 16"; do
    set -- $cfg
    for b in $old build; do
      echo "== round $round, $b"; $b/benchmarks/ptn-bench-step --f-dim $1 --batch $2 --rotator-turns $3 --steps 3
    done
  done
done > $O/rotator.txt 2>&1
for b in $old build; do echo "== $b"; $b/benchmarks/ptn-bench-step --f-dim 16 --batch 32 --rotator-turns 1 --steps 1 --profile; done > $O/profile-f16-rnn1.txt 2>&1
date -u >> $O/date.txt
# conv2d's layers with each CPU variant (Auto: columns below 32 rows, else lanes).
for v in auto lanes columns; do
  [ $v = auto ] && unset PTN_GEMM_VARIANT || export PTN_GEMM_VARIANT=$v
  PTN_BENCH_REPETITIONS=3 build/benchmarks/ptn-bench-kernels --benchmark_filter='BM_conv2d' \
    --benchmark_out=$O/conv2d-$v.json --benchmark_out_format=json > $O/conv2d-$v.txt 2>&1
done
unset PTN_GEMM_VARIANT
date -u >> $O/date.txt
# The PTN step against PyTorch, and the small configuration before and after.
for depth in 64 32; do
  echo "== depth $depth: ours"; build/benchmarks/ptn-bench-step --steps 3 --depth-samples $depth --encoder both
  for enc in "" --train-encoder; do
    echo "== depth $depth: torch $enc"; torch bench --threads 2 --steps 3 --depth-samples $depth $enc
  done
done > $O/torch.txt 2>&1
for round in 1 2; do
  for b in $old build; do echo "== small (f_dim 16), round $round, $b"; $b/benchmarks/ptn-bench-step --f-dim 16 --steps 10 --encoder both; done
done > $O/small.txt 2>&1
date -u >> $O/date.txt
