#!/usr/bin/python3
"""Plots an `isocast sequence --csv` file: n, S and frame time over the sequence (beside the
plain and the skipping baselines), and the wrong pixels against the plain baseline of each frame
(hit/miss drawn inside them). Uses Debian's python3-matplotlib.

    scripts/plot_sequence.py SEQUENCE.csv OUT.png [--title TEXT]
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("png")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    with open(a.csv) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{a.csv}: no frames")
    frame = [int(r["frame"]) for r in rows]
    col = lambda k: [float(r[k]) for r in rows]

    fig, axes = plt.subplots(4, 1, figsize=(8, 8), sharex=True)
    axes[0].step(frame, col("n"), where="mid", color="tab:blue")
    axes[0].set_ylabel("n")
    axes[1].plot(frame, col("S"), color="tab:orange")
    axes[1].set_ylabel("S (lone+tooth)")
    axes[2].plot(frame, col("time_ms"), label="two-pass", color="tab:green")
    for key, label, color in (("baseline_time_ms", "plain baseline", "tab:gray"),
                              ("skip_baseline_time_ms", "skipping baseline", "tab:purple")):
        if any(float(r.get(key) or 0) > 0 for r in rows):
            axes[2].plot(frame, col(key), label=label, color=color)
    axes[2].set_ylabel("frame ms")
    axes[2].legend(loc="upper right")
    wrong, hit_miss = col("wrong_pixels"), col("hit_miss")
    axes[3].bar(frame, wrong, color="tab:red", label="wrong pixels")
    axes[3].bar(frame, hit_miss, color="tab:brown", label="of them hit/miss")
    axes[3].set_ylabel("wrong px")
    if not any(wrong):  # an empty panel would look like a missing plot
        axes[3].set_ylim(0, 1)
        axes[3].text(0.5, 0.5, "no wrong pixel in any frame", ha="center", va="center",
                     transform=axes[3].transAxes)
    else:
        axes[3].legend(loc="upper right")
    axes[3].set_xlabel("frame")
    fig.suptitle(a.title or a.csv)
    fig.tight_layout()
    fig.savefig(a.png, dpi=90)


if __name__ == "__main__":
    main()
