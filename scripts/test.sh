#!/usr/bin/env bash
# Sets everything up, then runs every test with ctest (under the validation layer).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/install-packages.sh python3-torch python3-numpy
ctest --test-dir build -j"$(nproc)" --output-on-failure
