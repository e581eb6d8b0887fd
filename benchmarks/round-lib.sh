# Helpers for the benchmark rounds' scripts (benchmarks/results/*/*.sh), sourced after
# `cd` to the repository root:
#   $round_tmp               a scratch folder of the script's own, removed when it exits
#   round_header             the CPU family and model and the time, as every figure names them
#   round_drivers            fetches the two Mesa 25 lavapipes into a temporary folder
#   on DRIVER COMMAND...     runs COMMAND on lavapipe 22 (the host's, Debian 12's Mesa 22.3),
#                            25 (bookworm-backports, LLVM 15) or 25-llvm19 (Debian 13's)
#   torch ARGS...            PyTorch's paper-size step (benchmarks/ptn_torch.py bench), 2 threads
#   round_jit DRIVER FILTER [BUILD]
#                            benchmarks/jit_hot.sh on BUILD's (build/'s) ptn-bench-kernels on
#                            DRIVER: the samples per instruction kind and the innermost hot loop
#   round_medians            filters Google Benchmark output to the device and the medians
#   round_bin WHICH          the build folder of WHICH: $before for "before", build/ otherwise
#   demo_data DIR            scripts/demo.sh's dataset (400 procedural chairs) in DIR/data
#   demo_train DATA OUT [PREFIX...]
#                            the demo's training (scripts/demo.sh's ptn-train command, 2000
#                            steps) on DATA into OUT, started through PREFIX (a driver's run,
#                            env ...), its time last
#   demo_eval NAME DATA CHECKPOINT
#                            prints NAME and the checkpoint's mean IoU on DATA's test split
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0 PTN_BENCH_REPETITIONS=${PTN_BENCH_REPETITIONS:-3}
round_tmp=$(mktemp -d)
trap 'rm -rf "$round_tmp"' EXIT

round_header() {
  grep -m1 'cpu family' /proc/cpuinfo
  grep -m1 '^model' /proc/cpuinfo
  date -u
}

round_drivers() {
  round_mesa=$round_tmp/mesa
  scripts/fetch-mesa25.sh "$round_mesa/25"
  scripts/fetch-mesa25.sh --debian13 "$round_mesa/25-llvm19"
}

on() {
  local driver=$1
  shift
  if [ "$driver" = 22 ]; then "$@"; else "$round_mesa/$driver/run" "$@"; fi
}

torch() {
  scripts/install-packages.sh python3-torch libopenblas0-pthread
  LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread /usr/bin/python3 benchmarks/ptn_torch.py bench \
    --threads 2 --steps 3 "$@"
}

round_jit() {
  local driver=$1 filter=$2 bin=${3:-build}/benchmarks/ptn-bench-kernels dir
  [[ $bin = /* ]] || bin=$PWD/$bin
  dir=$(mktemp -d)
  if [ "$driver" != 22 ]; then  # jit_hot.sh starts BINARY itself: a script that runs it on DRIVER
    printf '#!/bin/sh\nexec %s %s "$@"\n' "$round_mesa/$driver/run" "$bin" >"$dir/bench"
    chmod +x "$dir/bench"
    bin=$dir/bench
  fi
  benchmarks/jit_hot.sh "$bin" "$filter" "$dir/out" >"$dir/summary"
  head -9 "$dir/summary"
  grep 'innermost hot loop' "$dir/summary"
  rm -rf "$dir"
}

round_medians() { grep -E '^device:|_median' | sed 's|/repeats:[0-9]*/manual_time||'; }

round_bin() { if [ "$1" = before ]; then echo "$before"; else echo build; fi; }

demo_data() {
  build/trainer/ptn-data synth --categories chair --count 400 --val-share 0.1 --seed 1 --out "$1/data" >/dev/null
}

demo_train() {
  local data=$1 out=$2
  shift 2
  /usr/bin/time -f "%e s" "$@" build/trainer/ptn-train --data "$data" --config small --loss proj \
    --steps 2000 --eval-every 100 --eval-objects 40 --out "$out"
}

demo_eval() {
  build/trainer/ptn-eval --checkpoint "$3" --data "$2" --split test --out "$3.eval" >/dev/null
  python3 -c "import json,sys; print(sys.argv[1], json.load(open(sys.argv[2]))['methods']['model']['mean_iou'])" \
    "$1" "$3.eval/eval.json"
}
