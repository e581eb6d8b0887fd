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
build/trainer/ptn-data synth --categories chair --count 400 --val-share 0.1 --seed 1 --out "$work/data" >/dev/null
train() {  # train DRIVER OUT
  /usr/bin/time -f "%e s" "${@:3}" build/trainer/ptn-train --data "$work/data" --config small --loss proj \
    --steps 2000 --eval-every 100 --eval-objects 40 --out "$2"
}
train 25-llvm19 "$work/run19" "$round_mesa/25-llvm19/run" >"$here/train19.txt" 2>&1
train 22 "$work/run22" >"$here/train22.txt" 2>&1
round_header
build/tests/checkpoint/ptn_compare_checkpoints "$work/run19/step-00002000.safetensors" \
  "$work/run22/step-00002000.safetensors"
for run in run19 run22; do
  build/trainer/ptn-eval --checkpoint "$work/$run/step-00002000.safetensors" --data "$work/data" --split test \
    --out "$work/eval-$run" >/dev/null
  python3 -c "import json,sys; print(sys.argv[1], json.load(open(sys.argv[2]))['methods']['model']['mean_iou'])" \
    "$run" "$work/eval-$run/eval.json"
done
