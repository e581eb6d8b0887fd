#!/usr/bin/env bash
# The kernels on two more lavapipes of Mesa 25 (scripts/fetch-mesa25.sh): bookworm-backports'
# build against LLVM 15 and Debian 13's against LLVM 19, whose code generation differs
# from Debian 12's Mesa 22.3 and picks other kernel variants (DeviceInfo::mesa_release):
# ptn-selfcheck against the CPU references, the GEMM exchanges' bit equality, the
# projection's and the training step's tests, under the validation layer. Run after
# scripts/test.sh (it uses that build). Where a driver cannot be downloaded or loaded (no
# network, or its suite moved on) it says so and skips that driver; a failing test fails.
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
[ -x build/trainer/ptn-selfcheck ] || { echo "test-mesa25: no build/trainer/ptn-selfcheck: run scripts/test.sh first" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for suite in backports debian13; do
  dir=$work/$suite
  flags=()
  [ $suite = debian13 ] && flags=(--debian13)
  if ! scripts/fetch-mesa25.sh "${flags[@]}" "$dir"; then
    echo "test-mesa25: $suite skipped, its Mesa 25 could not be downloaded"
    continue
  fi
  driver=$("$dir/run" build/trainer/ptn-selfcheck --list-devices 2>/dev/null | grep -o 'Mesa 25[^)]*)' | head -1 || true)
  if [ -z "$driver" ]; then
    echo "test-mesa25: $suite skipped, its Mesa 25 does not load here"
    continue
  fi
  "$dir/run" build/trainer/ptn-selfcheck --check --validation
  "$dir/run" build/tests/ptn_tests --gtest_brief=1 \
    --gtest_filter='Limits.MesaReleaseFromDriverInfo:ConvTranspose3dTest.BroadcastAndShuffleGiveTheSameBits:PerspectiveProjection*:TrainStepTest.*'
  echo "test-mesa25: passed on $driver"
done
