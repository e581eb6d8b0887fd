#!/usr/bin/env bash
# The GEMMs' B shared by subgroupBroadcast on lavapipe of Mesa 25 (by subgroupShuffle on
# Mesa 22.3, as before): lavapipe from Mesa 22.3.6 (Debian 12, installed) and from Mesa
# 25.0.7 (bookworm-backports, built against the same LLVM 15: downloaded and extracted
# into a temporary folder, not installed), before (BEFORE, a build of d266d84) and after
# (build/), interleaved, two rounds: the exchanges alone (BM_ShareB), the transposed
# convolutions' GEMMs, the paper-size step with PyTorch's beside it; then the frozen
# step's profile and the small configuration on Mesa 25.
# Usage: mesa25.sh BEFORE_BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/../../.."
before=$1
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0 PTN_BENCH_REPETITIONS=3
scripts/install-packages.sh python3-torch libopenblas0-pthread
mesa=$(mktemp -d)
trap 'rm -rf "$mesa"' EXIT
scripts/fetch-mesa25.sh "$mesa"
lib=$mesa/usr/lib/x86_64-linux-gnu
on() {  # on 22|25 COMMAND...: runs COMMAND on that Mesa's lavapipe
  local version=$1
  shift
  if [ "$version" = 25 ]; then VK_ICD_FILENAMES="$mesa/lvp.json" LD_LIBRARY_PATH="$lib" "$@"; else "$@"; fi
}
torch() {
  LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-pthread /usr/bin/python3 benchmarks/ptn_torch.py bench \
    --threads 2 --steps 3 "$@"
}
gemms='BM_conv_transpose3d/(forward|backward_data|backward_weight)/[012]'
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
for round in 1 2; do
  for version in 22 25; do
    echo "== round $round, mesa $version"
    on $version build/benchmarks/ptn-bench-step --f-dim 16 --steps 1 --encoder frozen --profile | grep -E 'device 0|Mesa'
    on $version build/benchmarks/ptn-bench-runtime --benchmark_filter='BM_ShareB' 2>&1 | grep -E '_median' |
      sed 's|/repeats:.*manual_time||'
    for which in before after; do
      bin=$before; [ $which = after ] && bin=build
      on $version "$bin/benchmarks/ptn-bench-kernels" --benchmark_filter="$gemms" 2>&1 | grep -E '_median' |
        sed "s|/repeats:3/manual_time|/$which|"
      on $version "$bin/benchmarks/ptn-bench-step" --steps 3 --encoder both | sed "s/^/$which: /" | grep 'step '
    done
  done
  torch
  torch --train-encoder
done
date -u
echo "== profile, frozen, 64 depth samples, mesa 25: after"
on 25 build/benchmarks/ptn-bench-step --steps 2 --encoder frozen --profile | grep -v '^   '
for which in before after; do
  echo "== the small configuration (f_dim 16), mesa 25: $which"
  bin=$before; [ $which = after ] && bin=build
  on 25 "$bin/benchmarks/ptn-bench-step" --f-dim 16 --steps 10 --encoder both | grep 'step '
done
date -u
