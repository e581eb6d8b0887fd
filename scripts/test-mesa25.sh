#!/usr/bin/env bash
# The kernels on a second lavapipe, Mesa 25's (scripts/fetch-mesa25.sh), whose code
# generation differs from Debian 12's and picks other kernel variants
# (DeviceInfo::mesa_release): ptn-selfcheck against the CPU references, the GEMM exchanges'
# bit equality and the training step's tests, under the validation layer. Run after
# scripts/test.sh (it uses that build). Where the driver cannot be downloaded or loaded
# (no network, or the package moved on) it says so and skips; a failing test fails.
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
[ -x build/trainer/ptn-selfcheck ] || { echo "test-mesa25: no build/trainer/ptn-selfcheck: run scripts/test.sh first" >&2; exit 1; }
mesa=$(mktemp -d)
trap 'rm -rf "$mesa"' EXIT
if ! scripts/fetch-mesa25.sh "$mesa" || [ ! -e "$mesa/usr/lib/x86_64-linux-gnu/libvulkan_lvp.so" ]; then
  echo "test-mesa25: skipped, Mesa 25's lavapipe could not be downloaded"
  exit 0
fi
export VK_ICD_FILENAMES=$mesa/lvp.json LD_LIBRARY_PATH=$mesa/usr/lib/x86_64-linux-gnu
if ! build/trainer/ptn-selfcheck --list-devices 2>/dev/null | grep -q 'Mesa 25'; then
  echo "test-mesa25: skipped, Mesa 25's lavapipe does not load here"
  exit 0
fi
build/trainer/ptn-selfcheck --check --validation
build/tests/ptn_tests --gtest_brief=1 \
  --gtest_filter='Limits.MesaReleaseFromDriverInfo:ConvTranspose3dTest.BroadcastAndShuffleGiveTheSameBits:TrainStepTest.*'
echo "test-mesa25: passed on $(build/trainer/ptn-selfcheck --list-devices | grep -o 'Mesa 25[^ )]*' | head -1)"
