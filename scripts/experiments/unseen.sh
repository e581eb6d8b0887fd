#!/usr/bin/env bash
# The paper's Table 3 (out of category): the chair models (chair.sh) and the 13-category
# models (multiclass.sh) evaluated on the paper's 5 unseen categories, per category, with
# the baselines taken from the training data of each model. Trains those models first where
# they are missing. Results in experiments/SIZE/unseen/{chair,multiclass}.
#
# Usage: scripts/experiments/unseen.sh [tiny|small|paper]
#   small: 50 procedural objects of each unseen category (wardrobe stands in for cabinet,
#   docs/data.md); 19 minutes on two cores of cpu family 26 once the models existed, while
#   builds shared them (docs/results.md).
source "$(dirname "$0")/lib.sh"
exp_init unseen "${1:-small}"
case $size in
  tiny) per_category=2 ;;
  small) per_category=50 ;;
  paper) per_category=200 ;;
esac
scripts/experiments/chair.sh "$size" all
scripts/experiments/multiclass.sh "$size"
start=$(date +%s)
data=$root/data/unseen
exp_data "$data" paper-unseen paper-unseen "$per_category" --test-share 1

for trained in chair-all:chair multiclass:paper13; do
  models=${trained%%:*} training_data=$root/data/${trained##*:}
  steps_done=$(ls "$root/$models/proj"/step-*.safetensors | sort | tail -n 1)
  steps_done=$((10#$(basename "$steps_done" .safetensors | sed 's/^step-//')))
  checkpoints=()
  for loss in proj comb vol; do
    checkpoints+=(--checkpoint "$(exp_checkpoint "$root/$models/$loss" "$steps_done")" --name "$loss")
  done
  exp_eval "$dir/${models%-all}" "${checkpoints[@]}" --data "$data" --baselines-from "$training_data" \
    --split test --figure "$figure"
  cat "$dir/${models%-all}/eval.md"
done
echo "unseen ($size) in $(exp_elapsed "$start"): $dir/chair/eval.md, $dir/multiclass/eval.md"
