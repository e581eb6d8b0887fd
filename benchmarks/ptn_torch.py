#!/usr/bin/python3
"""PyTorch reference of the PTN training step, the same network, camera, losses and
Adam as nn/train_step.* (docs/training.md), for side-by-side timing on one CPU and for
trying training recipes quickly.

  ptn_torch.py bench [--f-dim 64] [--batch 6] [--train-encoder] [--steps 5]
  ptn_torch.py layers [--ours kernels.json] [--repeats 5]
  ptn_torch.py train --data DIR [--f-dim 16] [--lr 1e-3] [--steps 1000] ...

Debian's python3-torch runs its GEMMs on whatever libblas.so.3 the alternatives pick;
LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/blas selects the reference BLAS instead of
OpenBLAS (libopenblas0-pthread).
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F

# The network itself is python/ptn_torch's (docs/interop.md), the one definition of it.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python"))
from ptn_torch.dataset import read_ptnd  # noqa: E402
from ptn_torch.model import PtnModel  # noqa: E402

# The contained camera preset (docs/camera.md): rho = 3 sqrt(3), f = 2 sqrt(2).
R3 = math.sqrt(3.0)
CAMERA = dict(focal=2.0 * math.sqrt(2.0), distance=3.0 * R3, near=2.0 * R3, far=4.0 * R3)


def sampling_points(camera, views, depth, size):
    """Volume points p (in [-1,1]^3 where inside) of every frustum sample: [K, D', S, S, 3]."""
    f, rho = camera["focal"], camera["distance"]
    t = 1.0 / camera["far"] + np.arange(depth) * (1.0 / camera["near"] - 1.0 / camera["far"]) / (depth - 1)
    z = 1.0 / t
    xy = 2.0 * np.arange(size) / (size - 1) - 1.0
    out = []
    for azimuth, elevation in views:
        a, b = math.radians(azimuth), math.radians(elevation)
        e = np.array([math.cos(a) * math.cos(b), -math.sin(b), -math.sin(a) * math.cos(b)])
        g = np.array([-math.cos(a) * math.sin(b), -math.cos(b), math.sin(a) * math.sin(b)])
        r = np.array([math.sin(a), 0.0, math.cos(a)])
        zz, yy, xx = np.meshgrid(z, xy, xy, indexing="ij")  # [D', rows, columns]
        p = -rho * e + zz[..., None] * e + (yy * zz / f)[..., None] * g + (xx * zz / f)[..., None] * r
        out.append(p)
    return np.stack(out)


class Ptn(PtnModel):
    """ptn_torch.PtnModel (encode, decode, our state_dict names) with the initialisations
    of nn/ptn_model.cpp's recipes, drawn from torch's generator (another random stream)."""

    def init_tf(self, seed):
        """TF initialisation: truncated normal std 0.02 (within 2 std), zero biases."""
        gen = torch.Generator().manual_seed(seed)
        with torch.no_grad():
            for name, p in self.named_parameters():
                if name.endswith("bias"):
                    p.zero_()
                else:
                    w = torch.randn(p.shape, generator=gen)
                    while (bad := w.abs() > 2).any():
                        w[bad] = torch.randn(int(bad.sum()), generator=gen)
                    p.copy_(0.02 * w)

    def init_he(self, seed):
        """He: normal std sqrt(2 / fan_in), fan_in as nn/ptn_model.cpp counts it (for a
        transposed convolution, in_channels x taps / stride^3), zero biases."""
        gen = torch.Generator().manual_seed(seed)
        with torch.no_grad():
            for module in list(self.encoder.values()) + list(self.decoder.values()):
                w = module.weight
                if isinstance(module, torch.nn.ConvTranspose3d):
                    fan_in = w.shape[0] * w[0, 0].numel() / module.stride[0] ** 3
                else:
                    fan_in = w[0].numel()
                w.copy_(torch.randn(w.shape, generator=gen) * math.sqrt(2.0 / fan_in))
                module.bias.zero_()


def project(volume, grid):
    """Max over depth of trilinear samples: volume [B,1,N,N,N], grid [K,D',S,S,3] -> [B,K,S,S].
    The gradient of a pixel goes to its argmax sample only, so only those are sampled
    with autograd: the same values and gradients as differentiating every sample."""
    B = volume.shape[0]
    K, D, S = grid.shape[0], grid.shape[1], grid.shape[2]
    # grid_sample wants (x, y, z) = (w, h, d): our p is (d, h, w).
    g = grid.flip(-1).reshape(1, K * D, S, S, 3).expand(B, -1, -1, -1, -1)
    with torch.no_grad():
        samples = F.grid_sample(volume, g, mode="bilinear", padding_mode="zeros", align_corners=True)
        argmax = samples.view(B, K, D, S, S).argmax(dim=2)  # the first maximum, as the shader
    points = torch.gather(g.reshape(B, K, D, S, S, 3), 2, argmax[:, :, None, :, :, None].expand(-1, -1, -1, -1, -1, 3))
    return F.grid_sample(volume, points.reshape(B, K, S, S, 3), mode="bilinear", padding_mode="zeros",
                         align_corners=True).view(B, K, S, S)


class Step:
    """One training step: lambda_proj/(2BK) sum (P - S)^2 + lambda_vol/(2B) sum (V - V*)^2,
    Adam with L2 decay added to the gradient (the original's)."""

    def __init__(self, model, grid, lr, lambda_proj, lambda_vol, train_encoder, decay=1e-3, decoupled=False):
        self.model, self.grid = model, grid
        self.lambda_proj, self.lambda_vol, self.train_encoder = lambda_proj, lambda_vol, train_encoder
        params = list(model.decoder.parameters()) + (list(model.encoder.parameters()) if train_encoder else [])
        adam = torch.optim.AdamW if decoupled else torch.optim.Adam
        self.opt = adam(params, lr=lr, betas=(0.9, 0.999), eps=1e-8, weight_decay=decay)

    def __call__(self, images, silhouettes, volumes):
        with torch.set_grad_enabled(self.train_encoder):
            z = self.model.encode(images)
        v = self.model.decode(z)
        B, K = silhouettes.shape[0], silhouettes.shape[1]
        proj = vol = torch.zeros(())
        if self.lambda_proj:
            proj = self.lambda_proj / (2 * B * K) * ((project(v, self.grid) - silhouettes) ** 2).sum()
        if self.lambda_vol:
            vol = self.lambda_vol / (2 * B) * ((v - volumes) ** 2).sum()
        self.opt.zero_grad(set_to_none=True)
        (proj + vol).backward()
        self.opt.step()
        return float(proj), float(vol)


def loaded_blas():
    """The libblas.so.3 this process mapped (Linux), to show which BLAS was timed."""
    with open("/proc/self/maps") as maps:
        paths = {line.split()[-1] for line in maps if "libblas" in line or "libopenblas" in line}
    return sorted(paths)


def bench(args):
    torch.manual_seed(0)
    B, f = args.batch, args.f_dim
    model = Ptn(f)
    model.init_tf(1)
    views = [(15.0 * k, 30.0) for k in range(24)]
    grid = torch.tensor(sampling_points(CAMERA, views, args.depth, 32), dtype=torch.float32)
    step = Step(model, grid, 1e-4, 1.0, 0.0, args.train_encoder)
    images = torch.rand(B, 3, 64, 64) * 2 - 1
    silhouettes = (torch.rand(B, 24, 32, 32) > 0.7).float()
    volumes = torch.zeros(B, 1, 32, 32, 32)
    step(images, silhouettes, volumes)  # warm-up
    times = []
    for _ in range(args.steps):
        t = time.perf_counter()
        step(images, silhouettes, volumes)
        times.append(time.perf_counter() - t)
    med = float(np.median(times))
    print(json.dumps(dict(torch=torch.__version__, blas=loaded_blas(), threads=torch.get_num_threads(), f_dim=f, batch=B,
                          train_encoder=args.train_encoder, steps=args.steps, median_s=round(med, 4),
                          min_s=round(min(times), 4), objects_per_s=round(B / med, 2))))


# The layers of benchmarks/kernels/{conv2d,conv_transpose3d,linear}_bench.cpp, batch 6:
# (benchmark name, layer, kind, input shape, weight shape, stride, padding).
LAYERS = [
    ("BM_conv2d", "conv1", "conv2d", (6, 3, 64, 64), (64, 3, 5, 5), 2, 2),
    ("BM_conv2d", "conv2", "conv2d", (6, 64, 32, 32), (128, 64, 5, 5), 2, 2),
    ("BM_conv2d", "conv3", "conv2d", (6, 128, 16, 16), (256, 128, 5, 5), 2, 2),
    ("BM_conv_transpose3d", "deconv1", "deconv3d", (6, 512, 3, 3, 3), (512, 256, 4, 4, 4), 1, 0),
    ("BM_conv_transpose3d", "deconv2", "deconv3d", (6, 256, 6, 6, 6), (256, 96, 5, 5, 5), 2, 0),
    ("BM_conv_transpose3d", "deconv3", "deconv3d", (6, 96, 15, 15, 15), (96, 1, 6, 6, 6), 2, 1),
    ("BM_linear", "fc1", "linear", (6, 16384), (1024, 16384), 1, 0),
    ("BM_linear", "fc2", "linear", (6, 1024), (1024, 1024), 1, 0),
    ("BM_linear", "identity", "linear", (6, 1024), (512, 1024), 1, 0),
    ("BM_linear", "decoder_fc", "linear", (6, 512), (13824, 512), 1, 0),
]


def layer_ops(kind, xs, ws, stride, pad):
    """The three directions of one layer as ours computes them (forward with bias and
    ReLU; backward-data from dy; backward-weight with the bias gradient), as callables."""
    gen = torch.Generator().manual_seed(0)
    x, w = torch.rand(xs, generator=gen), torch.rand(ws, generator=gen) * 0.01
    out_c = ws[1] if kind == "deconv3d" else ws[0]
    b = torch.zeros(out_c)
    if kind == "linear":
        dy = torch.rand(xs[0], ws[0], generator=gen)
        return dict(forward=lambda: F.relu(F.linear(x, w, b)), backward_data=lambda: dy @ w,
                    backward_weight=lambda: (dy.t() @ x, dy.sum(0)))
    transposed = kind == "deconv3d"
    conv = F.conv_transpose3d if transposed else F.conv2d
    y = conv(x, w, b, stride, pad)
    dy = torch.rand(y.shape, generator=gen)
    n = len(xs) - 2
    args = ([out_c], [stride] * n, [pad] * n, [1] * n, transposed, [0] * n, 1)
    grad = torch.ops.aten.convolution_backward
    return dict(forward=lambda: F.relu(conv(x, w, b, stride, pad)),
                backward_data=lambda: grad(dy, x, w, *args, [True, False, False]),
                backward_weight=lambda: grad(dy, x, w, *args, [False, True, True]))


def ours_ms(path):
    """Median ms per (benchmark, direction, layer) from ptn-bench-kernels' JSON output."""
    out = {}
    with open(path) as f:
        for b in json.load(f)["benchmarks"]:
            if b.get("aggregate_name") != "median":
                continue
            name = b["run_name"].split("/")  # BM_conv2d/forward/1/repeats:5/manual_time
            out[(name[0], name[1], b.get("label", ""))] = b["real_time"] * {"ms": 1, "us": 1e-3, "ns": 1e-6}[b["time_unit"]]
    return out


def layers(args):
    """Each layer and direction timed alone (median of --repeats after one warm-up); with
    --ours, a table against ptn-bench-kernels' medians of the same layers."""
    ours = ours_ms(args.ours) if args.ours else {}
    if ours:
        print("| layer | direction | ours ms | PyTorch ms | ours / PyTorch |\n|---|---|---:|---:|---:|")
    with torch.no_grad():
        for bench_name, layer, kind, xs, ws, stride, pad in LAYERS:
            for direction, op in layer_ops(kind, xs, ws, stride, pad).items():
                if (layer, direction) == ("conv1", "backward_data"):
                    continue  # the input image needs no gradient, and ours has no benchmark of it
                op()
                times = []
                for _ in range(args.repeats):
                    t = time.perf_counter()
                    op()
                    times.append(time.perf_counter() - t)
                ms = 1e3 * float(np.median(times))
                mine = ours.get((bench_name, direction, layer))
                if ours:
                    ratio = f"{mine / ms:.2f}" if mine else ""
                    print(f"| {layer} | {direction} | {mine:.2f} | {ms:.2f} | {ratio} |" if mine else
                          f"| {layer} | {direction} | | {ms:.2f} | |")
                else:
                    print(json.dumps(dict(layer=layer, direction=direction, torch_ms=round(ms, 3))))


def iou(pred, target):
    p, t = pred > 0.5, target > 0.5
    union = (p | t).sum(axis=(1, 2, 3))
    return np.where(union > 0, (p & t).sum(axis=(1, 2, 3)) / np.maximum(union, 1), 1.0)


def batch_of(data, objects, views, rng, view_ids):
    B = len(objects)
    v = rng.integers(0, data["images"].shape[1], B)
    images = torch.tensor(data["images"][objects, v], dtype=torch.float32).permute(0, 3, 1, 2) / 127.5 - 1
    silhouettes = torch.tensor(data["masks"][objects][:, view_ids], dtype=torch.float32) / 255
    volumes = torch.tensor(data["volumes"][objects], dtype=torch.float32)[:, None]
    return images, silhouettes, volumes


def evaluate(model, data, count, every_view=False):
    """Mean IoU over the first `count` objects (view 4, or every view), and how much the
    predictions vary between objects (mean over voxels of their standard deviation)."""
    n = min(count, data["images"].shape[0])
    scores, spread = [], []
    with torch.no_grad():
        for k in (range(data["images"].shape[1]) if every_view else [4]):
            x = torch.tensor(data["images"][:n, k], dtype=torch.float32).permute(0, 3, 1, 2) / 127.5 - 1
            v = model.decode(model.encode(x)).numpy()[:, 0]
            scores.append(iou(v, data["volumes"][:n]))
            spread.append(v.std(axis=0).mean())
    return float(np.mean(scores)), float(np.mean(spread))


def train(args):
    torch.manual_seed(args.seed)
    train_set, test_set = read_ptnd(args.data + "/train.ptnd"), read_ptnd(args.data + "/test.ptnd")
    view_ids = list(range(train_set["images"].shape[1]))
    grid = torch.tensor(sampling_points(train_set["camera"], train_set["views"][view_ids], args.depth,
                                        train_set["masks"].shape[-1]), dtype=torch.float32)
    model = Ptn(args.f_dim)
    model.init_tf(args.seed) if args.init == "tf" else model.init_he(args.seed)
    with torch.no_grad():
        model.decoder.deconv3.bias.fill_(args.out_bias)
    lp, lv = dict(proj=(1, 0), comb=(1, 1), vol=(0, 1))[args.loss]
    step = Step(model, grid, args.lr, lp, lv, True, args.decay, args.decoupled)
    mean_shape = train_set["volumes"].mean(axis=0)
    print(f"mean shape test IoU {float(np.mean(iou(np.broadcast_to(mean_shape, test_set['volumes'].shape), test_set['volumes']))):.3f}")
    rng = np.random.default_rng(args.seed)
    n = train_set["images"].shape[0]
    order, at, start = rng.permutation(n), 0, time.perf_counter()
    for s in range(1, args.steps + 1):
        if at + args.batch > n:
            order, at = rng.permutation(n), 0
        objects = np.sort(order[at:at + args.batch])
        at += args.batch
        proj, vol = step(*batch_of(train_set, objects, None, rng, view_ids))
        if s % args.eval_every == 0 or s == args.steps:
            score, spread = evaluate(model, test_set, 80)
            print(f"step {s} proj {proj:.3f} vol {vol:.3f} test IoU {score:.3f} spread {spread:.4f} "
                  f"({time.perf_counter() - start:.0f} s)", flush=True)
        if args.minutes and time.perf_counter() - start > 60 * args.minutes:
            break
    print("final test IoU over all views %.3f (spread %.4f)" % evaluate(model, test_set, 80, True))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    b = sub.add_parser("bench", help="time the training step on random data")
    b.add_argument("--f-dim", type=int, default=64)
    b.add_argument("--batch", type=int, default=6)
    b.add_argument("--steps", type=int, default=5)
    b.add_argument("--train-encoder", action="store_true")
    lay = sub.add_parser("layers", help="time each conv and linear layer per direction")
    lay.add_argument("--ours", help="ptn-bench-kernels --benchmark_out JSON to compare with")
    lay.add_argument("--repeats", type=int, default=5)
    lay.add_argument("--threads", type=int, default=2)
    t = sub.add_parser("train", help="train on a .ptnd dataset directory, report test IoU")
    t.add_argument("--data", required=True)
    t.add_argument("--f-dim", type=int, default=16)
    t.add_argument("--batch", type=int, default=6)
    t.add_argument("--steps", type=int, default=1000)
    t.add_argument("--minutes", type=float, default=0)
    t.add_argument("--lr", type=float, default=1e-3)
    t.add_argument("--loss", choices=["proj", "comb", "vol"], default="proj")
    t.add_argument("--init", choices=["tf", "he"], default="tf")
    t.add_argument("--out-bias", type=float, default=0.0, help="initial bias of the last layer (a logit)")
    t.add_argument("--decay", type=float, default=1e-3)
    t.add_argument("--decoupled", action="store_true", help="AdamW decay instead of L2 in the gradient")
    t.add_argument("--eval-every", type=int, default=100)
    t.add_argument("--seed", type=int, default=1)
    for p in (b, t):
        p.add_argument("--depth-samples", dest="depth", type=int, default=64, help="depth samples per ray")
        p.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    dict(bench=bench, layers=layers, train=train)[args.command](args)


if __name__ == "__main__":
    sys.exit(main())
