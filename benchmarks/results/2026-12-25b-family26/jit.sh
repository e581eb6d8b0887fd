#!/usr/bin/env bash
# What lavapipe of Mesa 22.3.6 and of Mesa 25.0.7 made of deconv2's forward GEMM and of the
# shuffles alone (BM_ShareB/3), after this round (build/): benchmarks/jit_hot.sh's samples
# per instruction kind in the hottest range of JIT code. Mesa 25 as in mesa25.sh.
set -euo pipefail
cd "$(dirname "$0")/../../.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
scripts/install-packages.sh linux-perf gdb
mesa=$(mktemp -d)
out=$(mktemp -d)
trap 'rm -rf "$mesa" "$out"' EXIT
scripts/fetch-mesa25.sh "$mesa"
lib=$mesa/usr/lib/x86_64-linux-gnu
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
for version in 22 25; do
  env=(); [ $version = 25 ] && env=(env VK_ICD_FILENAMES="$mesa/lvp.json" LD_LIBRARY_PATH="$lib")
  echo "== mesa $version: BM_conv_transpose3d/forward/1 (deconv2's forward GEMM and col2im)"
  "${env[@]}" benchmarks/jit_hot.sh build/benchmarks/ptn-bench-kernels 'BM_conv_transpose3d/forward/1' "$out/gemm$version" |
    sed -n 1,16p
done
echo "== mesa 25: BM_ShareB/3 (8 subgroupShuffle)"
env VK_ICD_FILENAMES="$mesa/lvp.json" LD_LIBRARY_PATH="$lib" \
  benchmarks/jit_hot.sh build/benchmarks/ptn-bench-runtime 'BM_ShareB/3' "$out/shuffle25" | sed -n 1,12p
date -u
