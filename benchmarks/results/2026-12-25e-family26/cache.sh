#!/usr/bin/env bash
# Mesa 22.3's on-disk shader cache and lavapipe's vector width: BM_Stream/6's store loop
# (benchmarks/jit_hot.sh) at 256 bits from a cache that a 512-bit run filled first, then
# from its own cache (as runtime/loader.h now arranges); how many lanes the loop counts
# ("cmp $0x10" is 16, "cmp $0x8" 8) and its zmm instructions say which width's code ran.
# Then the paper-size step at 512 and at 256 bits, each from an empty cache, two rounds.
set -euo pipefail
cd "$(dirname "$0")/../../.."
source benchmarks/round-lib.sh
round_header
dir=$round_tmp
lanes() {
  env "$@" benchmarks/jit_hot.sh build/benchmarks/ptn-bench-runtime 'BM_Stream/6/' "$dir/out" | grep 'innermost'
  local loop
  loop=$(grep -m1 -oE 'cmp +\$0x(10|8),%r8d' "$dir/out.annotated" || true)
  echo "lane loop: ${loop:-not found}; instructions with zmm: $(grep -c zmm "$dir/out.asm" || true)"
}
mkdir "$dir/shared" "$dir/256"
echo "== 512 bits, the shared cache empty"
lanes LP_NATIVE_VECTOR_WIDTH=512 MESA_SHADER_CACHE_DIR="$dir/shared"
echo "== 256 bits, the same cache"
lanes LP_NATIVE_VECTOR_WIDTH=256 MESA_SHADER_CACHE_DIR="$dir/shared"
echo "== 256 bits, a cache of its own"
lanes LP_NATIVE_VECTOR_WIDTH=256 MESA_SHADER_CACHE_DIR="$dir/256"
for round in 1 2; do
  for width in 512 256; do
    echo "== round $round, paper-size step at $width bits, an empty cache"
    rm -rf "$dir/step" && mkdir "$dir/step"
    LP_NATIVE_VECTOR_WIDTH=$width MESA_SHADER_CACHE_DIR="$dir/step" build/benchmarks/ptn-bench-step --steps 3 --encoder both |
      grep -E '^device 0|step '
  done
done
date -u
