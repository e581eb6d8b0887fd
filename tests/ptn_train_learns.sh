#!/bin/sh
# ptn_train_learns.sh PTN_DATA PTN_TRAIN: a tiny PTN-Proj model on a tiny procedural set
# (the small preset's recipe) lowers its projection loss by a stated factor within a
# bounded number of steps.
set -eu
data=$1
train=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$data" synth --categories chair --count 8 --views 8 --test-share 0 --out "$dir/d" >/dev/null 2>&1
"$train" --data "$dir/d" --f-dim 4 --batch 4 --steps 60 --log-every 1 --eval-every 0 --checkpoint-every 60 \
  --out "$dir/run" >/dev/null 2>&1 ||
  { echo "training failed"; exit 1; }
# Per-step losses vary with the batch by up to 2x: compare the mean of the first 5 steps
# with that of the last 10 (measured on lavapipe: 36.6 and 13.1, lowered 2.8x).
awk -F'"loss":' 'NF > 1 { split($2, a, ","); loss[++n] = a[1] }
  END {
    for (i = 1; i <= 5; i++) first += loss[i] / 5
    for (i = 1; i <= 10; i++) last += loss[n - 10 + i] / 10
    printf "loss %.3f over steps 1-5, %.3f over steps %d-%d: lowered %.2fx\n", first, last, n - 9, n, first / last
    if (n != 60 || !(first >= 2 * last)) { print "want 60 steps and the loss lowered at least 2x"; exit 1 }
  }' "$dir/run/log.jsonl"
