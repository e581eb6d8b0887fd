#!/usr/bin/env bash
# The demo's training (2000 steps of scripts/demo.sh's ptn-train command) on Debian 12's
# lavapipe compiling as without AVX-512 (AVX2 at 256 bits, as in avx2.sh) and as this host
# does (AVX-512 at 512 bits), one after the other from one dataset, each from an empty
# shader cache; then the two final checkpoints compared tensor by tensor
# (ptn_compare_checkpoints: parameters and Adam's moments, 0 = equal bits) and each
# evaluated on the test split. Output: train-avx2.txt, train-avx512.txt, and the rest on
# stdout (demo-avx2.txt).
set -euo pipefail
cd "$(dirname "$0")/../../.."
here=benchmarks/results/2026-12-25e-family26
source benchmarks/round-lib.sh
round_header
work=/tmp/demo-avx2
rm -rf "$work"
mkdir -p "$work/cache-avx2" "$work/cache-avx512"
demo_data "$work"
demo_train "$work/data" "$work/avx2" env GALLIUM_OVERRIDE_CPU_CAPS=avx LP_NATIVE_VECTOR_WIDTH=256 \
  MESA_SHADER_CACHE_DIR="$work/cache-avx2" >"$here/train-avx2.txt" 2>&1
demo_train "$work/data" "$work/avx512" env MESA_SHADER_CACHE_DIR="$work/cache-avx512" >"$here/train-avx512.txt" 2>&1
last=step-00002000.safetensors  # where the bits differ, the second call prints by how much
build/tests/checkpoint/ptn_compare_checkpoints "$work/avx2/$last" "$work/avx512/$last" ||
  build/tests/checkpoint/ptn_compare_checkpoints "$work/avx2/$last" "$work/avx512/$last" 1e9
for run in avx2 avx512; do
  demo_eval "$run" "$work/data" "$work/$run/$last"
done
date -u
