#!/usr/bin/env bash
# The paper-size step before (BEFORE, a build of ba2e844) and after this round (build/), at
# lavapipe's 256- and 512-bit vectors, interleaved with PyTorch's step, two rounds; then
# the frozen step's profile before and after. Usage: step.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
torch() {
  LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread /usr/bin/python3 benchmarks/ptn_torch.py bench \
    --threads 2 --steps 3 "$@"
}
for round in 1 2; do
  for depth in 64 32; do
    echo "== round $round, $depth depth samples"
    LP_NATIVE_VECTOR_WIDTH=256 "$before/benchmarks/ptn-bench-step" --steps 3 --encoder both --depth-samples $depth |
      sed 's/^/before, 256 bits: /' | grep 'step '
    for bits in 256 512; do
      LP_NATIVE_VECTOR_WIDTH=$bits build/benchmarks/ptn-bench-step --steps 3 --encoder both --depth-samples $depth |
        sed "s/^/after, $bits bits: /" | grep 'step '
    done
    torch --depth-samples $depth
    torch --depth-samples $depth --train-encoder
  done
done
date -u
echo "== profile, frozen, 64 depth samples: before (256 bits)"
LP_NATIVE_VECTOR_WIDTH=256 "$before/benchmarks/ptn-bench-step" --steps 2 --encoder frozen --profile | grep -v '^   '
echo "== profile, frozen, 64 depth samples: after (512 bits, the default here)"
build/benchmarks/ptn-bench-step --steps 2 --encoder frozen --profile | grep -v '^   '
echo "== the small configuration (f_dim 16), after, 512 bits"
build/benchmarks/ptn-bench-step --f-dim 16 --steps 10 --encoder both | grep 'step '
date -u
