#!/usr/bin/env bash
# The README's demo from a fresh demo directory, after this round (new bits: bias_grad
# adds its terms in a new order).
set -euo pipefail
cd "$(dirname "$0")/../../.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
rm -rf /tmp/demo
time PTN_DEMO_DIR=/tmp/demo scripts/demo.sh
date -u
