#!/usr/bin/env bash
# publish.sh [SIZE]: copies what the experiments of SIZE (default small) produced into
# docs/results/SIZE (PTN_RESULTS_DIR/SIZE if set; every eval.json, eval.md, CSV and figure, and each training run's
# log.jsonl and loss curve, no checkpoints), and writes the tables of docs/results.md from
# them into docs/results/SIZE/tables.md, and retrieval.md (scripts/experiments/retrieval.py).
set -euo pipefail
cd "$(dirname "$0")/../.."
size=${1:-small}
from=${PTN_EXP_DIR:-experiments}/$size
to=${PTN_RESULTS_DIR:-docs/results}/$size
[ -d "$from" ] || { echo "$0: no $from: run scripts/experiments/all.sh $size first" >&2; exit 1; }
mkdir -p "$to"
(cd "$from" && find . -path ./data -prune -o -type f \( -name eval.json -o -name eval.md -o -name '*.csv' \
  -o -name '*.png' -o -name log.jsonl \) -print) | while read -r f; do
  mkdir -p "$to/$(dirname "$f")"
  cp "$from/$f" "$to/$f"
done
python3 scripts/experiments/tables.py "$from" >"$to/tables.md"
# How far retrieval can go on each evaluated set (docs/results.md, "Why").
: >"$to/retrieval.md"
for pair in chair:chair paper13:paper13 chair:unseen paper13:unseen; do
  train=$from/data/${pair%%:*} test=$from/data/${pair##*:}
  [ -e "$train/done" ] && [ -e "$test/done" ] || continue
  /usr/bin/python3 scripts/experiments/retrieval.py "$train" "$test" >>"$to/retrieval.md"
  echo >>"$to/retrieval.md"
done
echo "wrote $to, $to/tables.md and $to/retrieval.md"
