#!/usr/bin/env bash
# The encoder pre-training step (RNN-1, batch 32, f_dim 16 and 64), whose trained encoder's
# backward-data at stride 2 runs col2im's rows variant, before (BEFORE, a build of 9967e7f)
# and after this round's blocked columns (build/), two rounds interleaved.
# Usage: pretrain.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
for round in 1 2; do
  for which in before after; do
    bin=$before; [ $which = after ] && bin=build
    echo "== round $round: $which"
    for f in 16 64; do "$bin/benchmarks/ptn-bench-step" --rotator-turns 1 --batch 32 --f-dim $f --steps 2 | grep 'step '; done
  done
done
echo "== col2im nodes, f_dim 64, after"
build/benchmarks/ptn-bench-step --rotator-turns 1 --batch 32 --f-dim 64 --steps 1 --profile | grep -E 'col2im' || true
date -u
