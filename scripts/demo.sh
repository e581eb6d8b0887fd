#!/usr/bin/env bash
# The demo, from nothing: sets everything up, generates procedural chairs, trains
# PTN-Proj (small configuration, silhouettes only) on the default Vulkan device for a
# bounded time, evaluates on the test split next to the baselines, and renders a few
# predictions. Everything lands in demo/ (PTN_DEMO_DIR); run it again to continue.
# PTN_DEMO_MINUTES sets the training time (default 11, for about 15 minutes in all on
# a 2-core CPU with lavapipe). Arguments go to ptn-train (for example --device 1).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
bin=build/trainer
out=${PTN_DEMO_DIR:-demo}
minutes=${PTN_DEMO_MINUTES:-11}

echo "== 1. data: 400 procedural chairs, 24 views each (ptn-data synth)"
if [ ! -e "$out/data/train.ptnd" ]; then
  "$bin/ptn-data" synth --categories chair --count 400 --val-share 0.1 --seed 1 --out "$out/data"
fi

echo "== 2. training PTN-Proj for $minutes minutes (ptn-train, log in $out/run)"
if ls "$out/run"/step-*.safetensors >/dev/null 2>&1; then
  "$bin/ptn-train" --resume "$out/run" --minutes "$minutes" "$@"
else
  "$bin/ptn-train" --data "$out/data" --config small --loss proj --steps 100000 \
    --minutes "$minutes" --eval-every 100 --eval-objects 40 --out "$out/run" "$@"
fi
checkpoint=$(ls "$out/run"/step-*.safetensors | sort | tail -n 1)

echo "== 3. test IoU against the baselines (ptn-eval, details in $out/eval)"
"$bin/ptn-eval" --checkpoint "$checkpoint" --data "$out/data" --split test --out "$out/eval"

echo "== 4. predictions of test objects (ptn-predict, in $out/predict)"
mkdir -p "$out/predict"
for i in 0 7 14 21; do
  "$bin/ptn-predict" --checkpoint "$checkpoint" --data "$out/data" --split test --object "$i" --view 4 \
    --out "$out/predict/chair-$i" >/dev/null
done
echo "wrote $out/predict/chair-{0,7,14,21}.{png,obj,npy,binvox}; loss curve $out/run/loss.png"
