#!/usr/bin/env bash
# The demo (scripts/demo.sh, from empty demo directories) on lavapipe of Mesa 25.0.7 (as in
# mesa25.sh) and of Mesa 22.3.6, one after the other, then their final checkpoints
# compared tensor by tensor (ptn_compare_checkpoints: parameters and Adam's moments, 0 =
# equal bits; the files' metadata differ, since each names its own data directory).
# Output: demo25.txt, demo22.txt, and the comparison on stdout (demo-mesa.txt).
set -euo pipefail
cd "$(dirname "$0")/../../.."
here=benchmarks/results/2026-12-25b-family26
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
mesa=$(mktemp -d)
trap 'rm -rf "$mesa"' EXIT
scripts/fetch-mesa25.sh "$mesa"
lib=$mesa/usr/lib/x86_64-linux-gnu
rm -rf /tmp/demo25 /tmp/demo22
(export VK_ICD_FILENAMES="$mesa/lvp.json" LD_LIBRARY_PATH="$lib" PTN_DEMO_DIR=/tmp/demo25
  /usr/bin/time -f "%e s" scripts/demo.sh) >"$here/demo25.txt" 2>&1
PTN_DEMO_DIR=/tmp/demo22 /usr/bin/time -f "%e s" scripts/demo.sh >"$here/demo22.txt" 2>&1
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
a=/tmp/demo25/run/step-00002000.safetensors b=/tmp/demo22/run/step-00002000.safetensors
build/tests/checkpoint/ptn_compare_checkpoints "$a" "$b"
python3 -c "import json,sys; [print(p, json.load(open(p))['methods']['model']['mean_iou']) for p in sys.argv[1:]]" \
  /tmp/demo25/eval/eval.json /tmp/demo22/eval/eval.json
