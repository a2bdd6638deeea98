#!/usr/bin/env bash
# Demo: installs deps, fetches data, builds, renders the CT head (skin, bone, both) to out/demo/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/install_deps.sh
scripts/fetch_data.sh
scripts/build.sh

out=out/demo
mkdir -p "$out"
rm -f "$out"/*.png "$out"/*.json # the table below lists this run only
skin=-400:e8c4a8 bone=400:f2efe6

render() { # name, isocast render flags...
  local name=$1; shift
  echo "demo: $out/$name.png"
  # --iso=VALUE form, so a negative isovalue is not taken for an option.
  # The defaults (certified two-pass with skipping, n auto), with both baselines rendered too, so
  # the stats carry the speed-ups and the fidelity.
  build/bin/isocast render --volume data/ct/cranium.nrrd --size 512x512 --compare-baseline \
    --out "$out/$name.png" --stats "$out/$name.json" "$@"
}
for v in anterior left oblique; do
  case $v in
    oblique) flags=(--view anterior --azimuth 35 --elevation 20) ;; # turned 35, raised 20 deg
    *) flags=(--view "$v") ;;
  esac
  render "skin_$v" --iso="$skin" "${flags[@]}"
  render "bone_$v" --iso="$bone" "${flags[@]}"
done
render transparent_anterior --iso="$skin:0.3" --iso="$bone" --view anterior

# Key numbers from each render's stats JSON: two-pass against the baseline of the same view, in
# the unit of the intersection: voxel reads for exact (the default), samples for sampled.
python3 - "$out"/*.json <<'PY'
import json, os, sys
stats = [(p, json.load(open(p))) for p in sys.argv[1:]]
exact = {s["intersect"] == "exact" for _, s in stats}
if len(exact) != 1:
    sys.exit("demo: the renders mix the exact and sampled intersections")
work, unit = ("reads", "voxel reads") if exact.pop() else ("samples", "samples")
print(f"\n{'image':34} {'backend':8} {'n':>2} {unit:>11} {'ms':>8} {'x reads':>7} "
      f"{'x time':>7} {'x skip':>6} {'wrong px':>8}")
for p, s in stats:
    f = s["fidelity"]
    print(f"{os.path.splitext(p)[0] + '.png':34} {s['backend']:8} {s['n']:>2} {s[work]:>11} "
          f"{s['time_ms']:>8.1f} {f['speedup_reads']:>7.2f} {f['speedup_time']:>7.2f} "
          f"{f['vs_skip']['speedup_time']:>6.2f} {f['wrong_pixels']:>8}")
# Why --backend auto chose the backend: the same for every image.
print(f"backend: {stats[-1][1]['backend_reason']}")
PY
echo "demo: images and stats in $PWD/$out/"
