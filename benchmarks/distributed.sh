#!/usr/bin/env bash
# distributed.sh [DATA] [OUT]: training speed on 1 and 2 MPI ranks of this machine
# (docs/distributed.md): the small configuration (f_dim 16, batch 6) and the paper's
# (f_dim 64, trained and frozen encoder), each a short ptn-train run without evaluation or
# checkpoints between its first and last step. Prints steps/s over the steps after the
# first (which compiles pipelines) and ptn-train's gradient exchange line.
#   DATA: a ptn-data dataset (default: 60 procedural chairs, made in OUT)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${2:-$(mktemp -d)}
data=${1:-$out/data}
bin=build/trainer
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 PTN_VALIDATION=0
[ -e "$data/train.ptnd" ] || "$bin/ptn-data" synth --categories chair --count 60 --out "$data" >/dev/null 2>&1
echo "$(date -u +%F) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), cpu family $(grep -m1 'cpu family' /proc/cpuinfo | cut -d: -f2 | xargs), model $(grep -m1 '^model' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores"
run() {  # run NAME RANKS STEPS ptn-train options...
  local name=$1 ranks=$2 steps=$3
  shift 3
  rm -rf "$out/$name"
  local launch=()
  [ "$ranks" -eq 1 ] || launch=(mpirun --oversubscribe -np "$ranks")
  "${launch[@]}" "$bin/ptn-train" --data "$data" --steps "$steps" --eval-every 0 --checkpoint-every 100000 \
    --log-every 1 --out "$out/$name" "$@" >"$out/$name.log" 2>&1
  /usr/bin/python3 - "$out/$name/log.jsonl" "$name" "$ranks" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
a, b = lines[0], lines[-1]
print(f"{sys.argv[2]:>24} ranks {sys.argv[3]}: {(b['step'] - a['step']) / (b['seconds'] - a['seconds']):.3f} steps/s "
      f"over steps {a['step']}-{b['step']}")
PY
  grep "gradient exchange" "$out/$name.log" | sed 's/^/                          /' || true
}
run small-1 1 41 --config small
run small-2 2 41 --config small
run paper-trained-1 1 6 --config paper
run paper-trained-2 2 6 --config paper
run paper-frozen-1 1 6 --config paper --freeze-encoder
run paper-frozen-2 2 6 --config paper --freeze-encoder
