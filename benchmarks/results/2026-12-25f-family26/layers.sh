#!/usr/bin/env bash
# Each conv and linear layer, ours beside PyTorch's in the same run (docs/benchmarks.md,
# "Convolutions and linear layers against PyTorch"), twice: as this host runs them
# (AVX-512, lavapipe at 512 bits) and as a host without AVX-512 would (lavapipe emitting
# AVX2 code at 256 bits from an empty shader cache, oneDNN limited to AVX2). Tables:
# layers-avx512.md, layers-avx2.md; the run's header and times on stdout.
set -euo pipefail
cd "$(dirname "$0")/../../.."
out=benchmarks/results/2026-12-25f-family26
source benchmarks/round-lib.sh
round_header
scripts/install-packages.sh python3-torch libopenblas0-pthread
for isa in avx512 avx2; do
  vars=()
  [ $isa = avx2 ] && vars=(GALLIUM_OVERRIDE_CPU_CAPS=avx LP_NATIVE_VECTOR_WIDTH=256 DNNL_MAX_CPU_ISA=AVX2
    MESA_SHADER_CACHE_DIR="$round_tmp")
  echo "== $isa: ${vars[*]}"
  env "${vars[@]}" build/benchmarks/ptn-bench-kernels \
    --benchmark_filter='BM_(conv2d|conv_transpose3d|linear)/(forward|backward)' \
    --benchmark_out="$round_tmp/$isa.json" --benchmark_out_format=json | grep '^device:' || true
  env "${vars[@]}" LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread /usr/bin/python3 \
    benchmarks/ptn_torch.py layers --ours "$round_tmp/$isa.json" >"$out/layers-$isa.md"
  date -u
done
