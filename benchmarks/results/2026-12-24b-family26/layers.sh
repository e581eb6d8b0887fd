#!/usr/bin/env bash
# Each conv and linear layer, ours (this round's code, the default 512-bit vectors here)
# beside PyTorch's in the same run (docs/benchmarks.md, "Convolutions and linear layers").
set -euo pipefail
cd "$(dirname "$0")/../../.."
out=$(dirname "$0")
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
PTN_BENCH_REPETITIONS=3 build/benchmarks/ptn-bench-kernels --benchmark_filter='BM_(conv2d|conv_transpose3d|linear)/(forward|backward)' \
  --benchmark_out="$out/layers.json" --benchmark_out_format=json | grep '^device:' || true
LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread /usr/bin/python3 benchmarks/ptn_torch.py layers --ours "$out/layers.json"
date -u
