#!/usr/bin/env python3
"""tables.py SIZE_DIR: the paper's Tables 1-3 (and the chair-N / chair-S table of its
supplementary material) in markdown, from the eval.json files the experiment scripts wrote
under SIZE_DIR (experiments/small), with the paper's ShapeNet numbers beside ours. Parts
whose experiment has not run are named as missing. Standard library only."""
import json
import os
import sys

# The paper's test IoU (Yan et al. 2016, on ShapeNet renders; docs/paper.md).
PAPER_CHAIR = {"all": {"proj": 0.5027, "comb": 0.5067, "vol": 0.4983, "nn": 0.3557},
               "narrow": {"proj": 0.4583, "comb": 0.4429, "vol": 0.4380, "nn": 0.3073},
               "sparse": {"proj": 0.4869, "comb": 0.4682, "vol": 0.4646, "nn": 0.3084}}
PAPER_MULTICLASS_PROJ_MEAN = 0.57
PAPER_UNSEEN_MULTICLASS_PROJ = {"bed": 0.19, "bookshelf": 0.34, "cabinet": 0.65, "wardrobe": 0.65,
                                "motorbike": 0.32, "train": 0.37}
METHODS = [("proj", "PTN-Proj"), ("comb", "PTN-Comb"), ("vol", "CNN-Vol"), ("nn", "NN (pixels)"),
           ("nn_identity", "NN (identity code)"), ("mean_shape", "mean shape")]


def load(root, *parts):
    path = os.path.join(root, *parts, "eval.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def num(x):
    return "" if x is None else f"{x:.3f}"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def mean(e, method, category=None):
    if e is None or method not in e["methods"]:
        return None
    m = e["methods"][method]
    if category is None:
        return m["mean_iou"]
    c = m["per_category"].get(category)
    return None if c is None or c["instances"] == 0 else c["mean_iou"]


def source(e):
    views = e["inputs"] // max(e["objects"], 1)
    return f"{e['split']} split of `{e['dataset']}`: {e['objects']} objects x {views} views = {e['inputs']} inputs"


def sources(test, train, note=""):
    """The lines under a table naming what its test and training columns were measured on."""
    return ["", f"Test: {source(test)}{note}."] + ([f"Training: {source(train)}."] if train is not None else [])


def chair_table(root):
    out = ["### Table 1: single class (chair), training and test IoU", ""]
    test, train = load(root, "chair-all", "test"), load(root, "chair-all", "train")
    if test is None:
        return out + ["Not run yet (`scripts/experiments/chair.sh small all`)."]
    rows = [[name, num(mean(train, key)), num(mean(test, key)), num(PAPER_CHAIR["all"].get(key))]
            for key, name in METHODS]
    out.append(table(["method", "training IoU (ours)", "test IoU (ours)", "test IoU (paper)"], rows))
    return out + sources(test, train)


def views_table(root):
    out = ["### Supplementary Table 1: chair with partial views (chair-N, chair-S), test IoU", ""]
    runs = {v: load(root, f"chair-{v}", "test") for v in ("all", "narrow", "sparse")}
    rows = []
    for key, name in METHODS:
        row = [name]
        for v in ("all", "narrow", "sparse"):
            row += [num(mean(runs[v], key)), num(PAPER_CHAIR[v].get(key))]
        rows.append(row)
    header = ["method", "full (ours)", "full (paper)", "chair-N (ours)", "chair-N (paper)", "chair-S (ours)",
              "chair-S (paper)"]
    out.append(table(header, rows))
    missing = [v for v, e in runs.items() if e is None]
    if missing:
        out += ["", "Not run yet: " + ", ".join(f"`scripts/experiments/chair.sh small {v}`" for v in missing) + "."]
    return out


def categories(e):
    return list(next(iter(e["methods"].values()))["per_category"].keys())


def multiclass_table(root):
    out = ["### Table 2: one model for 13 categories, test IoU per category", ""]
    test, train = load(root, "multiclass", "test"), load(root, "multiclass", "train")
    if test is None:
        return out + ["Not run yet (`scripts/experiments/multiclass.sh small`)."]
    keys = [k for k, _ in METHODS]
    rows = [[c] + [num(mean(test, k, c)) for k in keys] for c in categories(test)]
    rows.append(["**mean (test)**"] + [num(mean(test, k)) for k in keys])
    if train is not None:
        rows.append(["mean (training)"] + [num(mean(train, k)) for k in keys])
    rows.append(["mean (paper, test)", num(PAPER_MULTICLASS_PROJ_MEAN)] + [""] * (len(keys) - 1))
    out.append(table(["category"] + [n for _, n in METHODS], rows))
    return out + sources(test, train, "; the mean is over all inputs")


def unseen_table(root):
    out = ["### Table 3: out of category, test IoU per unseen category", ""]
    runs = {t: load(root, "unseen", t) for t in ("chair", "multiclass")}
    if all(e is None for e in runs.values()):
        return out + ["Not run yet (`scripts/experiments/unseen.sh small`)."]
    keys = ["proj", "comb", "vol", "nn"]
    header, cats = ["category"], None
    for t, e in runs.items():
        if e is not None:
            header += [f"{n} ({t} model)" for k, n in METHODS if k in keys]
            cats = cats or categories(e)
    header.append("PTN-Proj (paper, multi-class)")
    rows = []
    for c in cats + [None]:
        row = [c or "**mean**"]
        for e in runs.values():
            if e is not None:
                row += [num(mean(e, k, c)) for k in keys]
        row.append(num(PAPER_UNSEEN_MULTICLASS_PROJ.get(c)) if c else "")
        rows.append(row)
    out.append(table(header, rows))
    for t, e in runs.items():
        if e is not None:
            out.append(f"\n{t} models: {source(e)}; baselines from `{e['baselines_from']}`.")
    return out


def main():
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        sys.exit("usage: tables.py SIZE_DIR (e.g. experiments/small)")
    root = sys.argv[1]
    parts = [chair_table(root), views_table(root), multiclass_table(root), unseen_table(root)]
    print("\n\n".join("\n".join(p) for p in parts))


if __name__ == "__main__":
    main()
