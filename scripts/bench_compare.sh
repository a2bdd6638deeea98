#!/usr/bin/env bash
# The CPU frame of this working tree against commit REV's (docs/benchmarks.md, "Against an
# earlier commit"). Builds REV in its own git worktree (Release, kept per commit under
# build-compare/REV, so a second comparison builds nothing) and this tree in build/, then renders
# every model and view of the manifest with both builds in turn, `isocast render --stats` with
# the default method and settings, REPS times each, alternating the two builds so that the load
# of a shared machine falls on both alike. Prints per configuration the least frame time of each
# build (time_ms less skip_build_ms: a single render builds the min-max pyramid in its frame,
# which later frames of the volume do not, and a probing controller's last frame did not),
# their ratio (REV / this tree: above 1 is faster here), pass 1 and 2, the pyramid's build, the
# voxel reads and cell tests of both (deterministic: equal where the two do the same work) and
# whether the two images are the same (where not: how many pixels' depths moved, and how far);
# then the mean of the ratios.
# Usage: scripts/bench_compare.sh REV [MANIFEST]   (default bench/manifests/full.json)
# Environment: SIZE (1024x1024), THREADS (1), REPS (3), EXTRA (more render options, e.g.
# "--n 4"), ONLY (model names, comma separated), OUT (out/compare).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
rev=${1:?usage: scripts/bench_compare.sh REV [MANIFEST]}
manifest=${2:-$root/bench/manifests/full.json}
size=${SIZE:-1024x1024}
threads=${THREADS:-1}
reps=${REPS:-3}
out=${OUT:-$root/out/compare}
cd "$root"
[[ -f $manifest ]] || { echo "bench_compare: no manifest $manifest" >&2; exit 2; }
sha=$(git rev-parse --verify --quiet "$rev^{commit}") ||
  { echo "bench_compare: $rev is not a commit" >&2; exit 2; }
short=${sha:0:7}

# Both builds the same way (ccache hits where the sources agree: the same layout, tree/build).
configure() {  # configure SRC BUILD
  [[ -f $2/CMakeCache.txt ]] && return
  local launcher=()
  command -v ccache >/dev/null &&
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release -DISOCAST_WERROR=ON "${launcher[@]}" \
    >/dev/null
}
tree=$root/build-compare/$short
if [[ ! -d $tree ]]; then
  git worktree add --detach "$tree" "$sha" >/dev/null
  [[ -e $root/data ]] && ln -s "$root/data" "$tree/data"
fi
configure "$tree" "$tree/build"
echo "bench_compare: building $short in $tree/build" >&2
cmake --build "$tree/build" -j"${JOBS:-2}" --target isocast_cli >/dev/null
[[ -f $root/build/CMakeCache.txt ]] || configure "$root" "$root/build"
echo "bench_compare: building this tree in build" >&2
cmake --build "$root/build" -j"${JOBS:-2}" --target isocast_cli >/dev/null
old=$tree/build/bin/isocast
new=$root/build/bin/isocast

# The configurations: one line of render options per model and view.
mkdir -p "$out"
mapfile -t configs < <(python3 - "$manifest" "${ONLY:-}" <<'EOF'
import json, shlex, sys
m = json.load(open(sys.argv[1]))
only = [s for s in sys.argv[2].split(",") if s]
for model in m["models"]:
    if only and model["name"] not in only:
        continue
    args = ["--volume", model["file"]]
    if "builtin_size" in model:
        args += ["--builtin-size", str(model["builtin_size"])]
    for s in model["surfaces"]:
        iso = "%s:%s" % (s["value"], s.get("color", "ffffff"))
        if "alpha" in s:
            iso += ":%s" % s["alpha"]
        args += ["--iso", iso]
    if "zoom" in model:
        args += ["--zoom", str(model["zoom"])]
    for v in model.get("views", m.get("views", [{}])):
        a = list(args)
        for key in ("view", "azimuth", "elevation"):
            if key in v:
                a += ["--" + key, str(v[key])]
        print(model["name"] + "\t" + shlex.join(a))
EOF
)

render() {  # render BIN TAG ARGS...: one frame, its stats in $out/TAG.json, its image TAG.png
  local bin=$1 tag=$2
  shift 2
  # shellcheck disable=SC2086  # EXTRA is a list of options
  if ! "$bin" render "$@" --size "$size" --threads "$threads" --backend cpu ${EXTRA:-} \
    --out "$out/$tag.png" --depth "$out/$tag.pfm" --stats "$out/$tag.json" >"$out/$tag.log" \
    2>&1; then
    echo "bench_compare: render failed, see $out/$tag.log" >&2
    exit 1
  fi
}

echo "| model | $short ms | this ms | ratio | pass 1 ms | pass 2 ms | pyramid build ms | reads | cell tests | image |"
echo "|---|---|---|---|---|---|---|---|---|---|"
ratios=()
for i in "${!configs[@]}"; do
  name=${configs[$i]%%$'\t'*}
  args=()
  eval "args=(${configs[$i]#*$'\t'})"
  for ((r = 0; r < reps; ++r)); do
    render "$old" "c${i}_old_$r" "${args[@]}"
    render "$new" "c${i}_new_$r" "${args[@]}"
  done
  line=$(python3 - "$out" "$i" "$reps" "$name" <<'EOF'
import array, filecmp, json, math, sys, zlib
out, i, reps, name = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
def pixels(side):  # the PNG's RGBA bytes (8-bit, not interlaced: write_png's), unfiltered
    data = open("%s/c%d_%s_0.png" % (out, i, side), "rb").read()
    pos, idat, w, h = 8, b"", 0, 0
    while pos < len(data):
        n, kind = int.from_bytes(data[pos:pos + 4], "big"), data[pos + 4:pos + 8]
        if kind == b"IHDR":
            w, h = int.from_bytes(data[pos + 8:pos + 12], "big"), int.from_bytes(data[pos + 12:pos + 16], "big")
        elif kind == b"IDAT":
            idat += data[pos + 8:pos + 8 + n]
        pos += 12 + n
    raw, stride = zlib.decompress(idat), 4 * w
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride) if f else ():
            a = line[x - 4] if x >= 4 else 0
            b, c = prev[x], prev[x - 4] if x >= 4 else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            else:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return b"".join(rows)
def depth(side):  # the PFM depth image: a header of three lines, then floats
    data = open("%s/c%d_%s_0.pfm" % (out, i, side), "rb").read()
    start = 0
    for _ in range(3):
        start = data.index(b"\n", start) + 1
    scale = float(data.split(b"\n")[2])
    d = array.array("f", data[start:])
    if (scale < 0) != (sys.byteorder == "little"):
        d.byteswap()
    return d
def frame_ms(s):  # the frame without the min-max pyramid's build, which a volume pays once
    return s["time_ms"] - s.get("skip_build_ms", 0.0)
def best(side):
    runs = [json.load(open("%s/c%d_%s_%d.json" % (out, i, side, r))) for r in range(reps)]
    return min(runs, key=frame_ms)
a, b = best("old"), best("new")
# The same pixels, though the two builds may compress them differently.
if filecmp.cmp("%s/c%d_old_0.png" % (out, i), "%s/c%d_new_0.png" % (out, i), shallow=False) or \
        pixels("old") == pixels("new"):
    image = "same"
else:  # how far: the pixels whose depth moved, and by how much (mm)
    da, db = depth("old"), depth("new")
    moved = [abs(x - y) for x, y in zip(da, db) if x != y]
    finite = [m for m in moved if not math.isinf(m) and not math.isnan(m)]
    image = "differs: %d depths moved, by %.2g mm at most, %d hit/miss" % (
        len(moved), max(finite) if finite else 0.0, len(moved) - len(finite))
ratio = frame_ms(a) / frame_ms(b)
def pair(key):
    return "%d / %d" % (a[key], b[key])
print("%.4f\t| %s | %.1f | %.1f | %.2f | %.1f / %.1f | %.1f / %.1f | %.1f / %.1f | %s | %s | %s |" % (
    ratio, name, frame_ms(a), frame_ms(b), ratio, a["time_pass1_ms"], b["time_pass1_ms"],
    a["time_pass2_ms"], b["time_pass2_ms"], a.get("skip_build_ms", 0.0), b.get("skip_build_ms", 0.0),
    pair("voxel_reads"), pair("cell_tests"), image))
EOF
)
  ratios+=("${line%%$'\t'*}")
  echo "${line#*$'\t'}"
done
python3 - "$short" "$size" "$threads" "$reps" "${ratios[@]}" <<'EOF'
import sys
short, size, threads, reps = sys.argv[1:5]
r = [float(x) for x in sys.argv[5:]]
print("\nmean ratio %.2f over %d configurations (%s frame time / this tree's, without the "
      "pyramid's build; %s, %s thread(s), least of %s)" %
      (sum(r) / len(r), len(r), short, size, threads, reps))
EOF
