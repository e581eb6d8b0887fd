#!/usr/bin/env bash
# Every memory-bound kernel and lavapipe's loads, stores and copies (BM_Stream,
# BM_CopyBandwidth, BM_EmptyDispatch) on Debian 12's lavapipe as it compiles for three
# hosts: AVX-512 at 512 bits (this host's default), AVX-512 at 256 bits, and AVX2 at 256
# bits (GALLIUM_OVERRIDE_CPU_CAPS=avx, as without AVX-512), medians of 3; then, for each,
# the machine code of BM_Stream/6's stores (benchmarks/jit_hot.sh: the innermost hot loop,
# its instructions with their samples, and how many use zmm or ymm registers). Last, the
# instruction sets PyTorch's oneDNN and OpenBLAS report with and without DNNL_MAX_CPU_ISA.
# Each configuration compiles every shader afresh, into an empty cache of its own (Mesa
# 22.3's shader cache would hand it the code another width or instruction set compiled).
set -euo pipefail
cd "$(dirname "$0")/../../.."
source benchmarks/round-lib.sh
round_header
jit=$round_tmp
for host in avx512-512 avx512-256 avx2-256; do
  case $host in
    avx512-512) vars=(LP_NATIVE_VECTOR_WIDTH=512) ;;
    avx512-256) vars=(LP_NATIVE_VECTOR_WIDTH=256) ;;
    avx2-256) vars=(LP_NATIVE_VECTOR_WIDTH=256 GALLIUM_OVERRIDE_CPU_CAPS=avx) ;;
  esac
  mkdir "$jit/$host"
  vars+=(MESA_SHADER_CACHE_DIR="$jit/$host")
  echo "== $host: ${vars[*]}"
  for bin in ptn-bench-kernels ptn-bench-runtime; do
    filter='BM_adam|BM_activation|BM_axpy|BM_fill|BM_iou|BM_reduce_sum|BM_projection_loss|BM_volume_loss|BM_perspective_projection_backward|BM_bias_grad|BM_channels_last|conv_col2im'
    [ $bin = ptn-bench-runtime ] && filter='BM_Stream|BM_CopyBandwidth|BM_EmptyDispatch'
    env "${vars[@]}" build/benchmarks/$bin --benchmark_filter="$filter" 2>&1 |
      round_medians
  done
  echo "== $host: jit_hot.sh, BM_Stream/6"
  env "${vars[@]}" benchmarks/jit_hot.sh build/benchmarks/ptn-bench-runtime 'BM_Stream/6/' "$jit/out" >"$jit/summary"
  loop=$(grep 'innermost hot loop' "$jit/summary")
  echo "$loop"
  read -r lo hi < <(sed -E 's/.*loop 0x([0-9a-f]+)\.\.0x([0-9a-f]+):.*/\1 \2/' <<<"$loop")
  awk -v lo="$lo" -v hi="$hi" '$2 == lo {on = 1} on {print} $2 == hi {exit}' "$jit/out.annotated"
  echo "instructions with zmm: $(grep -c zmm "$jit/out.asm" || true), with ymm: $(grep -c ymm "$jit/out.asm" || true)"
done
scripts/install-packages.sh python3-torch libopenblas0-pthread
for isa in "" AVX2; do
  echo "== PyTorch, DNNL_MAX_CPU_ISA=$isa"
  DNNL_MAX_CPU_ISA=$isa DNNL_VERBOSE=1 OPENBLAS_VERBOSE=2 LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread \
    /usr/bin/python3 -c 'import torch; torch.nn.Conv2d(3, 8, 5)(torch.randn(1, 3, 64, 64)); torch.randn(64, 64) @ torch.randn(64, 64)' 2>&1 |
    grep -E 'isa:|^Core:'
done
date -u
