#!/usr/bin/env bash
# The demo, from nothing: sets everything up, generates procedural chairs, trains
# PTN-Proj (small configuration, silhouettes only) on the default Vulkan device for a
# number of steps, evaluates on the test split next to the baselines, and renders a few
# predictions. Everything lands in demo/ (PTN_DEMO_DIR); run it again to train that many
# steps more. PTN_DEMO_STEPS sets the steps (default 2000: the model, not the host, decides
# what it learns; README.md gives the time on two CPUs), PTN_DEMO_MINUTES a time limit on
# top (default none). Arguments go to ptn-train (for example --device 1).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
bin=build/trainer
out=${PTN_DEMO_DIR:-demo}
steps=${PTN_DEMO_STEPS:-2000}
limit=()
[ -n "${PTN_DEMO_MINUTES:-}" ] && limit=(--minutes "$PTN_DEMO_MINUTES")

echo "== 1. data: 400 procedural chairs, 24 views each (ptn-data synth)"
if [ ! -e "$out/data/train.ptnd" ]; then
  "$bin/ptn-data" synth --categories chair --count 400 --val-share 0.1 --seed 1 --out "$out/data"
fi

echo "== 2. training PTN-Proj for $steps steps (ptn-train, log in $out/run)"
last_checkpoint() { ls "$out/run"/step-*.safetensors 2>/dev/null | sort | tail -n 1; }
if [ -n "$(last_checkpoint)" ]; then
  done_steps=$((10#$(basename "$(last_checkpoint)" .safetensors | sed 's/^step-//')))
  "$bin/ptn-train" --resume "$out/run" --steps $((done_steps + steps)) "${limit[@]}" "$@"
else
  "$bin/ptn-train" --data "$out/data" --config small --loss proj --steps "$steps" \
    "${limit[@]}" --eval-every 100 --eval-objects 40 --out "$out/run" "$@"
fi
checkpoint=$(last_checkpoint)

echo "== 3. test IoU against the baselines (ptn-eval, details in $out/eval)"
"$bin/ptn-eval" --checkpoint "$checkpoint" --data "$out/data" --split test --out "$out/eval"

echo "== 4. predictions of test objects (ptn-predict, in $out/predict)"
mkdir -p "$out/predict"
for i in 0 7 14 21; do
  "$bin/ptn-predict" --checkpoint "$checkpoint" --data "$out/data" --split test --object "$i" --view 4 \
    --out "$out/predict/chair-$i" >/dev/null
done
echo "wrote $out/predict/chair-{0,7,14,21}.{png,obj,npy,binvox}; loss curve $out/run/loss.png"
