#!/bin/sh
# interop.sh PTN_DATA PTN_TRAIN PTN_PREDICT PTN_EVAL: python/ptn_torch against the programs
# (docs/interop.md). A tiny model trained here, loaded into PyTorch, predicts what ptn-predict
# predicts; a checkpoint saved from PyTorch (weights perturbed) predicts in ptn-predict what
# PyTorch predicts, scores in ptn-eval what PyTorch's predictions score, and gives ptn-train
# --encoder its encoder bit for bit; load_checkpoint names the tensors it skips.
# Needs python3-torch and python3-numpy (scripts/test.sh installs them).
set -eu
data=$1 train=$2 predict=$3 eval=$4
here=$(cd "$(dirname "$0")" && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

# Debian's packages are /usr/bin/python3's; a python3 earlier on PATH (pyenv, a venv) may lack them.
py=
for p in ${PTN_PYTHON:-} /usr/bin/python3 python3; do
  if "$p" -c "import numpy, torch" 2>/dev/null; then py=$p; break; fi
done
[ -n "$py" ] || { echo "no python3 with numpy and torch (python3-numpy, python3-torch)"; exit 1; }
export PYTHONPATH="$here/../../python" PYTHONDONTWRITEBYTECODE=1  # no __pycache__ in the source tree
now() { date +%s.%N; }
t0=$(now)
lap() { awk -v a="$t0" -v b="$(now)" -v what="$1" 'BEGIN { printf "%-44s %6.2f s\n", what, b - a }'; }

"$data" synth --categories chair --count 4 --views 4 --azimuth-step 90 --test-share 0.5 --out "$dir/d" >/dev/null 2>&1 ||
  { echo "ptn-data failed"; exit 1; }
"$train" --data "$dir/d" --f-dim 4 --batch 2 --steps 4 --log-every 1 --out "$dir/run" >"$dir/out" 2>&1 ||
  { echo "ptn-train failed: $(cat "$dir/out")"; exit 1; }
ckpt=$dir/run/step-00000004.safetensors
"$predict" --checkpoint "$ckpt" --data "$dir/d" --object 1 --view 2 --out "$dir/p0" >"$dir/out" 2>&1 ||
  { echo "ptn-predict failed: $(cat "$dir/out")"; exit 1; }
lap "dataset, 4 training steps, ptn-predict:"

# The tolerance, for probabilities in [0, 1]: both sides compute in float32 from the same
# float32 weights and inputs, only in another order (our GEMM tiles against PyTorch's
# kernels), so they differ by rounding: the longest sums (fc1, 256 f_dim = 1024 terms) lose
# a few units of 6e-8 relative, and the sigmoid's slope (<= 1/4) shrinks logit errors. That
# came to 2.4e-7 here and 1.5e-6 for the small config (f_dim 16) after 2000 steps
# (docs/interop.md); 1e-5 leaves room for other kernels, devices and BLAS builds, while a real
# mismatch (a transposed weight, swapped axes, a lost bias) moves probabilities by 1e-3 or
# more: the swapped-axes check below shows that the comparison would see it.
"$py" - "$dir" 1e-5 <<'EOF'
import io, logging, sys, time
import numpy as np
import torch
torch.set_num_threads(1)
import ptn_torch
from ptn_torch import safetensors

d, tol = sys.argv[1], float(sys.argv[2])
ckpt = f"{d}/run/step-00000004.safetensors"

def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)

def ptnd(path):
    """The images [n, K, H, W, C] and volumes [n, N, N, N] of a .ptnd file (docs/dataset.md)."""
    b = open(path, "rb").read()
    assert b[:8] == b"PTND\r\n\x1a\n", path
    count, index_offset = np.frombuffer(b, "<u8", 2, 16)
    W, H, C, Wm, Hm, N, K = np.frombuffer(b, "<u4", 7, 40).astype(int)
    pad8 = lambda n: (n + 7) & ~7
    images, volumes = [], []
    for e in range(int(count)):
        at = int(index_offset) + 32 * e  # index entry: offset, size, category, crc, id and source lengths
        off, (l1, l2) = int(np.frombuffer(b, "<u8", 1, at)[0]), np.frombuffer(b, "<u4", 2, at + 24).tolist()
        i = off + 16 + pad8(l1 + l2)
        v = i + pad8(K * H * W * C) + pad8(K * Hm * Wm)
        images.append(np.frombuffer(b, np.uint8, K * H * W * C, i).reshape(K, H, W, C))
        bits = np.unpackbits(np.frombuffer(b, np.uint8, (N**3 + 7) // 8, v), bitorder="little")
        volumes.append(bits[:N**3].reshape(N, N, N))
    return np.stack(images), np.stack(volumes)

images, volumes = ptnd(f"{d}/d/test.ptnd")
x = ptn_torch.images_from_rgb(images[1, 2])  # ptn-predict --object 1 --view 2

# (a) ptn-train's checkpoint in PyTorch against ptn-predict, on the same input.
log = io.StringIO()
logging.basicConfig(stream=log, level=logging.INFO, format="%(name)s: %(message)s")
t = time.perf_counter()
model = ptn_torch.load_checkpoint(ckpt)
load_s = time.perf_counter() - t
with torch.no_grad():
    ours, theirs = np.load(f"{d}/p0.npy"), model(x)[0].numpy()
    exact = model.double()(x.double())[0].numpy()  # float64, for scale only
    model.float()
if ours.shape != (32, 32, 32) or theirs.shape != (32, 32, 32):
    fail(f"shapes: ptn-predict {ours.shape}, PyTorch {theirs.shape}")
diff = float(np.abs(ours - theirs).max())
print(f"(a) trained model: max |ptn-predict - PyTorch| = {diff:.3g} (tolerance {tol:g}; "
      f"against float64: ptn-predict {np.abs(ours - exact).max():.3g}, PyTorch {np.abs(theirs - exact).max():.3g}); "
      f"probabilities {ours.min():.4f}..{ours.max():.4f}")
if not diff <= tol:
    fail("PyTorch's forward pass differs from ptn-predict's")

# (c) What load_checkpoint skipped: exactly Adam's moments and the run's state, named.
names = list(model.state_dict())
expected = sorted([f"adam.{m}.{n}" for m in "mv" for n in names] + ["train.rng", "train.step"])
if list(model.skipped_tensors) != expected:
    fail(f"load_checkpoint skipped {len(model.skipped_tensors)} tensors; not named: "
         f"{sorted(set(expected) - set(model.skipped_tensors))}, unexpected: {sorted(set(model.skipped_tensors) - set(expected))}")
if "skipped 42 tensors that are not model parameters: adam.m.decoder.deconv1.bias, " not in log.getvalue() \
        or not log.getvalue().rstrip().endswith("train.rng, train.step"):
    fail(f"load_checkpoint did not log the skipped tensors: {log.getvalue()!r}")
print(f"(c) load_checkpoint ({load_s:.2f} s) skipped and logged {len(expected)} tensors: "
      f"{expected[0]} .. {expected[-1]}")

# The writer lays a file out as ours does: ptn-train's checkpoint, read and written again,
# is the same bytes.
tensors, metadata = safetensors.read(ckpt)
if safetensors.dumps(tensors, metadata) != open(ckpt, "rb").read():
    fail("ptn-train's checkpoint read and written again is not the same bytes")

# (b) Perturbed weights, saved from PyTorch, and the last bias set so that a fifth of the
# test inputs' voxels are occupied (> 0.5): a volume for ptn-eval's IoU to score.
gen = torch.Generator().manual_seed(7)
inputs = ptn_torch.images_from_rgb(images.reshape(-1, 64, 64, 3))
with torch.no_grad():
    for p in model.parameters():
        p.add_(0.3 * (p.std() if p.numel() > 1 else p.abs().mean() + 0.1) * torch.randn(p.shape, generator=gen))
    logits = torch.logit(model(inputs).double()).flatten()
    model.decoder.deconv3.bias.sub_(float(logits.kthvalue(int(0.8 * logits.numel())).values))
    tuned = model(x)[0].numpy()
    predictions = model(inputs).numpy()
if not np.abs(tuned - theirs).max() > 1000 * tol:
    fail("the perturbed model predicts what the trained one does")
ptn_torch.save_checkpoint(model, f"{d}/tuned.safetensors")
np.save(f"{d}/tuned_torch.npy", tuned)
back = ptn_torch.load_checkpoint(f"{d}/tuned.safetensors")
if back.skipped_tensors or back.checkpoint_metadata != {"ptn.format": "ptn-checkpoint 1", "ptn.f_dim": "4"}:
    fail(f"save_checkpoint wrote more: {back.skipped_tensors}, {back.checkpoint_metadata}")
if not all(torch.equal(a, b) for a, b in zip(back.state_dict().values(), model.state_dict().values())):
    fail("save_checkpoint then load_checkpoint changed a weight")
# ptn-eval's mean IoU of the perturbed model, from PyTorch's predictions: inputs in (object,
# view) order, IoU at > 0.5, 1 where both are empty. A voxel within the tolerance of 0.5 may
# fall either way in ptn-eval: counted occupied where the truth is, empty elsewhere, it gives
# the highest IoU, and the other way round the lowest; ptn-eval's must lie between.
def mean_iou(pred, truth):
    union = (pred | truth).sum(axis=(1, 2, 3))
    return float(np.where(union > 0, (pred & truth).sum(axis=(1, 2, 3)) / np.maximum(union, 1), 1.0).mean())
truth = np.repeat(volumes, images.shape[1], axis=0) > 0
near = np.abs(predictions - 0.5) <= tol
pred = predictions > 0.5
bounds = mean_iou((pred & ~near) | (near & ~truth), truth), mean_iou((pred & ~near) | (near & truth), truth)
with open(f"{d}/torch_iou.txt", "w") as f:
    f.write(f"{mean_iou(pred, truth):.17g} {bounds[0]:.17g} {bounds[1]:.17g} {int(near.sum())} {pred.mean():.4f}\n")

# A ptn-pretrain checkpoint (names and metadata as ptn-pretrain writes them: an encoder with
# a viewpoint head, a rotator, no decoder) is refused with a message, or gives its encoder.
pre = {k: v.numpy() for k, v in model.encoder.state_dict(prefix="encoder.").items()}
pre.update({"encoder.viewpoint.weight": np.zeros((32, 64), np.float32), "encoder.viewpoint.bias": np.zeros(32, np.float32),
            "rotator.weight": np.zeros((32, 32, 3), np.float32), "pretrain.step": np.array([2], np.uint64)})
safetensors.write(f"{d}/pre.safetensors", pre, {"ptn.format": "ptn-checkpoint 1", "ptn.f_dim": "4",
                                                  "ptn.pretrain_options": "{}"})
try:
    ptn_torch.load_checkpoint(f"{d}/pre.safetensors")
    fail("load_checkpoint took a pre-training checkpoint as a whole model")
except ptn_torch.CheckpointError as e:
    if "no decoder (a ptn-pretrain checkpoint)" not in str(e) or "encoder_only=True" not in str(e):
        fail(f"unclear error for a pre-training checkpoint: {e}")
enc = ptn_torch.load_checkpoint(f"{d}/pre.safetensors", encoder_only=True)
if not all(torch.equal(v, model.state_dict()[k]) for k, v in enc.state_dict().items() if k.startswith("encoder.")) \
        or len(enc.untrained_parameters) != 8 \
        or enc.skipped_tensors != ("encoder.viewpoint.bias", "encoder.viewpoint.weight", "pretrain.step", "rotator.weight"):
    fail(f"encoder_only: untrained {enc.untrained_parameters}, skipped {enc.skipped_tensors}")

# Files that are not model checkpoints are errors that say why.
open(f"{d}/short.safetensors", "wb").write(open(ckpt, "rb").read()[:1000])
for path, words in [(f"{d}/short.safetensors", "runs past the end of the 1000-byte file (truncated?)"),
                    (f"{d}/d/test.ptnd", "not a safetensors file?")]:
    try:
        ptn_torch.load_checkpoint(path)
        fail(f"loaded {path}")
    except ptn_torch.CheckpointError as e:
        if words not in str(e):
            fail(f"unexpected error for {path}: {e}")
try:  # and a file that is no dataset, to read_ptnd
    ptn_torch.read_ptnd(f"{d}/short.safetensors")
    fail("read_ptnd took a checkpoint")
except ValueError as e:
    if "not a PTN dataset file" not in str(e):
        fail(f"unexpected error from read_ptnd: {e}")
safetensors.write(f"{d}/nometa.safetensors", dict(tensors))
try:
    ptn_torch.load_checkpoint(f"{d}/nometa.safetensors")
    fail("loaded a checkpoint without metadata")
except ptn_torch.CheckpointError as e:
    if "not a PTN model checkpoint (no 'ptn.format' metadata)" not in str(e):
        fail(f"unexpected error without metadata: {e}")
with torch.no_grad():
    model.decoder.fc.weight[3, 1] = float("nan")
try:
    ptn_torch.save_checkpoint(model, f"{d}/nan.safetensors")
    fail("saved a NaN weight")
except ptn_torch.CheckpointError as e:
    if "'decoder.fc.weight' holds nan at index 97" not in str(e):
        fail(f"unexpected error for a NaN weight: {e}")
EOF
lap "PyTorch: (a), (c), save_checkpoint, errors:"

# (b) The checkpoint written by save_checkpoint in ptn-predict, ptn-eval and ptn-train --encoder.
"$predict" --checkpoint "$dir/tuned.safetensors" --data "$dir/d" --object 1 --view 2 --out "$dir/p1" >"$dir/out" 2>&1 ||
  { echo "ptn-predict refused save_checkpoint's file: $(cat "$dir/out")"; exit 1; }
"$eval" --checkpoint "$dir/tuned.safetensors" --data "$dir/d" --out "$dir/eval" >"$dir/out" 2>&1 ||
  { echo "ptn-eval refused save_checkpoint's file: $(cat "$dir/out")"; exit 1; }
"$train" --data "$dir/d" --f-dim 4 --batch 2 --steps 1 --encoder "$dir/tuned.safetensors" --freeze-encoder \
  --out "$dir/enc" >"$dir/out" 2>&1 || { echo "ptn-train --encoder refused save_checkpoint's file: $(cat "$dir/out")"; exit 1; }
grep -q "encoder from .*tuned.safetensors: encoder.conv1.weight, .*, encoder.identity.bias$" "$dir/out" ||
  { echo "ptn-train --encoder did not name the tensors it took: $(cat "$dir/out")"; exit 1; }
lap "ptn-predict, ptn-eval, ptn-train --encoder:"

"$py" - "$dir" 1e-5 <<'EOF'
import json, sys
import numpy as np
import torch
torch.set_num_threads(1)
from ptn_torch import safetensors

d, tol = sys.argv[1], float(sys.argv[2])

def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)

ours, theirs = np.load(f"{d}/p1.npy"), np.load(f"{d}/tuned_torch.npy")
diff = float(np.abs(ours - theirs).max())
print(f"(b) save_checkpoint's model: max |ptn-predict - PyTorch| = {diff:.3g} (tolerance {tol:g}); "
      f"probabilities {ours.min():.4f}..{ours.max():.4f}, {(ours > 0.5).mean():.1%} occupied")
if not diff <= tol:
    fail("ptn-predict on save_checkpoint's file differs from PyTorch's forward pass")
# The comparison can see a layout error: the same volume with two axes swapped is far off.
swapped = float(np.abs(ours - theirs.transpose(0, 2, 1)).max())
if not swapped > 100 * tol:
    fail(f"the volume with H and W swapped is within {swapped:.3g}: the comparison would miss a layout error")

torch_iou, lowest, highest, near, occupied = map(float, open(f"{d}/torch_iou.txt").read().split())
report = json.load(open(f"{d}/eval/eval.json"))
model = report["methods"]["model"]
if report["f_dim"] != 4 or model["instances"] != 8:
    fail(f"ptn-eval: f_dim {report['f_dim']}, {model['instances']} inputs")
print(f"(b) ptn-eval mean IoU {model['mean_iou']:.6f}, from PyTorch's predictions {torch_iou:.6f} "
      f"({lowest:.6f}..{highest:.6f} with {near:.0f} voxels within the tolerance of 0.5; {occupied:.1%} occupied)")
if not lowest - 1e-9 <= model["mean_iou"] <= highest + 1e-9:
    fail("ptn-eval's IoU of save_checkpoint's model is not PyTorch's")

# ptn-train --encoder --freeze-encoder: after a step, the encoder is save_checkpoint's bit for
# bit, and the decoder is ptn-train's own initialisation, not the file's.
saved, _ = safetensors.read(f"{d}/tuned.safetensors")
trained, _ = safetensors.read(f"{d}/enc/step-00000001.safetensors")
encoder = [k for k in saved if k.startswith("encoder.")]
if len(encoder) != 12 or not all(np.array_equal(saved[k], trained[k]) for k in encoder):
    fail("ptn-train --encoder --freeze-encoder does not hold save_checkpoint's encoder")
if np.array_equal(saved["decoder.fc.weight"], trained["decoder.fc.weight"]):
    fail("ptn-train --encoder took the decoder too")
print(f"(b) ptn-train --encoder took the {len(encoder)} encoder tensors bit for bit")
EOF
lap "total:"
echo "PyTorch interop: all checks passed"
