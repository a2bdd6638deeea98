#!/usr/bin/env python3
"""Condenses `render_bench twopass --csv` into Markdown: per model and image size, the
acceleration against n for the three views (in samples, in all volume fetches with the
shading gradient's, and in time) and the worst fidelity figures.

    scripts/summarize_twopass.py render_bench.csv > table.md
"""
import csv
import sys
from collections import defaultdict


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    rows = list(csv.DictReader(open(sys.argv[1])))
    groups = defaultdict(list)
    for r in rows:
        groups[(r["model"], int(r["size"]))].append(r)
    for (model, size), rs in groups.items():
        views = list(dict.fromkeys(r["view"] for r in rs))
        print(f"\n**{model}, {size}x{size}** (speed-up = baseline / two-pass; views "
              f"{', '.join(views)})\n")
        print("| n | samples speed-up | fetches speed-up | time speed-up | worst hit/miss % | "
              "min PSNR dB |")
        print("|---|---|---|---|---|---|")
        for n in sorted({int(r["n"]) for r in rs}):
            at = [r for r in rs if int(r["n"]) == n]
            by_view = {r["view"]: r for r in at}
            samples = " / ".join(f"{float(by_view[v]['speedup_samples']):.2f}" for v in views)
            time = " / ".join(f"{float(by_view[v]['speedup_time']):.2f}" for v in views)
            fetches = " / ".join(f"{float(by_view[v].get('speedup_fetches') or 0):.2f}"
                                 for v in views)
            worst = max(100 * float(r["hit_miss_share"]) for r in at)
            psnr = min(float(r["psnr_db"]) for r in at)
            psnr_text = "identical" if psnr >= 999 else f"{psnr:.1f}"
            print(f"| {n} | {samples} | {fetches} | {time} | {worst:.4f} | {psnr_text} |")


if __name__ == "__main__":
    main()
