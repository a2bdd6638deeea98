#!/usr/bin/env bash
# Makes gpu-bundle/: everything the GPU benchmark needs on a machine that has an NVIDIA driver
# and a plain glibc/libstdc++ system but none of our Debian packages (no GDCM, epoxy, niftilib,
# libpng, ...), and nothing to install them with. In it:
#   bin/isocast, bin/isocast_tests    Release, GL on, stripped
#   lib/                              every shared library they need that a plain system lacks
#                                     (from `ldd`), and the GLVND loaders that libepoxy dlopens
#                                     (libEGL.so.1, libOpenGL.so.0, libGL.so.1 and theirs)
#   lib/cxx/, lib/glibc/              libstdc++/libgcc_s, and glibc with its loader: used by
#                                     run.sh only where the machine's own are too old
#   data/                             the volumes bench/manifests/gpu.json uses
#   manifests/                        gpu.json and its quick, scaling and smoke variants
#   run.sh                            the script that runs there (scripts/gpu_bundle_run.sh)
#   BUNDLE.txt                        what went in, from which package, and the sizes
# The NVIDIA driver (libEGL_nvidia and its vendor file) is not in it: it is on the GPU machine.
# The folder must stay under 64 MiB (what travels to the GPU machine); this script fails if not.
#
#   scripts/gpu_bundle.sh [--build-dir DIR] [--out DIR] [--data-dir DIR] [--allow-missing-data]
#                         [--fetch-glvnd]
#
# --build-dir DIR (or ISOCAST_BUNDLE_BUILD_DIR): reuse an existing Release build with the GL
# backend (e.g. build/); nothing is configured or built then. Without it the script configures
# and builds build-gpu/ (Release, GL on, no viewer, Python or MPI; only the CLI and the tests).
# --out DIR: the bundle folder (default gpu-bundle/, ignored by git); it is replaced.
# --fetch-glvnd: take the GLVND loaders from Debian's packages (`apt-get download`), not from
# this machine (which is where they come from anyway when they are not installed here).
# The folder's path is printed last.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

build_dir=${ISOCAST_BUNDLE_BUILD_DIR:-}
out=gpu-bundle
data=${ISOCAST_DATA_DIR:-data}
allow_missing_data=0 fetch_glvnd=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --data-dir) data="$2"; shift 2 ;;
    --allow-missing-data) allow_missing_data=1; shift ;;
    --fetch-glvnd) fetch_glvnd=1; shift ;;
    -h|--help) sed -n '2,30p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "gpu_bundle.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
die() { echo "gpu_bundle.sh: $*" >&2; exit 1; }
limit_bytes=$((64 * 1024 * 1024))
python=/usr/bin/python3
[[ -x $python ]] || python=python3

# --- the build: reused, or our own minimal one --------------------------------------------
cache_get() { sed -n "s/^$1:[A-Z]*=//p" "$build_dir/CMakeCache.txt" | head -1; }
if [[ -n $build_dir ]]; then
  [[ -f $build_dir/CMakeCache.txt ]] || die "$build_dir is no CMake build folder (no CMakeCache.txt)"
  build_dir=$(cd "$build_dir" && pwd)
  [[ $(cache_get CMAKE_BUILD_TYPE) == Release ]] ||
    die "$build_dir is a '$(cache_get CMAKE_BUILD_TYPE)' build, not Release: the benchmark needs Release"
  [[ $(cache_get ISOCAST_WITH_GL) == ON ]] || die "$build_dir was configured with ISOCAST_WITH_GL=OFF"
  [[ -z $(cache_get ISOCAST_SANITIZE) && $(cache_get CMAKE_CXX_FLAGS) != *-fsanitize* ]] ||
    die "$build_dir is a sanitizer build"
  [[ -x $build_dir/bin/isocast ]] || die "$build_dir/bin/isocast is missing: build it first"
  for opt in ISOCAST_WITH_VIEWER ISOCAST_BUILD_PYTHON; do
    [[ $(cache_get $opt) != ON ]] ||
      echo "gpu_bundle.sh: note: $build_dir has $opt=ON; only the CLI and the tests are bundled"
  done
  if [[ -n $(cache_get MPI_CXX_COMPILER) && $(cache_get MPI_CXX_COMPILER) != *NOTFOUND* ]]; then
    echo "gpu_bundle.sh: note: $build_dir links MPI; its libraries are bundled too (build-gpu/ has none)"
  fi
else
  build_dir=$root/build-gpu
  echo "gpu_bundle.sh: configuring and building $build_dir (isocast_cli, isocast_tests)"
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DISOCAST_WITH_GL=ON \
    -DISOCAST_WITH_VIEWER=OFF -DISOCAST_BUILD_PYTHON=OFF -DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON \
    -DISOCAST_BUILD_TESTS=ON -DISOCAST_BUILD_BENCHMARKS=OFF -DISOCAST_BUILD_FUZZERS=OFF >/dev/null
  cmake --build "$build_dir" -j2 --target isocast_cli isocast_tests
fi
tests_bin=$build_dir/tests/isocast_tests
[[ -x $tests_bin ]] || { echo "gpu_bundle.sh: note: no $tests_bin: the bundle has no GL parity tests"; tests_bin=; }

# --- the folder ---------------------------------------------------------------------------
mkdir -p "$(dirname "$out")"
out=$(cd "$(dirname "$out")" && pwd)/$(basename "$out")
[[ $out != "$root" && $out != / ]] || die "refusing to use $out as the bundle folder"
rm -rf "$out"
mkdir -p "$out/bin" "$out/lib/cxx" "$out/lib/glibc" "$out/data" "$out/manifests"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

copy_bin() { # src, dest: stripped of its symbol table (the binaries are built without -g)
  if command -v strip >/dev/null; then strip --strip-unneeded -o "$2" "$1"; else cp "$1" "$2"; fi
  chmod 755 "$2"
}
copy_bin "$build_dir/bin/isocast" "$out/bin/isocast"
[[ -z $tests_bin ]] || copy_bin "$tests_bin" "$out/bin/isocast_tests"

# The GLVND loaders: libepoxy dlopens libEGL.so.1, libOpenGL.so.0 and (to ask whether a GLX
# context is current) libGL.so.1, so `ldd` does not list them all. From this machine (Debian
# libegl1, libopengl0, libgl1, libglx0, libglvnd0), else fetched with `apt-get download` and
# unpacked here.
glvnd=(libEGL.so.1 libOpenGL.so.0 libGLdispatch.so.0 libGL.so.1 libGLX.so.0)
glvnd_pkgs=(libegl1 libopengl0 libgl1 libglx0 libglvnd0)
# awk reads ldconfig's whole list: leaving at the first match would end ldconfig by SIGPIPE, a
# failure under pipefail that stopped the script now and then (gpu_bundle.clean_env's flake).
find_lib() { ldconfig -p | awk -v n="$1" '$1 == n && /x86-64/ && p == "" { p = $NF } END { print p }'; }
glvnd_paths=() glvnd_dir=
for so in "${glvnd[@]}"; do
  p=
  [[ $fetch_glvnd == 1 ]] || p=$(find_lib "$so")
  if [[ -z $p ]]; then
    if [[ -z $glvnd_dir ]]; then
      echo "gpu_bundle.sh: fetching ${glvnd_pkgs[*]} (apt-get download)"
      (mkdir -p "$tmp/glvnd/root" && cd "$tmp/glvnd" && apt-get download "${glvnd_pkgs[@]}" >/dev/null &&
        for d in ./*.deb; do dpkg-deb -x "$d" root; done) || die "apt-get download ${glvnd_pkgs[*]} failed"
      glvnd_dir=$(dirname "$(find "$tmp/glvnd/root" -name libGLdispatch.so.0 | head -1)")
    fi
    p=$glvnd_dir/$so
    [[ -e $p ]] || die "no $so in the downloaded packages"
  fi
  glvnd_paths+=("$p")
done

# Every library the binaries and the loaders need, from `ldd`: the C and C++ runtimes go to
# lib/glibc/ and lib/cxx/ (run.sh uses them only where the machine's own are too old), the
# rest to lib/ under their sonames.
runtime_re='^(ld-linux-x86-64\.so\.2|libc\.so\.6|libm\.so\.6|libmvec\.so\.1|libpthread\.so\.0|libdl\.so\.2|librt\.so\.1|libresolv\.so\.2|libutil\.so\.1)$'
cxx_re='^(libstdc\+\+\.so\.6|libgcc_s\.so\.1)$'
declare -A src_of=()
for p in "${glvnd_paths[@]}"; do src_of[$(basename "$p")]=$p; done
roots=("$out/bin/isocast" ${tests_bin:+"$out/bin/isocast_tests"} "${glvnd_paths[@]}")
for f in "${roots[@]}"; do
  while read -r name arrow path _; do
    [[ $arrow == "=>" && -z ${src_of[$name]:-} ]] || continue
    [[ $path != "not" ]] || die "ldd: $f needs $name, which is not found here"
    src_of[$name]=$path
  done < <(LD_LIBRARY_PATH=$glvnd_dir ldd "$f")
done
src_of[ld-linux-x86-64.so.2]=$(readlink -f /lib64/ld-linux-x86-64.so.2)
for name in "${!src_of[@]}"; do
  dest=$out/lib
  if [[ $name =~ $runtime_re ]]; then dest=$out/lib/glibc
  elif [[ $name =~ $cxx_re ]]; then dest=$out/lib/cxx
  fi
  cp -L "${src_of[$name]}" "$dest/$name"
done
# glibc's own pieces a loaded driver may ask for, beside those ldd named.
for name in libc.so.6 libm.so.6 libpthread.so.0 libdl.so.2 librt.so.1; do
  [[ -e $out/lib/glibc/$name ]] && continue
  p=$(find_lib "$name")
  [[ -z $p ]] || { cp -L "$p" "$out/lib/glibc/$name"; src_of[$name]=$p; }
done
chmod 755 "$out/lib/glibc/ld-linux-x86-64.so.2"

# --- the data and the manifests -----------------------------------------------------------
mapfile -t files < <("$python" -c 'import json,sys
print("\n".join(sorted({m["file"] for m in json.load(open(sys.argv[1]))["models"]
                         if not m["file"].startswith("builtin:")})))' bench/manifests/gpu.json)
missing=()
for f in "${files[@]}"; do
  rel=${f#data/}
  if [[ -f $data/$rel ]]; then
    mkdir -p "$out/data/$(dirname "$rel")"
    cp -L "$data/$rel" "$out/data/$rel"
  else
    missing+=("$data/$rel")
  fi
done
if [[ ${#missing[@]} -gt 0 ]]; then
  [[ $allow_missing_data == 1 ]] || die "missing ${missing[*]} (scripts/fetch_data.sh)"
  echo "gpu_bundle.sh: WARNING: bundled without ${missing[*]}: those models are skipped there"
fi
# gpu.json as it is for the full run (its models optional where the data was left out),
# split in two so that a slow step cannot take the other's results with it: Table 1 and the
# sheets (run with --no-scaling), and the scaling study with a one-render Table 1 beside it.
# quick: the same models at 1920x1080, n = 1, 2, 5, 10 and auto, 2 repetitions; smoke: two
# small renders of the data and a built-in, for the clean-environment check (llvmpipe).
"$python" - bench/manifests/gpu.json "$out/manifests" "${missing[@]}" <<'EOF'
import copy, json, sys
src, dest, missing = sys.argv[1], sys.argv[2], set(sys.argv[3:])
full = json.load(open(src))
for m in full["models"]:
    if any(x.endswith(m["file"][len("data/"):]) for x in missing):
        m["optional"] = True
def write(name, m):
    m["name"] = name
    m.setdefault("peers", {})["enabled"] = False  # no VTK there
    with open(f"{dest}/{name}.json", "w") as f:
        json.dump(m, f, indent=1)
        f.write("\n")
table1 = copy.deepcopy(full); table1.pop("scaling", None)
write("gpu", table1)
sc = full["scaling"]
scaling = copy.deepcopy(full)
scaling.update({"n": [sc["n"]], "auto": False, "reps": 1, "warmup": 0, "sizes": ["256x256"],
                "models": [m for m in full["models"] if m["name"] == sc["model"]]})
scaling.pop("sheet", None)
write("gpu_scaling", scaling)
quick = copy.deepcopy(table1)
quick.update({"n": [1, 2, 5, 10], "reps": 2, "warmup": 1})
write("gpu_quick", quick)
quick_scaling = copy.deepcopy(scaling)
quick_scaling["scaling"].update({"image_sizes": ["512x512", "1024x1024", "1920x1080"],
                                 "volume_sizes": [128, 256], "reps": 3})
write("gpu_quick_scaling", quick_scaling)
smoke = {"sizes": ["32x32"], "n": [1, 4], "auto": False, "reps": 1, "warmup": 0,
         "views": [{"view": "anterior"}],
         "models": [{"name": "torus", "file": "builtin:torus", "builtin_size": 24,
                     "surfaces": [{"value": 0, "color": "e8c4a8"}]}]
                   + [dict(m, optional=True) for m in full["models"]
                      if m["name"] in ("skull", "label atlas")],
         "sheet": {"n": [4], "size": "32x32"}}
write("gpu_smoke", smoke)
smoke_scaling = copy.deepcopy(smoke)
smoke_scaling.pop("sheet"); smoke_scaling["models"] = smoke["models"][:1]
smoke_scaling["scaling"] = {"model": "torus", "n": 4, "image_sizes": ["16x16", "32x32"],
                            "gpu_image_sizes": ["48x48"], "volume_sizes": [16, 24],
                            "volume_image_size": "32x32", "reps": 1}
write("gpu_smoke_scaling", smoke_scaling)
EOF

# --- run.sh and the record ----------------------------------------------------------------
cp scripts/gpu_bundle_run.sh "$out/run.sh"
chmod 755 "$out/run.sh"
commit=$(git rev-parse --short HEAD 2>/dev/null || echo '?')
dirty=$(git status --porcelain --untracked-files=no -- src shaders include apps 2>/dev/null | wc -l)
glibc_needed=$(for f in "$out/bin/"* "$out/lib/"*.so* "$out/lib/cxx/"*; do
  objdump -T "$f" 2>/dev/null | grep -o 'GLIBC_2\.[0-9]*' || true; done | sort -t. -k2 -n -u | tail -1)
glibcxx_needed=$(for f in "$out/bin/"* "$out/lib/"*.so*; do
  objdump -T "$f" 2>/dev/null | grep -o 'GLIBCXX_3\.4\.[0-9]*' || true; done | sort -t. -k3 -n -u | tail -1)
{
  echo "isocast GPU bundle, made $(date -u +%FT%TZ) on $(. /etc/os-release && echo "$PRETTY_NAME")"
  echo "commit $commit$([[ $dirty -gt 0 ]] && echo " with $dirty files of src/ shaders/ include/ apps/ modified")"
  echo "build: $build_dir ($(cache_get CMAKE_BUILD_TYPE), $(cache_get CMAKE_CXX_COMPILER))"
  echo "needs: x86-64, $glibc_needed (lib/glibc has $(ldd --version | head -1 | awk '{print $NF}')), $glibcxx_needed (lib/cxx has it)"
  echo
  echo "libraries (lib/; the Debian package each came from):"
  declare -A pkg_of=()  # by real path without /usr (dpkg may name either half of merged /usr)
  for n in "${!src_of[@]}"; do
    real=$(readlink -f "${src_of[$n]}"); echo "${real#/usr}"; echo "/usr${real#/usr}"
  done > "$tmp/paths"
  while IFS= read -r line; do  # /var/lib/dpkg/info/zlib1g:amd64.list:/lib/x86_64-linux-gnu/libz.so.1.2.13
    list=${line%%.list:*} file=${line#*.list:} pkg=${list##*/}
    pkg_of[${file#/usr}]="$pkg $(dpkg-query -W -f='${Version}' "$pkg" 2>/dev/null)"
  done < <(grep -H -x -F -f "$tmp/paths" /var/lib/dpkg/info/*.list 2>/dev/null || true)
  ( cd "$out/lib" && for f in *.so* cxx/* glibc/*; do
      real=$(readlink -f "${src_of[$(basename "$f")]:-none}")
      pkg=${pkg_of[${real#/usr}]:-?}
      [[ $real != "$tmp"/* ]] || pkg="apt-get download (${glvnd_pkgs[*]})"
      printf '  %-36s %9d  %s\n' "$f" "$(stat -c %s "$f")" "$pkg"
    done )
  echo
  echo "data:"; ( cd "$out" && find data -type f -printf '  %p %s\n' | sort )
  echo
  echo "sizes (bytes): $(du -sb "$out" | cut -f1) in all; $(du -sb "$out/bin" | cut -f1) bin," \
       "$(du -sb "$out/lib" | cut -f1) lib, $(du -sb "$out/data" | cut -f1) data"
} > "$out/BUNDLE.txt"

size=$(du -sb "$out" | cut -f1)
mib=$(awk -v s="$size" 'BEGIN { printf "%.1f", s / 1048576 }')
[[ $size -lt $limit_bytes ]] || die "$out is $mib MiB, over the 64 MiB that can travel"
echo "gpu_bundle.sh: $mib MiB ($size bytes) in $(find "$out" -type f | wc -l) files, from $build_dir"
echo "gpu_bundle.sh: on the GPU machine: OUT=<folder> bash $(basename "$out")/run.sh [--quick]"
echo "$out"
