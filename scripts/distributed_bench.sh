#!/usr/bin/env bash
# Strong scaling of `isocast render --distributed` on this machine (docs/benchmarks.md): the CT
# head and a 1024^3 built-in at 1024x1024, P = 1..4 ranks of one CPU thread each (on a 2-core
# machine P = 3 and 4 are oversubscribed), against one process on one thread, and the
# compositing cost against the image size. The exact intersection and certified two-pass with
# skipping (the defaults) at a fixed n = 8, so that every rank times one frame.
# Usage: scripts/distributed_bench.sh [OUT_DIR]  (default out/distributed); prints Markdown.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${ISOCAST_BIN:-$root/build/bin/isocast}
out=${1:-$root/out/distributed}
mkdir -p "$out"
mpi=(mpirun --oversubscribe --allow-run-as-root)

run() {  # run TAG RANKS ARGS...: one distributed render, its stats in $out/TAG.json
  local tag=$1 ranks=$2
  shift 2
  echo "distributed_bench: $tag (np $ranks)" >&2
  "${mpi[@]}" -np "$ranks" "$bin" render --distributed --backend cpu --threads 1 --n 8 "$@" \
    --out "$out/$tag.png" --stats "$out/$tag.json" >"$out/$tag.txt"
}
single() {  # single TAG ARGS...: the same frame in one process
  local tag=$1
  shift
  echo "distributed_bench: $tag (one process)" >&2
  "$bin" render --backend cpu --threads 1 --n 8 "$@" --out "$out/$tag.png" \
    --stats "$out/$tag.json" >"$out/$tag.txt"
  cmp -s "$out/$tag.png" "$out/${tag%_single}_np2.png" || echo "distributed_bench: $tag differs" >&2
}

ct=$root/data/ct/cranium.nrrd
models=()
if [[ -f $ct ]]; then
  models+=(ct)
fi
models+=(sphere1024)
for p in 1 2 3 4; do
  if [[ -f $ct ]]; then
    run "ct_np$p" "$p" --volume "$ct" --iso 400 --size 1024x1024
  fi
  run "sphere1024_np$p" "$p" --volume builtin:sphere --builtin-size 1024 --size 1024x1024
done
if [[ -f $ct ]]; then
  single ct_single --volume "$ct" --iso 400 --size 1024x1024
fi
single sphere1024_single --volume builtin:sphere --builtin-size 1024 --size 1024x1024
for s in 256 512 1024 2048; do
  run "composite_${s}_np4" 4 --volume builtin:torus --builtin-size 128 --size "${s}x${s}"
done

python3 - "$out" "${models[@]}" <<'PY'
import json, sys
out, models = sys.argv[1], sys.argv[2:]
def load(tag):
    with open(f"{out}/{tag}.json") as f:
        return json.load(f)
names = {"ct": "CT head (256x256x108 int16), bone", "sphere1024": "builtin:sphere 1024^3 float32"}
print("| Volume | Ranks | Render ms (slowest rank) | of which pyramid ms | Compositing ms | Total ms | Speed-up (render) | Voxel reads | Largest brick, Mvoxels | Peak memory per rank, MB | Sent MB |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for m in models:
    base = load(f"{m}_np1")["total"]["render_ms"]
    one = load(f"{m}_single")
    print(f"| {names[m]} | one process | {one['time_ms']:.0f} | {one['skip_build_ms']:.0f} | - | - | - | {one['voxel_reads']} | - | - | - |")
    for p in (1, 2, 3, 4):
        s = load(f"{m}_np{p}")
        t = s["total"]
        big = max(r["voxels"] for r in s["per_rank"]) / 1e6
        rss = max(r["peak_rss_mb"] for r in s["per_rank"])
        print(f"| {names[m]} | {p} | {t['render_ms']:.0f} | {t['pyramid_ms']:.0f} | {t['composite_ms']:.1f} | "
              f"{t['time_ms']:.0f} | {base / t['render_ms']:.2f}x | {t['voxel_reads']} | {big:.1f} | "
              f"{rss:.0f} | {t['bytes_sent'] / 1e6:.1f} |")
print()
print("| Image | Ranks | Compositing ms (slowest rank) | Sent MB (all ranks) | ns per pixel |")
print("|---|---|---|---|---|")
for size in (256, 512, 1024, 2048):
    t = load(f"composite_{size}_np4")["total"]
    print(f"| {size}x{size} | 4 | {t['composite_ms']:.1f} | {t['bytes_sent'] / 1e6:.1f} | "
          f"{1e6 * t['composite_ms'] / (size * size):.1f} |")
PY
