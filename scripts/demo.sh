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

# Key numbers from each render's stats JSON: two-pass against the baseline of the same view.
python3 - "$out"/*.json <<'PY'
import json, os, sys
print(f"\n{'image':34} {'backend':8} {'n':>2} {'samples':>10} {'ms':>8} {'x samples':>9} "
      f"{'x time':>7} {'x skip':>6} {'wrong px':>8}")
for p in sys.argv[1:]:
    s = json.load(open(p))
    f = s["fidelity"]
    print(f"{os.path.splitext(p)[0] + '.png':34} {s['backend']:8} {s['n']:>2} {s['samples']:>10} "
          f"{s['time_ms']:>8.1f} {f['speedup_samples']:>9.2f} {f['speedup_time']:>7.2f} "
          f"{f['vs_skip']['speedup_time']:>6.2f} {f['wrong_pixels']:>8}")
print(f"backend: {s['backend_reason']}")  # why --backend auto chose it (the same for every image)
PY
echo "demo: images and stats in $PWD/$out/"
