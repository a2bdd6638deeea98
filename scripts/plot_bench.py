#!/usr/bin/python3
"""Plots an `isocast bench` run (its results.csv and scaling.csv) into OUT_DIR: acceleration
against n per model, samples split by pass and by pixel class, and the scaling study. Uses
Debian's python3-matplotlib; `isocast bench` calls it.

    scripts/plot_bench.py RESULTS.csv SCALING.csv OUT_DIR
"""
import argparse
import csv
import math
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt

CLASSES = ["traced", "inner", "outline", "layer_change"]  # culled pixels cost no samples
CLASS_COLOURS = {"traced": "tab:gray", "inner": "tab:green", "outline": "tab:red",
                 "layer_change": "gold"}


def read(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def mean(values):
    return sum(values) / len(values) if values else float("nan")


def grid(count):
    cols = min(3, count)
    return math.ceil(count / cols), cols


def by_model(rows):
    out = defaultdict(list)
    for r in rows:
        out[r["model"]].append(r)
    return out


def configs(rows):
    """(backend, size) pairs in run order."""
    seen = []
    for r in rows:
        key = (r["backend"], f'{r["width"]}x{r["height"]}')
        if key not in seen:
            seen.append(key)
    return seen


def of(rows, backend, size, method, n=None):
    return [r for r in rows if r["backend"] == backend and f'{r["width"]}x{r["height"]}' == size
            and r["method"] == method and (n is None or int(r["n"]) == n)]


def acceleration(rows, out):
    models = by_model(rows)
    nr, nc = grid(len(models))
    fig, axes = plt.subplots(nr, nc, figsize=(4.2 * nc, 3.3 * nr), squeeze=False)
    for ax, (model, mr) in zip(axes.flat, models.items()):
        for backend, size in configs(mr):
            ns = sorted({int(r["n"]) for r in of(mr, backend, size, "twopass")})
            t = [mean([float(r["accel_time"]) for r in of(mr, backend, size, "twopass", n)]) for n in ns]
            s = [mean([float(r["accel_reads"]) for r in of(mr, backend, size, "twopass", n)]) for n in ns]
            line, = ax.plot(ns, t, marker="o", label=f"time {backend} {size}")
            ax.plot(ns, s, linestyle="--", color=line.get_color(), label=f"voxel reads {backend} {size}")
            auto = of(mr, backend, size, "auto")
            if auto:
                ax.plot([mean([int(r["n"]) for r in auto])],
                        [mean([float(r["accel_time"]) for r in auto])], marker="*",
                        markersize=14, color=line.get_color(), linestyle="none")
        ax.set_title(f'{model} ({mr[0]["paper"]})', fontsize=9)
        ax.set_xlabel("n")
        ax.set_ylabel("acceleration (baseline / two-pass)")
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(models):]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=6)
    fig.suptitle("Acceleration against n (solid: time, dashed: voxel reads, star: auto)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "acceleration.png"), dpi=80)


def largest(rows):
    return max(configs(rows), key=lambda c: int(c[1].split("x")[0]) * int(c[1].split("x")[1]))


def samples_split(rows, out, by_class):
    models = by_model(rows)
    nr, nc = grid(len(models))
    fig, axes = plt.subplots(nr, nc, figsize=(4.2 * nc, 3.3 * nr), squeeze=False)
    for ax, (model, mr) in zip(axes.flat, models.items()):
        backend, size = largest(mr)
        ns = sorted({int(r["n"]) for r in of(mr, backend, size, "twopass")})
        labels = [str(n) for n in ns]
        groups = [of(mr, backend, size, "twopass", n) for n in ns]
        auto = of(mr, backend, size, "auto")
        if auto:
            labels.append("auto")
            groups.append(auto)
        bottom = [0.0] * len(groups)
        parts = ([(c, f"samples_{c}", CLASS_COLOURS[c]) for c in CLASSES] if by_class else
                 [("pass 1", "samples_pass1", "tab:blue"), ("pass 2", "samples_pass2", "tab:orange")])
        for name, key, colour in parts:
            v = [mean([float(r[key]) for r in g]) / 1e6 for g in groups]
            ax.bar(labels, v, bottom=bottom, label=name, color=colour)
            bottom = [b + x for b, x in zip(bottom, v)]
        base = mean([float(r["samples"]) for r in of(mr, backend, size, "baseline")]) / 1e6
        ax.set_yscale("log")
        ax.axhline(base, color="black", linestyle="--", linewidth=1, label="baseline")
        ax.set_title(f"{model}, {backend} {size}", fontsize=9)
        ax.set_xlabel("n")
        ax.set_ylabel("samples (millions)")
    for ax in list(axes.flat)[len(models):]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=6)
    what = "pixel class (traced: T's own rays)" if by_class else "pass"
    fig.suptitle(f"Two-pass samples by {what}; dashed: the baseline's")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "samples_by_class.png" if by_class else "samples_by_pass.png"),
                dpi=80)


def scaling(rows, out):
    axes_present = [a for a in ("image", "volume") if any(r["axis"] == a for r in rows)]
    if not axes_present:
        return
    fig, axes = plt.subplots(1, len(axes_present), figsize=(5.5 * len(axes_present), 4), squeeze=False)
    for ax, axis in zip(axes.flat, axes_present):
        rs = [r for r in rows if r["axis"] == axis]
        if axis == "image":
            x = [int(r["width"]) * int(r["height"]) / 1e6 for r in rs]
            ax.set_xlabel("image megapixels")
        else:
            x = [int(r["voxels"]) / 1e6 for r in rs]
            ax.set_xlabel("volume megavoxels (resampled)")
        first = rs[0]
        rel = lambda key: [float(r[key]) / max(float(first[key]), 1e-9) for r in rs]
        ax.plot(x, rel("baseline_ms"), marker="o", color="tab:blue", label="baseline ms")
        ax.plot(x, rel("baseline_reads"), marker="x", linestyle="--", color="tab:blue",
                label="baseline voxel reads")
        ax.plot(x, rel("twopass_ms"), marker="o", color="tab:orange",
                label=f'two-pass n={first["n"]} ms')
        ax.plot(x, rel("twopass_reads"), marker="x", linestyle="--", color="tab:orange",
                label="two-pass samples")
        if axis == "volume" and float(first["pyramid_ms"]) > 0:  # built once per volume
            ax.plot(x, rel("pyramid_ms"), marker="s", color="tab:green",
                    label="min-max pyramid build ms")
        ax.plot(x, rel("covered_pixels"), linestyle=":", color="black", label="covered pixels")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylabel("growth against the first point")
        ax.set_title(f'{first["model"]}: cost against {axis} size', fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "scaling.png"), dpi=80)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("scaling")
    ap.add_argument("out")
    a = ap.parse_args()
    rows = read(a.results)
    if not rows:
        raise SystemExit(f"{a.results}: no rows")
    os.makedirs(a.out, exist_ok=True)
    acceleration(rows, a.out)
    samples_split(rows, a.out, by_class=False)
    samples_split(rows, a.out, by_class=True)
    scaling(read(a.scaling), a.out)


if __name__ == "__main__":
    main()
