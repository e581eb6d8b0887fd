#!/usr/bin/env bash
# What lavapipe made of the hottest shader code of one benchmark: samples the running
# benchmark with perf, disassembles the hottest range of JIT code with gdb (llvmpipe's code
# has no symbols) and prints the samples per instruction kind, then that range with the
# samples beside each instruction.
# Usage: benchmarks/jit_hot.sh BINARY FILTER [OUT_PREFIX]   (needs perf and gdb; as root)
#   e.g. benchmarks/jit_hot.sh build/benchmarks/ptn-bench-kernels 'BM_conv_transpose3d/forward/1'
# VK_ICD_FILENAMES picks another lavapipe, as usual.
set -euo pipefail
bin=${1:?usage: benchmarks/jit_hot.sh BINARY FILTER [OUT_PREFIX]} filter=${2:?usage: benchmarks/jit_hot.sh BINARY FILTER [OUT_PREFIX]}
out=${3:-/tmp/jit_hot}
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp} PTN_VALIDATION=0
"$bin" --benchmark_min_time=20 --benchmark_filter="$filter" >"$out.bench" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
sleep 8  # past compilation and the untimed first replay
perf record -q -o "$out.data" -p $pid -- sleep 3 2>/dev/null
perf script -i "$out.data" -F ip 2>/dev/null | awk '{print $1}' | sort | uniq -c | sort -rn >"$out.ips"
# The hottest 48 KiB of user-space addresses outside any mapped file (the JIT code).
read -r lo hi < <(python3 - "$out.ips" <<'PY'
import collections, sys
count = collections.Counter()
ips = []
for line in open(sys.argv[1]):
    f = line.split()
    if len(f) == 2 and f[1].startswith('7f'):
        a, n = int(f[1], 16), int(f[0]); ips.append((a, n)); count[a >> 14] += n
w = max(count, key=lambda k: count[k - 1] + count[k] + count[k + 1])
near = [a for a, n in ips if abs((a >> 14) - w) <= 1 and n > 1]
print(hex(min(near)), hex(max(near)))
PY
)
gdb -p $pid -batch -ex "x/$(((hi - lo) / 3 + 40))i $lo" >"$out.asm" 2>/dev/null || true  # fails past the end
python3 - "$out" <<'PY'
import bisect, collections, re, sys
p = sys.argv[1]
ips = {int(f[1], 16): int(f[0]) for f in (l.split() for l in open(p + '.ips')) if len(f) == 2}
ins = []
for line in open(p + '.asm'):
    m = re.match(r'\s*(?:=>\s*)?0x([0-9a-f]+)(?: <[^>]*>)?:\s+(.*)', line)
    if m: ins.append([int(m.group(1), 16), m.group(2), 0])
addrs = [i[0] for i in ins]
for ip, n in ips.items():  # a sample lands on the instruction after the one that stalled
    k = bisect.bisect_right(addrs, ip) - 1
    if 0 <= k < len(ins) and ip - addrs[k] < 16: ins[max(k - 1, 0)][2] += n
inside = sum(i[2] for i in ins)
print(f'{inside} of {sum(ips.values())} samples in {hex(addrs[0])}..{hex(addrs[-1])}')
kinds = collections.Counter()
for _, text, n in ins: kinds[text.split()[0] + (' (memory)' if '(%' in text else '')] += n
for kind, n in kinds.most_common(20): print(f'{n:7d} {100 * n / max(inside, 1):5.1f}% {kind}')
with open(p + '.annotated', 'w') as f:
    for a, text, n in ins: f.write(f'{n:6d} {a:x} {text}\n')
print(f'annotated listing: {p}.annotated')
PY
