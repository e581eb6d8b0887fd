#!/bin/sh
# ptn_train_cli.sh PTN_DATA PTN_TRAIN: a run interrupted and resumed ends bit-identical to
# one that was never interrupted, and to a second run with the same seed; checkpoints, log
# and loss curve appear; PTN-Comb on projected targets and config files work; a run
# directory with checkpoints is not overwritten.
set -eu
data=$1
train=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$data" synth --categories chair --count 5 --views 4 --test-share 0 --val-share 0.2 --out "$dir/d" >/dev/null 2>&1
tiny="--data $dir/d --f-dim 2 --batch 2 --checkpoint-every 2 --eval-every 2 --log-every 1 --lr 1e-3"
"$train" $tiny --steps 6 --out "$dir/a" >/dev/null 2>&1 || { echo "uninterrupted run failed"; "$train" $tiny --steps 6 --out "$dir/a2"; exit 1; }
"$train" $tiny --steps 3 --out "$dir/b" >/dev/null 2>&1 || { echo "first half failed"; exit 1; }
"$train" --resume "$dir/b" --steps 6 >/dev/null 2>&1 || { echo "resume failed"; "$train" --resume "$dir/b" --steps 6; exit 1; }
cmp "$dir/a/step-00000006.safetensors" "$dir/b/step-00000006.safetensors" ||
  { echo "resumed run differs from the uninterrupted one"; exit 1; }
"$train" $tiny --steps 6 --out "$dir/a-again" >/dev/null 2>&1 || { echo "second run failed"; exit 1; }
cmp "$dir/a/step-00000006.safetensors" "$dir/a-again/step-00000006.safetensors" ||
  { echo "two runs with the same seed differ"; exit 1; }
for f in log.jsonl loss.png step-00000002.safetensors step-00000004.safetensors; do
  [ -s "$dir/a/$f" ] || { echo "missing $f"; exit 1; }
done
[ "$(grep -c '"step"' "$dir/b/log.jsonl")" -eq 6 ] || { echo "resumed log has $(grep -c step "$dir/b/log.jsonl") lines, want 6"; exit 1; }
grep -q val_iou "$dir/a/log.jsonl" || { echo "no validation IoU in the log"; exit 1; }
# PTN-Comb on the original's projected targets, narrow views, frozen encoder.
"$train" $tiny --steps 2 --loss comb --silhouettes projected --views narrow --freeze-encoder --out "$dir/c" \
  >/dev/null 2>&1 || { echo "comb / projected run failed"; exit 1; }
grep -q '"vol":[1-9]' "$dir/c/log.jsonl" || { echo "comb run logged no volume loss"; exit 1; }
# --encoder takes the encoder's tensors from a checkpoint (of ptn-train or ptn-pretrain),
# naming them; another width or a file that is no checkpoint is a one-line error.
"$train" $tiny --steps 2 --encoder "$dir/a/step-00000006.safetensors" --freeze-encoder --out "$dir/e" >"$dir/out" 2>&1 ||
  { echo "--encoder run failed: $(cat "$dir/out")"; exit 1; }
grep -q "encoder from .*step-00000006.safetensors: encoder.conv1.weight, .*, encoder.identity.bias$" "$dir/out" ||
  { echo "--encoder did not name the tensors it took: $(cat "$dir/out")"; exit 1; }
if "$train" --data "$dir/d" --f-dim 4 --batch 2 --steps 1 --encoder "$dir/a/step-00000006.safetensors" --out "$dir/e4" 2>"$dir/err"; then
  echo "took an encoder of another width"; exit 1; fi
grep -q "error: .*step-00000006.safetensors: an encoder of f_dim 2, this model's is 4" "$dir/err" ||
  { echo "unexpected error for an encoder of another width: $(cat "$dir/err")"; exit 1; }
if "$train" $tiny --steps 1 --encoder "$dir/a/log.jsonl" --out "$dir/e5" 2>"$dir/err"; then echo "took an encoder from a log"; exit 1; fi
grep -q "error: not a checkpoint" "$dir/err" || { echo "unexpected error for an encoder from a log: $(cat "$dir/err")"; exit 1; }
# A config file sets options, and the command line overrides it.
printf 'steps = 2\nf-dim = 2\nbatch = 2\nlog-every = 1\n' >"$dir/run.toml"
"$train" --data "$dir/d" --config-file "$dir/run.toml" --batch 3 --out "$dir/f" >"$dir/out" 2>&1 || { echo "config file run failed"; exit 1; }
grep -q "f_dim 2, .*batch 3 x" "$dir/out" || { echo "config file not applied: $(head -1 "$dir/out")"; exit 1; }
[ -s "$dir/f/step-00000002.safetensors" ] || { echo "config file run: no step-2 checkpoint"; exit 1; }
if "$train" $tiny --steps 2 --out "$dir/a" 2>"$dir/err"; then echo "overwrote a run"; exit 1; fi
grep -q "already holds checkpoints; use --resume" "$dir/err" || { echo "unexpected error: $(cat "$dir/err")"; exit 1; }

# Bad input: a dataset the model cannot take, a corrupt record, a run whose only
# checkpoint is truncated, weights that overflow.
"$data" synth --categories chair --count 2 --views 2 --image-size 32 --test-share 0 --out "$dir/d32" >/dev/null 2>&1
if "$train" --data "$dir/d32" --f-dim 2 --batch 2 --steps 1 --out "$dir/g" 2>"$dir/err"; then echo "trained on 32x32 images"; exit 1; fi
grep -q "error: .*image" "$dir/err" || { echo "unexpected error for 32x32 images: $(cat "$dir/err")"; exit 1; }
# A corrupt record (one byte in the middle of the records changed) stops the run at start.
mkdir -p "$dir/dc"
cp "$dir/d/train.ptnd" "$dir/dc/train.ptnd"
printf '\001' | dd of="$dir/dc/train.ptnd" bs=1 seek=$(($(wc -c <"$dir/d/train.ptnd") / 2)) conv=notrunc 2>/dev/null
if "$train" --data "$dir/dc" --f-dim 2 --batch 2 --steps 1 --out "$dir/h" 2>"$dir/err"; then echo "trained on a corrupt record"; exit 1; fi
grep -q "error: .*checksum mismatch (corrupt record)" "$dir/err" || { echo "unexpected error for a corrupt record: $(cat "$dir/err")"; exit 1; }
mkdir -p "$dir/t"
head -c 1000 "$dir/a/step-00000002.safetensors" >"$dir/t/step-00000002.safetensors"
if "$train" --resume "$dir/t" 2>"$dir/err"; then echo "resumed from a truncated checkpoint"; exit 1; fi
grep -q "no readable checkpoint" "$dir/err" || { echo "unexpected error for a truncated checkpoint: $(cat "$dir/err")"; exit 1; }
# Weights that overflow (lr 1e30: step 1 moves them by 1e30, step 2 overflows) stop the run
# with a message naming the step; the step-1 checkpoint stays, and nothing after it appears.
if "$train" --data "$dir/d" --f-dim 2 --batch 2 --steps 5 --lr 1e30 --checkpoint-every 1 --out "$dir/n" >/dev/null 2>"$dir/err"; then echo "trained past overflowing weights"; exit 1; fi
grep -q "error: .* at step 2; stopping: the last checkpoint, .*step-00000001.safetensors, is kept" "$dir/err" ||
  { echo "unexpected error for overflowing weights: $(cat "$dir/err")"; exit 1; }
[ "$(ls "$dir/n" | grep -c safetensors)" -eq 1 ] || { echo "checkpoints after the overflow: $(ls "$dir/n")"; exit 1; }
# It resumes (and, with the run's lr, overflows again at step 2).
"$train" --resume "$dir/n" >"$dir/out" 2>&1 || true
grep -q "resuming .* from step 1" "$dir/out" && grep -q "at step 2; stopping" "$dir/out" ||
  { echo "the kept checkpoint does not resume: $(cat "$dir/out")"; exit 1; }
echo ok
