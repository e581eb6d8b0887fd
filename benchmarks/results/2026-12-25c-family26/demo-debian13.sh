#!/usr/bin/env bash
# The demo's training (scripts/demo.sh's data and ptn-train command, 2000 steps) on Debian
# 13's lavapipe (Mesa 25.0.7, LLVM 19, as in drivers.sh; its programs must each start
# through the driver's run, so not demo.sh itself) and on Debian 12's (Mesa 22.3.6), one
# after the other from one dataset, then their final checkpoints compared tensor by tensor
# (ptn_compare_checkpoints: parameters and Adam's moments, 0 = equal bits) and each
# evaluated on the test split (ptn-eval, on Debian 12's). Output: train19.txt, train22.txt,
# and the rest on stdout (demo-debian13.txt).
set -euo pipefail
cd "$(dirname "$0")/../../.."
here=benchmarks/results/2026-12-25c-family26
source benchmarks/round-lib.sh
round_drivers
work=/tmp/demo-debian13
rm -rf "$work"
demo_data "$work"
demo_train "$work/data" "$work/run19" "$round_mesa/25-llvm19/run" >"$here/train19.txt" 2>&1
demo_train "$work/data" "$work/run22" >"$here/train22.txt" 2>&1
round_header
build/tests/checkpoint/ptn_compare_checkpoints "$work/run19/step-00002000.safetensors" \
  "$work/run22/step-00002000.safetensors"
for run in run19 run22; do
  demo_eval "$run" "$work/data" "$work/$run/step-00002000.safetensors"
done
