#!/bin/sh
# ptn_pretrain_cli.sh PTN_DATA PTN_PRETRAIN PTN_TRAIN: a pre-training curriculum writes its
# checkpoints, log, loss curve and a strip per stage; resumed in the middle of a stage or
# between stages it ends byte-identical to the uninterrupted run; ptn-train --encoder takes
# its encoder; bad curricula and datasets are one-line errors.
set -eu
data=$1
pretrain=$2
train=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# 8 views 15 degrees apart (not a full circle: at most 7 turns), 5 objects.
"$data" synth --categories chair --count 5 --views 8 --test-share 0 --val-share 0.2 --out "$dir/d" >/dev/null 2>&1
tiny="--data $dir/d --f-dim 2 --curriculum 1,2 --batches 2,2 --steps 3 --checkpoint-every 2 --log-every 1"
"$pretrain" $tiny --out "$dir/a" >"$dir/out" 2>&1 || { echo "pre-training failed: $(cat "$dir/out")"; exit 1; }
for f in log.jsonl loss.png mask_iou.json strip-stage1-rnn1.png strip-stage2-rnn2.png step-00000002.safetensors \
    step-00000003.safetensors step-00000004.safetensors step-00000006.safetensors; do
  [ -s "$dir/a/$f" ] || { echo "missing $f"; exit 1; }
done
[ "$(grep -c '"step"' "$dir/a/log.jsonl")" -eq 6 ] || { echo "the log has $(grep -c step "$dir/a/log.jsonl") lines, want 6"; exit 1; }
grep -q '"stage":2,"step":6,"turns":2' "$dir/a/log.jsonl" || { echo "no stage-2 line: $(tail -1 "$dir/a/log.jsonl")"; exit 1; }
grep -q '"stage 2"' "$dir/a/mask_iou.json" && grep -q '"turns": 2' "$dir/a/mask_iou.json" ||
  { echo "mask_iou.json: $(cat "$dir/a/mask_iou.json")"; exit 1; }
# Resumed from step 2 (inside stage 1) and from step 3 (the end of stage 1).
for from in 2 3; do
  mkdir "$dir/r$from"
  cp "$dir/a/log.jsonl" "$dir/a/step-0000000$from.safetensors" "$dir/r$from/"
  "$pretrain" --resume "$dir/r$from" >"$dir/out" 2>&1 || { echo "resume from $from failed: $(cat "$dir/out")"; exit 1; }
  grep -q "resuming .* from step $from" "$dir/out" || { echo "resume from $from: $(head -1 "$dir/out")"; exit 1; }
  cmp "$dir/a/step-00000006.safetensors" "$dir/r$from/step-00000006.safetensors" ||
    { echo "resumed from step $from, the run differs from the uninterrupted one"; exit 1; }
  [ "$(grep -c '"step"' "$dir/r$from/log.jsonl")" -eq 6 ] || { echo "resumed log: $(cat "$dir/r$from/log.jsonl")"; exit 1; }
done
# ptn-train takes the pre-trained encoder.
"$train" --data "$dir/d" --f-dim 2 --batch 2 --steps 1 --encoder "$dir/a/step-00000006.safetensors" --freeze-encoder \
  --out "$dir/t" >"$dir/out" 2>&1 || { echo "ptn-train --encoder failed: $(cat "$dir/out")"; exit 1; }
grep -q "encoder from .*: encoder.conv1.weight, .*encoder.identity.bias$" "$dir/out" || { echo "$(cat "$dir/out")"; exit 1; }
# Bad input: each a one-line error, before any checkpoint.
expect() {  # expect MESSAGE ARGS...: the run fails with MESSAGE and writes no checkpoint
  message=$1; shift
  rm -rf "$dir/bad"
  if "$pretrain" "$@" --out "$dir/bad" 2>"$dir/err" >/dev/null; then echo "accepted: $*"; exit 1; fi
  grep -q "error: .*$message" "$dir/err" || { echo "unexpected error for $*: $(cat "$dir/err")"; exit 1; }
  [ -z "$(ls "$dir/bad" 2>/dev/null | grep safetensors)" ] || { echo "a checkpoint after: $*"; exit 1; }
}
expect "curriculum must increase: 1 after 2" --data "$dir/d" --f-dim 2 --curriculum 2,1 --steps 1
expect "with 8 turns needs 9 views in a row; the 8 views allowed give at most 7" --data "$dir/d" --f-dim 2 --curriculum 1,8 --steps 1
expect "steps: 3 values for 2 stages" --data "$dir/d" --f-dim 2 --curriculum 1,2 --steps 1,1,1
"$data" synth --categories chair --count 2 --views 1 --test-share 0 --out "$dir/d1" >/dev/null 2>&1
expect "needs 2 views in a row; the 1 views allowed give at most 0" --data "$dir/d1" --f-dim 2 --curriculum 1 --steps 1
if "$pretrain" $tiny --out "$dir/a" 2>"$dir/err"; then echo "overwrote a run"; exit 1; fi
grep -q "already holds checkpoints; use --resume" "$dir/err" || { echo "unexpected error: $(cat "$dir/err")"; exit 1; }
echo ok
