#!/usr/bin/env bash
# The paper's Table 1 (single class) and Figures 2 and 3: PTN-Proj, PTN-Comb and CNN-Vol
# trained on chairs, each evaluated with every view of every test object as input, and on
# part of the training split, beside the mean shape and the nearest neighbours; a picture
# of predictions of the three (qualitative.png) and the IoU per input azimuth
# (iou_per_view.png). Results in experiments/SIZE/chair-VIEWS/{test,train}.
#
# Usage: scripts/experiments/chair.sh [tiny|small|paper] [all|narrow|sparse]
#   narrow is the paper's chair-N (8 views, 0 to 105 degrees) and sparse its chair-S (8 views
#   45 degrees apart): they restrict training's input and supervising views, while
#   evaluation still takes all 24 views as inputs.
#   small: 400 procedural chairs, 2000 steps a model at f_dim 16, the encoder trained with
#   the decoder; 28 to 38 minutes (all, narrow, sparse) on two cores of cpu family 26 while
#   builds shared them (docs/results.md). paper: 2000 chairs (or ShapeNet's with PTN_SHAPENET=ROOT),
#   f_dim 64, 80000 steps after pre-training the encoder: for a GPU.
# Re-running it continues an interrupted run; delete a directory to redo that part.
source "$(dirname "$0")/lib.sh"
views=${2:-all}
case $views in all | narrow | sparse) ;; *) echo "$0: views must be all, narrow or sparse" >&2; exit 2 ;; esac
exp_init "chair-$views" "${1:-small}"
start=$(date +%s)
data=$root/data/chair
exp_data "$data" chair chair "$objects" --val-share 0.1
exp_encoder "$root/pretrain/chair-$views" "$views" "$data"

exp_losses "$dir" "$data" "$views" "${encoder[@]}"
cat "$dir/test/eval.md"
echo "chair-$views ($size) in $(exp_elapsed "$start"): $dir/test/eval.md, $dir/train/eval.md, $dir/test/qualitative.png"
