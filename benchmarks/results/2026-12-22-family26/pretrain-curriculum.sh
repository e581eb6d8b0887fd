# PTN-Proj on an encoder pre-trained through the whole curriculum (RNN-1 ... RNN-16, the
# paper's batch sizes) against joint training and a frozen random encoder (docs/training.md,
# "Encoder pre-training"), as run on 2026-12-22 from /work/main: the demo's 400 procedural
# chairs, f_dim 16, far fewer steps a stage than the paper's (lavapipe), then 1500 PTN-Proj
# steps of the small configuration each way, evaluated on the test split.
set -euo pipefail
export XDG_RUNTIME_DIR=/tmp PTN_VALIDATION=0
bin=build/trainer
E=${PTN_EXPERIMENT_DIR:-/tmp/exp}
O=benchmarks/results/2026-12-22-family26
[ -e "$E/data/train.ptnd" ] || "$bin/ptn-data" synth --categories chair --count 400 --val-share 0.1 --seed 1 --out "$E/data"
steps=1500,750,500,300,200,200 last=3450
[ -e "$E/pre/step-0000$last.safetensors" ] ||
  if [ -d "$E/pre" ]; then "$bin/ptn-pretrain" --resume "$E/pre"
  else "$bin/ptn-pretrain" --data "$E/data" --f-dim 16 --steps $steps --checkpoint-every 250 --out "$E/pre"; fi
cp "$E/pre/log.jsonl" "$O/pretrain-log.jsonl"
cp "$E/pre/mask_iou.json" "$O/pretrain-mask-iou.json"
cp "$E/pre/loss.png" "$O/pretrain-loss.png"
cp "$E/pre/strip-stage6-rnn16.png" "$O/pretrain-strip-rnn16.png"
for run in pretrained joint random; do
  case $run in
    pretrained) extra=(--encoder "$E/pre/step-0000$last.safetensors" --freeze-encoder) ;;
    joint) extra=() ;;
    random) extra=(--freeze-encoder) ;;
  esac
  [ -e "$E/$run/step-00001500.safetensors" ] ||
    "$bin/ptn-train" --data "$E/data" --config small --loss proj --steps 1500 --eval-every 0 "${extra[@]}" --out "$E/$run"
  "$bin/ptn-eval" --checkpoint "$E/$run/step-00001500.safetensors" --data "$E/data" --split test --out "$E/eval-$run"
  cp "$E/eval-$run/eval.json" "$O/eval-$run.json"
done
