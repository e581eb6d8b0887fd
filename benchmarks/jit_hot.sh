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
# The innermost hot loop: of the loops (a backward jump's target to the jump), the one with
# the most samples, then the loop inside it that holds most of them, if any. Its vmulps are
# its FMAs (lavapipe splits each fma into vmulps and vaddps), its (%rsp) operands its
# spills and reloads; its calls leave the shader's code (Mesa 22.3's GEMM loop has none).
loops = []
for k, (a, text, _) in enumerate(ins):
    m = re.match(r'j\w+\s+0x([0-9a-f]+)', text)
    if m and int(m.group(1), 16) < a:
        body = ins[bisect.bisect_left(addrs, int(m.group(1), 16)):k + 1]
        loops.append((sum(i[2] for i in body), body))
if loops:
    samples, best = max(loops, key=lambda l: l[0])
    inner = [l for l in loops if len(l[1]) < len(best) and l[1][0][0] >= best[0][0]
             and l[1][-1][0] <= best[-1][0] and l[0] >= 0.7 * samples]
    if inner: samples, best = max(inner, key=lambda l: l[0])
    mul = sum(1 for i in best if i[1].startswith('vmulps'))
    stack = sum(1 for i in best if '(%rsp)' in i[1])
    calls = sum(1 for i in best if i[1].startswith('call'))
    print(f'innermost hot loop {hex(best[0][0])}..{hex(best[-1][0])}: {len(best)} instructions, '
          f'{samples} samples, {mul} vmulps, {stack} stack operands'
          + (f' ({stack / mul:.1f} a vmulps)' if mul else '') + f', {calls} calls')
with open(p + '.annotated', 'w') as f:
    for a, text, n in ins: f.write(f'{n:6d} {a:x} {text}\n')
print(f'annotated listing: {p}.annotated')
PY
