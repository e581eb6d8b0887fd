#!/usr/bin/env bash
# Every experiment of docs/results.md in turn: chair (Table 1, Figures 2 and 3), the 13
# categories (Table 2), out of category (Table 3), then chair with narrow and sparse views.
# Usage: scripts/experiments/all.sh [tiny|small|paper]; re-running it continues where it
# stopped. The time each part takes at small is in its script and in docs/results.md.
set -euo pipefail
cd "$(dirname "$0")"
size=${1:-small}
start=$(date +%s)
./chair.sh "$size" all
./multiclass.sh "$size"
./unseen.sh "$size"
./chair.sh "$size" narrow
./chair.sh "$size" sparse
echo "all experiments ($size) in $(( ($(date +%s) - start + 30) / 60 )) min"
