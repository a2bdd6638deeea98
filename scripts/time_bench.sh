#!/usr/bin/env bash
# Playing time series (docs/benchmarks.md, issue 24): `isocast sequence --kind time` at 512x512
# on the real 4-D scan (nibabel's fMRI run, looped) and on a 256^3 x 20 built-in, with each
# step's pyramid built on the reading thread and in the frame; the built-in again under a memory
# limit of 3 steps; and the GL backend on a small series for correctness (llvmpipe is no speed
# platform). The timed runs draw each frame once (--no-compare); the *_exact runs compare every
# frame with the plain ray caster's (wrong pixels). Prints one line per run (steps/s and where a step's time went), a Markdown table
# from the runs' CSVs, and keeps them in OUT_DIR.
# Usage: scripts/time_bench.sh [OUT_DIR]  (default out/time)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${ISOCAST_BIN:-$root/build/bin/isocast}
out=${1:-$root/out/time}
mkdir -p "$out"
fmri=$root/data/mri4d/example4d.nii.gz

run() {  # run TAG SIZE ARGS...: one sequence, its CSV in $out/TAG.csv, summary in $out/TAG.txt
  local tag=$1 size=$2
  shift 2
  echo "time_bench: $tag" >&2
  "$bin" sequence --kind time --size "$size" --csv "$out/$tag.csv" "$@" 2>"$out/$tag.log" \
    >"$out/$tag.txt"
  echo "$tag: $(grep '^played' "$out/$tag.txt")"
}

balloon=(--volume builtin:balloon --builtin-size 256 --builtin-steps 20)
if [[ -f $fmri ]]; then
  fmri_run=(--volume "$fmri" --iso 263 --loop --frames 20 --orbit --backend cpu)
  for p in reader frame; do
    run "fmri_$p" 512x512 "${fmri_run[@]}" --pyramid "$p" --no-compare
  done
  run fmri_exact 512x512 "${fmri_run[@]}"
else
  echo "time_bench: $fmri missing (scripts/fetch_data.sh): the fMRI runs are left out" >&2
fi
for p in reader frame; do
  run "balloon_$p" 512x512 "${balloon[@]}" --backend cpu --pyramid "$p" --no-compare
done
run balloon_limited 512x512 "${balloon[@]}" --backend cpu --memory-limit 200M --no-compare
run balloon_exact 512x512 "${balloon[@]}" --backend cpu
run gl_balloon_exact 128x128 --volume builtin:balloon --builtin-size 64 --builtin-steps 6 \
  --backend gl

# Means per step from the CSVs: render (time_ms), read, pyramid (reading thread), in-frame
# pyramid (skip_build_ms), wait, upload (waited, and ahead beside the frame before), wrong pixels, the cache's peak against its limit.
python3 - "$out" <<'EOF'
import csv, pathlib, sys
out = pathlib.Path(sys.argv[1])
print("| run | steps | render ms | read ms | pyramid ms (reader) | pyramid ms (in frame) | "
      "waited ms | upload ms (waited / ahead) | wrong pixels | cache peak / limit MiB |")
print("|---|---|---|---|---|---|---|---|---|---|")
for f in sorted(out.glob("*.csv")):
    rows = list(csv.DictReader(f.open()))
    mean = lambda k: sum(float(r[k]) for r in rows) / len(rows)
    peak = max(int(r["cache_bytes"]) for r in rows) / 2**20
    limit = int(rows[0]["cache_limit"]) / 2**20
    print(f"| {f.stem} | {len(rows)} | {mean('time_ms'):.1f} | {mean('read_ms'):.1f} | "
          f"{mean('pyramid_ms'):.1f} | {mean('skip_build_ms'):.1f} | {mean('wait_ms'):.1f} | "
          f"{mean('upload_ms'):.1f} / {mean('prefetch_ms'):.1f} | "
          f"{sum(int(r['wrong_pixels']) for r in rows)} | "
          f"{peak:.0f} / {limit:.0f} |")
EOF
