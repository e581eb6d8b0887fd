#!/usr/bin/env bash
# The demo from an empty directory (scripts/demo.sh) on Debian 12's lavapipe, after this
# round's GEMM order: its final loss and test IoU against the seventeenth round's (the
# same bits expected: the FMAs add in the same order). Output: demo.txt.
set -euo pipefail
cd "$(dirname "$0")/../../.."
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
rm -rf /tmp/demo-order
PTN_DEMO_DIR=/tmp/demo-order /usr/bin/time -f "%e s" scripts/demo.sh
python3 -c "import json; print('test IoU', json.load(open('/tmp/demo-order/eval/eval.json'))['methods']['model']['mean_iou'])"
date -u
