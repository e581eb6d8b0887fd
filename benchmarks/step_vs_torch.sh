#!/usr/bin/env bash
# The paper-size training step here and in PyTorch, side by side on one machine
# (docs/benchmarks.md, "Training step"): ptn-bench-step on the default Vulkan device, then
# benchmarks/ptn_torch.py with OpenBLAS and with the reference BLAS. Needs python3-torch
# and libopenblas0-pthread (apt). Arguments go to both, e.g. --f-dim 16 --steps 3.
set -euo pipefail
cd "$(dirname "$0")/.."
bench=${PTN_BUILD:-build}/benchmarks/ptn-bench-step
threads=$(nproc)
echo "== ptn-bench-step ($bench)"
"$bench" "$@"
for blas in openblas reference; do
  lib=/usr/lib/x86_64-linux-gnu/openblas-pthread
  [ "$blas" = reference ] && lib=/usr/lib/x86_64-linux-gnu/blas
  [ -e "$lib/libblas.so.3" ] || { echo "== PyTorch, $blas BLAS: $lib/libblas.so.3 missing, skipped"; continue; }
  echo "== PyTorch, $blas BLAS ($lib), $threads threads"
  for encoder in "" --train-encoder; do
    LD_LIBRARY_PATH=$lib /usr/bin/python3 benchmarks/ptn_torch.py bench --threads "$threads" $encoder "$@"
  done
done
