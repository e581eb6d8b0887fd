#!/usr/bin/env bash
# The same build on lavapipe from Mesa 22.3.6 (Debian 12, installed) and from Mesa 25.0.7
# (bookworm-backports, built against the same LLVM 15: downloaded and extracted into a
# temporary folder, not installed), interleaved, two rounds: lavapipe's FMA rate, the
# element-wise stream, five kernels and the paper-size frozen step.
set -euo pipefail
cd "$(dirname "$0")/../../.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0 PTN_BENCH_REPETITIONS=3
mesa=$(mktemp -d)
pool=http://deb.debian.org/debian/pool/main
for deb in m/mesa/mesa-vulkan-drivers_25.0.7-2~bpo12+1_amd64.deb libd/libdrm/libdrm2_2.4.123-1~bpo12+1_amd64.deb \
  libd/libdrm/libdrm-amdgpu1_2.4.123-1~bpo12+1_amd64.deb; do
  curl -sf -o "$mesa/p.deb" "$pool/$deb" && dpkg-deb -x "$mesa/p.deb" "$mesa"
done
lib=$mesa/usr/lib/x86_64-linux-gnu
echo "{\"ICD\": {\"api_version\": \"1.4.305\", \"library_path\": \"$lib/libvulkan_lvp.so\"}, \"file_format_version\": \"1.0.0\"}" \
  > "$mesa/lvp.json"
grep -m1 'cpu family' /proc/cpuinfo; grep -m1 '^model' /proc/cpuinfo; date -u
for round in 1 2; do
  for version in 22 25; do
    env=(); [ $version = 25 ] && env=(env VK_ICD_FILENAMES="$mesa/lvp.json" LD_LIBRARY_PATH="$lib")
    echo "== round $round, mesa $version"
    "${env[@]}" build/benchmarks/ptn-bench-runtime --benchmark_filter='BM_Stream/(5|6|7)|BM_CopyBandwidth/16777216|BM_FmaTile/16' 2>&1 |
      grep -E '_median' | sed 's|/repeats:.*manual_time||'
    "${env[@]}" build/benchmarks/ptn-bench-kernels \
      --benchmark_filter='BM_(adam/0|activation_forward/1|activation_backward/1|axpy|conv_transpose3d/forward/1)' 2>&1 |
      grep -E '_median' | sed 's|/repeats:3/manual_time||'
    "${env[@]}" build/benchmarks/ptn-bench-step --steps 2 --encoder frozen | grep -E 'step |device 0|Mesa'
  done
done
date -u
rm -rf "$mesa"
