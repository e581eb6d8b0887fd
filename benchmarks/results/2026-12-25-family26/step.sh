#!/usr/bin/env bash
# The paper-size step before (BEFORE, a build of c699b18) and after this round (build/),
# lavapipe at its default width here (512 bits), interleaved with PyTorch's step, two
# rounds; the frozen step's profile before and after; the small configuration.
# Usage: step.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0
scripts/install-packages.sh python3-torch libopenblas0-pthread  # else torch runs on the reference BLAS
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
torch() {
  LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread /usr/bin/python3 benchmarks/ptn_torch.py bench \
    --threads 2 --steps 3 "$@"
}
for round in 1 2; do
  for depth in 64 32; do
    echo "== round $round, $depth depth samples"
    "$before/benchmarks/ptn-bench-step" --steps 3 --encoder both --depth-samples $depth | sed 's/^/before: /' | grep 'step '
    build/benchmarks/ptn-bench-step --steps 3 --encoder both --depth-samples $depth | sed 's/^/after: /' | grep 'step '
    torch --depth-samples $depth
    torch --depth-samples $depth --train-encoder
  done
done
date -u
for which in before after; do
  echo "== profile, frozen, 64 depth samples: $which"
  bin=$before; [ $which = after ] && bin=build
  "$bin/benchmarks/ptn-bench-step" --steps 2 --encoder frozen --profile | grep -v '^   '
done
for which in before after; do
  echo "== the small configuration (f_dim 16): $which"
  bin=$before; [ $which = after ] && bin=build
  "$bin/benchmarks/ptn-bench-step" --f-dim 16 --steps 10 --encoder both | grep 'step '
done
date -u
