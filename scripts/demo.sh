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
  build/bin/isocast render --volume data/ct/cranium.nrrd --size 512x512 \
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

# Key numbers from each render's stats JSON.
python3 - "$out"/*.json <<'PY'
import json, os, sys
def find(d, key):  # the key at any depth, so the stats layout may nest it
    if isinstance(d, dict):
        if key in d:
            return d[key]
        for v in d.values():
            if (r := find(v, key)) is not None:
                return r
    return None
print(f"\n{'image':36} {'samples':>14} {'time_ms':>10}")
for p in sys.argv[1:]:
    s = json.load(open(p))
    print(f"{os.path.splitext(p)[0] + '.png':36} {str(find(s, 'samples')):>14} {str(find(s, 'time_ms')):>10}")
PY
echo "demo: images and stats in $PWD/$out/"
