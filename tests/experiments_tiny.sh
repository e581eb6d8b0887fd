#!/bin/sh
# experiments_tiny.sh BIN_DIR: every experiment script at size tiny writes its evaluations
# and figures, and tables.py makes all of docs/results.md's tables of them; a second run
# redoes nothing and changes nothing; a run whose last checkpoint and evaluations are gone
# resumes from the checkpoint before and ends with the same bytes.
set -eu
repo=$(cd "$(dirname "$0")/.." && pwd)
export PTN_BIN=$1 PTN_EXP_DIR
PTN_EXP_DIR=$(mktemp -d)
trap 'rm -rf "$PTN_EXP_DIR"' EXIT
run() { "$repo/scripts/experiments/all.sh" tiny >"$PTN_EXP_DIR/log" 2>&1 || { cat "$PTN_EXP_DIR/log"; exit 1; }; }
run
t=$PTN_EXP_DIR/tiny
for f in chair-all/test/eval.json chair-all/test/qualitative.png chair-all/test/iou_per_view.png \
  chair-all/train/eval.json chair-narrow/test/eval.md chair-sparse/train/eval.md multiclass/test/eval.json \
  multiclass/train/eval.json unseen/chair/eval.json unseen/multiclass/eval.json; do
  [ -s "$t/$f" ] || { echo "missing $f"; cat "$PTN_EXP_DIR/log"; exit 1; }
done
# The chair models are used out of category with the chair baselines, the 13-category ones with theirs.
grep -q '"baselines_from": *"[^"]*data/chair"' "$t/unseen/chair/eval.json" || { echo "unseen/chair: wrong baselines"; exit 1; }
grep -q '"baselines_from": *"[^"]*data/paper13"' "$t/unseen/multiclass/eval.json" || { echo "unseen/multiclass: wrong baselines"; exit 1; }
# Narrow views reached the trainer.
grep -q 'views[^,]*narrow' "$t/chair-narrow/proj/step-00000004.safetensors" ||
  { echo "chair-narrow did not train on narrow views"; exit 1; }
tr -d ' \n' <"$t/chair-narrow/test/eval.json" | grep -q '"nn_views":\[0,1,2,3,4,5,6,7\]' ||
  { echo "chair-narrow's nearest neighbours searched other views"; exit 1; }
# The tables of docs/results.md, every part present.
python3 "$repo/scripts/experiments/tables.py" "$t" >"$PTN_EXP_DIR/tables.md"
[ "$(grep -c '^### Table\|^### Supplementary' "$PTN_EXP_DIR/tables.md")" -eq 4 ] || { echo "tables missing"; exit 1; }
grep -q 'Not run yet' "$PTN_EXP_DIR/tables.md" && { echo "tables.py misses results"; cat "$PTN_EXP_DIR/tables.md"; exit 1; }
grep -q '^| wardrobe |' "$PTN_EXP_DIR/tables.md" || { echo "no out-of-category rows"; exit 1; }
# publish.sh: the evaluations and logs without checkpoints, the tables and the retrieval bounds.
PTN_RESULTS_DIR=$PTN_EXP_DIR/published "$repo/scripts/experiments/publish.sh" tiny >/dev/null
p=$PTN_EXP_DIR/published/tiny
[ -s "$p/chair-all/test/qualitative.png" ] && [ -s "$p/multiclass/proj/log.jsonl" ] && cmp -s "$p/tables.md" "$PTN_EXP_DIR/tables.md" ||
  { echo "publish.sh: missing files"; exit 1; }
[ "$(grep -c '^| \*\*all\*\* |' "$p/retrieval.md")" -eq 4 ] || { echo "publish.sh: retrieval.md incomplete"; cat "$p/retrieval.md"; exit 1; }
[ -z "$(find "$p" -name '*.safetensors' -o -name '*.ptnd')" ] || { echo "publish.sh copied checkpoints or data"; exit 1; }
rm -r "$PTN_EXP_DIR/published"
find "$t" -type f -exec md5sum {} + | sort -k2 >"$PTN_EXP_DIR/before"
run
grep -q ': training [0-9]\|: pre-training the\|: resuming' "$PTN_EXP_DIR/log" && { echo "a second run trained again"; cat "$PTN_EXP_DIR/log"; exit 1; }
find "$t" -type f -exec md5sum {} + | sort -k2 | cmp -s - "$PTN_EXP_DIR/before" || { echo "a second run changed files"; exit 1; }
rm -r "$t/chair-all/comb/step-00000004.safetensors" "$t/chair-all/test" "$t/chair-all/train" "$t/unseen/chair"
run
grep -q 'chair-all/comb: resuming' "$PTN_EXP_DIR/log" || { echo "no resume of chair-all/comb"; cat "$PTN_EXP_DIR/log"; exit 1; }
find "$t" -type f ! -name log.jsonl ! -name loss.png -exec md5sum {} + | sort -k2 >"$PTN_EXP_DIR/after"
grep -v 'log.jsonl\|loss.png' "$PTN_EXP_DIR/before" | cmp -s - "$PTN_EXP_DIR/after" ||
  { echo "the resumed experiment differs:"; grep -v 'log.jsonl\|loss.png' "$PTN_EXP_DIR/before" | diff - "$PTN_EXP_DIR/after"; exit 1; }
echo "experiments at size tiny: written, idempotent, resumed to the same bytes"
