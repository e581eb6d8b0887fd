#!/usr/bin/env bash
# The encoder pre-training step (RNN-1, batch 32, f_dim 16 and 64), whose conv2d and
# transposed convolutions take their bias gradients from bias_grad, before (BEFORE, a
# build of c699b18) and after this round (build/), two rounds interleaved; then its
# bias-gradient nodes, f_dim 64, before and after.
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
for which in before after; do
  bin=$before; [ $which = after ] && bin=build
  echo "== bias-gradient nodes, f_dim 64: $which"
  "$bin/benchmarks/ptn-bench-step" --rotator-turns 1 --batch 32 --f-dim 64 --steps 1 --profile | grep -E '^  .*bias' || true
done
date -u
