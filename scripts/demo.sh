#!/usr/bin/env bash
# Sets everything up, then runs the main job: for now the runtime self-check,
# which prints the chosen Vulkan device and runs a small command graph on it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
exec build/trainer/ptn-selfcheck "$@"
