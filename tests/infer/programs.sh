#!/bin/sh
# programs.sh PTN_DATA PTN_EVAL PTN_PREDICT MAKE_CHECKPOINT EXPECT_ERROR: ptn-eval and
# ptn-predict end to end on a tiny synthetic dataset with a freshly initialised f_dim 2
# model (the plumbing, not the accuracy), and their one-line errors.
set -e
data=$1 eval=$2 predict=$3 make=$4 expect=$5
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$data" synth --categories chair --count 4 --views 4 --azimuth-step 90 --test-share 0.5 --out "$tmp/data" >/dev/null
"$data" synth --categories chair --count 2 --views 2 --image-size 32 --test-share 0.5 --out "$tmp/small" >/dev/null
"$make" "$tmp/model.safetensors" 2
"$make" "$tmp/nometa.safetensors" 2 --no-meta

# ptn-eval: table, CSV with one row per view, plot and JSON.
"$eval" --checkpoint "$tmp/model.safetensors" --data "$tmp/data" --out "$tmp/eval" --batch 3 >"$tmp/eval.txt"
for word in model mean_shape nn_identity "VGG fc6" "thresholded at 0.5" chair; do
  grep -q -- "$word" "$tmp/eval.txt" || { echo "ptn-eval output lacks '$word':"; cat "$tmp/eval.txt"; exit 1; }
done
for f in eval.json iou_per_view.csv iou_per_view.png; do
  [ -s "$tmp/eval/$f" ] || { echo "ptn-eval did not write $f"; exit 1; }
done
[ "$(head -1 "$tmp/eval/iou_per_view.csv")" = "view,azimuth,model,mean_shape,nn,nn_identity" ] || {
  echo "bad CSV header"; cat "$tmp/eval/iou_per_view.csv"; exit 1; }
[ "$(wc -l <"$tmp/eval/iou_per_view.csv")" -eq 5 ] || { echo "CSV is not 4 views"; exit 1; }
grep -q '"azimuth": 270.0' "$tmp/eval/eval.json" || { echo "eval.json lacks view 3"; exit 1; }

# Two checkpoints side by side, named: one table, one CSV column and one JSON entry each.
"$make" "$tmp/model2.safetensors" 4
"$eval" --checkpoint "$tmp/model.safetensors" --checkpoint "$tmp/model2.safetensors" --name small --name wider \
  --data "$tmp/data" --out "$tmp/eval2" >"$tmp/eval2.txt" || { echo "ptn-eval with two checkpoints failed"; exit 1; }
[ "$(head -1 "$tmp/eval2/iou_per_view.csv")" = "view,azimuth,small,wider,mean_shape,nn,nn_identity" ] || {
  echo "two checkpoints: bad CSV header"; cat "$tmp/eval2/iou_per_view.csv"; exit 1; }
grep -q "^| wider | " "$tmp/eval2/eval.md" && grep -q '"wider": {' "$tmp/eval2/eval.json" && grep -q "f_dim 4" "$tmp/eval2.txt" ||
  { echo "two checkpoints: wrong report"; cat "$tmp/eval2/eval.md" "$tmp/eval2.txt"; exit 1; }
"$expect" "1 --name for 2 --checkpoint" "$eval" --checkpoint "$tmp/model.safetensors" --checkpoint "$tmp/model2.safetensors" \
  --name a --data "$tmp/data" --out "$tmp/e"
"$expect" "repeated, a baseline's name" "$eval" --checkpoint "$tmp/model.safetensors" --name nn --data "$tmp/data" --out "$tmp/e"

# Out of category: a dataset with only a test split, the baselines from the training dataset.
"$data" synth --categories bed --count 2 --views 4 --azimuth-step 90 --test-share 1 --out "$tmp/beds" >/dev/null
"$eval" --checkpoint "$tmp/model.safetensors" --data "$tmp/beds" --baselines-from "$tmp/data" --out "$tmp/eval-beds" \
  >"$tmp/eval-beds.txt" || { echo "ptn-eval --baselines-from failed"; exit 1; }
grep -q "bed" "$tmp/eval-beds.txt" && grep -q "\"baselines_from\": \"$tmp/data\"" "$tmp/eval-beds/eval.json" ||
  { echo "ptn-eval --baselines-from: wrong report"; cat "$tmp/eval-beds.txt"; exit 1; }
"$expect" "train.ptnd: no such split" "$eval" --checkpoint "$tmp/model.safetensors" --data "$tmp/beds" --out "$tmp/e"

# --limit spreads its objects over the split's categories; --figure draws the paper's Figure 2.
"$data" synth --categories bed,train --count 2 --views 4 --azimuth-step 90 --test-share 1 --out "$tmp/two" >/dev/null
"$eval" --checkpoint "$tmp/model.safetensors" --checkpoint "$tmp/model2.safetensors" --data "$tmp/two" \
  --baselines-from "$tmp/data" --limit 2 --figure 2 --out "$tmp/eval-two" >"$tmp/eval-two.txt" ||
  { echo "ptn-eval --limit --figure failed"; cat "$tmp/eval-two.txt"; exit 1; }
grep -A3 '"bed": {' "$tmp/eval-two/eval.json" | grep -q '"instances": 4' || { echo "--limit 2: no bed"; exit 1; }
grep -A3 '"train": {' "$tmp/eval-two/eval.json" | grep -q '"instances": 4' || { echo "--limit 2: no train"; exit 1; }
[ -s "$tmp/eval-two/qualitative.png" ] || { echo "--figure wrote no qualitative.png"; exit 1; }

# ptn-predict from a PNG of another size, and from a dataset view.
"$predict" --checkpoint "$tmp/model.safetensors" --image "$tmp/eval/iou_per_view.png" --out "$tmp/p1" >/dev/null
"$predict" --checkpoint "$tmp/model.safetensors" --data "$tmp/data" --object 1 --view 2 --out "$tmp/p2" >/dev/null
for p in p1 p2; do
  for ext in npy binvox png; do
    [ -s "$tmp/$p.$ext" ] || { echo "ptn-predict did not write $p.$ext"; exit 1; }
  done
  # A fresh model predicts about 0.5 everywhere, so the mesh may be empty: the file must exist.
  [ -e "$tmp/$p.obj" ] || { echo "ptn-predict did not write $p.obj"; exit 1; }
done

# One-line errors, exit status 1.
"$expect" "no such checkpoint" "$eval" --checkpoint "$tmp/missing.safetensors" --data "$tmp/data" --out "$tmp/e"
"$expect" "not a checkpoint" "$eval" --checkpoint "$tmp/eval/iou_per_view.csv" --data "$tmp/data" --out "$tmp/e"
"$expect" "not a PTN model checkpoint" "$predict" --checkpoint "$tmp/nometa.safetensors" --data "$tmp/data" --out "$tmp/e"
"$expect" "dataset incompatible.*image" "$eval" --checkpoint "$tmp/model.safetensors" --data "$tmp/small" --out "$tmp/e"
"$expect" "no such dataset" "$eval" --checkpoint "$tmp/model.safetensors" --data "$tmp/nowhere" --out "$tmp/e"
"$expect" "eval.json" "$predict" --checkpoint "$tmp/model.safetensors" --image "$tmp/eval/eval.json" --out "$tmp/e"
"$expect" "exactly one of --image and --data" "$predict" --checkpoint "$tmp/model.safetensors" --out "$tmp/e"
"$expect" "--view 9 out of range" "$predict" --checkpoint "$tmp/model.safetensors" --data "$tmp/data" --view 9 --out "$tmp/e"
echo "ptn-eval and ptn-predict: all checks passed"
