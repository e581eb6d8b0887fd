#!/usr/bin/python3
"""retrieval.py TRAIN_DIR TEST_DIR: how far retrieval can go on a dataset. For each test
object, the IoU of the training volume that overlaps it most (an oracle nearest neighbour:
no retrieval from images can beat it), beside the IoU of the mean training shape, per
category, as a markdown table. A dataset whose test objects all have a near copy among
the training objects favours the nearest-neighbour baselines (docs/results.md).
Needs NumPy; reads the splits with python/ptn_torch/dataset.py."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "python"))
from ptn_torch.dataset import read_ptnd  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: retrieval.py TRAIN_DIR TEST_DIR (dataset directories of ptn-data)")
    paths = [os.path.join(sys.argv[1], "train.ptnd"), os.path.join(sys.argv[2], "test.ptnd")]
    for p in paths:
        if not os.path.isfile(p):
            sys.exit(f"error: {p}: no such split")
    train, test = (read_ptnd(p) for p in paths)
    a = train["volumes"].reshape(len(train["volumes"]), -1).astype(np.float32)  # [n_train, N^3]
    b = test["volumes"].reshape(len(test["volumes"]), -1).astype(np.float32)
    inter = b @ a.T                                                            # [n_test, n_train]
    union = b.sum(1)[:, None] + a.sum(1)[None, :] - inter
    best = np.where(union > 0, inter / np.maximum(union, 1), 1.0).max(1)
    mean = a.mean(0) > 0.5                                                     # ptn-eval's mean shape
    mi = (b * mean).sum(1)
    mu = b.sum(1) + mean.sum() - mi
    mean_iou = np.where(mu > 0, mi / np.maximum(mu, 1), 1.0)
    names = test["category_names"]
    print(f"{len(b)} test objects of `{sys.argv[2]}` against the {len(a)} training objects of `{sys.argv[1]}`\n")
    print("| category | objects | best training volume's IoU (mean) | share above 0.7 | mean shape's IoU |")
    print("|---|---:|---:|---:|---:|")
    rows = [(names[c], test["categories"] == c) for c in range(len(names))] + [("**all**", slice(None))]
    for name, sel in rows:
        n = int(np.count_nonzero(test["categories"][sel] >= 0))
        if n:
            print(f"| {name} | {n} | {best[sel].mean():.3f} | {np.mean(best[sel] > 0.7):.2f} | {mean_iou[sel].mean():.3f} |")


if __name__ == "__main__":
    main()
