# A first, small comparison of PTN-Proj on a pre-trained encoder with joint training
# (docs/training.md, "Encoder pre-training"), as run on 2026-12-21 from /work/main: the
# demo's 400 procedural chairs, a short curriculum (RNN-1, RNN-2 at batch 8: the paper's
# is far out of reach on lavapipe), then 1500 PTN-Proj steps of the small configuration each
# on the frozen pre-trained encoder and trained jointly (a third run on a frozen random
# encoder was left out for time: this VM lost 40 % of its CPU to steal during the run).
set -euo pipefail
export XDG_RUNTIME_DIR=/tmp PTN_VALIDATION=0
bin=build/trainer
E=${PTN_EXPERIMENT_DIR:-/tmp/exp}
O=benchmarks/results/2026-12-21c-family25
[ -e "$E/data/train.ptnd" ] || "$bin/ptn-data" synth --categories chair --count 400 --val-share 0.1 --seed 1 --out "$E/data"
"$bin/ptn-pretrain" --data "$E/data" --f-dim 16 --curriculum 1,2 --batches 8,8 --steps 200,100 --checkpoint-every 100 \
  --out "$E/pre"
cp "$E/pre/log.jsonl" "$O/pretrain-log.jsonl"
cp "$E/pre/strip-stage2-rnn2.png" "$O/pretrain-strip-rnn2.png"
cp "$E/pre/mask_iou.json" "$O/pretrain-mask-iou.json"
for run in pretrained joint; do
  case $run in
    pretrained) extra=(--encoder "$E/pre/step-00000300.safetensors" --freeze-encoder) ;;
    joint) extra=() ;;
  esac
  "$bin/ptn-train" --data "$E/data" --config small --loss proj --steps 1500 --eval-every 0 "${extra[@]}" --out "$E/$run"
  "$bin/ptn-eval" --checkpoint "$E/$run/step-00001500.safetensors" --data "$E/data" --split test --out "$E/eval-$run"
  cp "$E/eval-$run/eval.json" "$O/eval-$run.json"
done
