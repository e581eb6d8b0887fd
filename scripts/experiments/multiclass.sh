#!/usr/bin/env bash
# The paper's Table 2: one model of each loss (PTN-Proj, PTN-Comb, CNN-Vol) trained on the
# paper's 13 categories together, its test IoU per category and on average beside the mean
# shape and the nearest neighbours, and on part of the training split. Results in
# experiments/SIZE/multiclass/{test,train}.
#
# Usage: scripts/experiments/multiclass.sh [tiny|small|paper]
#   small: 100 procedural objects of each category (13 procedural families stand in for
#   ShapeNet's, docs/data.md), 2500 steps a model at f_dim 16, the encoder trained with the
#   decoder; 28 minutes on two quiet cores of cpu family 26, 41 while builds shared them
#   (docs/results.md).
#   paper: 1000 objects a category (or ShapeNet's with PTN_SHAPENET=ROOT), f_dim 64, 300000
#   steps after pre-training the encoder: for a GPU.
# Re-running it continues an interrupted run; delete a directory to redo that part.
source "$(dirname "$0")/lib.sh"
exp_init multiclass "${1:-small}"
case $size in
  tiny) per_category=5 ;;
  small) per_category=100 steps=2500 train_eval=130 ;;
  paper) per_category=1000 steps=300000 ;;
esac
start=$(date +%s)
data=$root/data/paper13
exp_data "$data" paper13 paper13 "$per_category" --val-share 0.1
exp_encoder "$root/pretrain/paper13" all "$data"

exp_losses "$dir" "$data" all "${encoder[@]}"
cat "$dir/test/eval.md"
echo "multiclass ($size) in $(exp_elapsed "$start"): $dir/test/eval.md, $dir/train/eval.md"
