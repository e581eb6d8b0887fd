#!/usr/bin/env bash
# 20 PTN-Comb steps of the small configuration at lavapipe's 256- and 512-bit vectors:
# the checkpoints compared byte for byte and tensor by tensor, the logged losses side by side;
# each width compiles its shaders into an empty cache of its own (the tenth round's width.sh
# ran through the shared one, which keeps one width's code for the other).
set -euo pipefail
cd "$(dirname "$0")/../../.."
source benchmarks/round-lib.sh
round_header
work=$round_tmp
build/trainer/ptn-data synth --categories chair --count 40 --val-share 0.1 --seed 1 --out "$work/data" >/dev/null
for bits in 256 512; do
  mkdir "$work/cache$bits"
  MESA_SHADER_CACHE_DIR="$work/cache$bits" LP_NATIVE_VECTOR_WIDTH=$bits build/trainer/ptn-train --data "$work/data" \
    --config small --loss comb --steps 20 --eval-every 10 --eval-objects 4 --out "$work/run$bits" | head -n 1
done
cmp "$work/run256/step-00000020.safetensors" "$work/run512/step-00000020.safetensors" && echo "checkpoints: byte-identical"
date -u
build/tests/checkpoint/ptn_compare_checkpoints "$work/run256/step-00000020.safetensors" "$work/run512/step-00000020.safetensors"
paste -d'\n' "$work/run256/log.jsonl" "$work/run512/log.jsonl"
