#!/usr/bin/env bash
# ctest gpu_bundle.clean_env: the GPU bundle (scripts/gpu_bundle.sh) runs from a clean
# environment, away from the build, on this machine's GL (llvmpipe here), so that it cannot rot
# before a GPU machine gets it. It makes the bundle from an existing build (nothing is built),
# copies it into a temporary folder and removes the original, then checks, with `env -i` and
# only the bundle on LD_LIBRARY_PATH:
#   - its size (under the 64 MiB that can travel);
#   - `ldd` of every binary and library in it: nothing resolved outside the bundle but the C
#     and C++ runtimes (libc, libm, libstdc++, libgcc_s, ld-linux, libpthread, libdl, librt);
#   - what a GL render really loads (LD_DEBUG): the GLVND loaders (libEGL.so.1, libOpenGL.so.0,
#     libGLdispatch.so.0, libGL.so.1, libGLX.so.0) from the bundle, and outside it only those
#     runtimes and the GL driver (the vendor library that libEGL chose and what it needs);
#   - the manifests of run.sh --full and --quick parse (isocast bench --dry-run);
#   - `run.sh --smoke` (machine, GL renderer, two GL test suites, bench on the CPU): exit 0, what
#     it leaves in $OUT would come back (at most 8 files, each under 16 MiB, plain names);
#     (the bench on GL is left to the GPU: llvmpipe takes a minute to compile its kernels)
#   - `run.sh --probe` through the bundle's libstdc++ and through the bundle's glibc loader.
# Exits 77 (skipped) where the build has no GL backend, is not Release, or is a sanitizer build,
# or where no GL context can be made here at all (after the size and ldd checks).
#
#   tests/gpu_bundle_check.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
src=$(cd "$1" && pwd) build=$(cd "$2" && pwd) work=$3
t0=$SECONDS
skip() { echo "gpu_bundle_check: SKIPPED: $*"; exit 77; }
fail() { echo "gpu_bundle_check: FAILED: $*" >&2; exit 1; }
cache_get() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt" | head -1; }
[[ $(cache_get ISOCAST_WITH_GL) == ON ]] || skip "the GL backend is not built (ISOCAST_WITH_GL=OFF)"
[[ $(cache_get CMAKE_BUILD_TYPE) == Release ]] || skip "a $(cache_get CMAKE_BUILD_TYPE) build; the bundle is made from Release"
[[ -z $(cache_get ISOCAST_SANITIZE) && $(cache_get CMAKE_CXX_FLAGS) != *-fsanitize* ]] ||
  skip "a sanitizer build is not bundled"

rm -rf "$work"
mkdir -p "$work"
data_flag=()
for f in ct/cranium.nrrd mri/ch2better.nii.gz mri/aal.nii.gz; do
  [[ -f ${ISOCAST_DATA_DIR:-$src/data}/$f ]] || data_flag=(--allow-missing-data)
done
[[ ${#data_flag[@]} == 0 ]] || echo "gpu_bundle_check: the sample data is missing; bundling without it"
"$src/scripts/gpu_bundle.sh" --build-dir "$build" --out "$work/gpu-bundle" "${data_flag[@]}" \
  > "$work/bundle.log" 2>&1 || { cat "$work/bundle.log"; fail "gpu_bundle.sh failed"; }
made=$(tail -1 "$work/bundle.log")
grep '^gpu_bundle.sh: [0-9.]* MiB' "$work/bundle.log"
tmp=$(mktemp -d /tmp/isocast_bundle_check.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
cp -a "$made" "$tmp/"
rm -rf "$made"  # the copy must stand alone
B=$tmp/gpu-bundle
clean=(env -i "LD_LIBRARY_PATH=$B/lib")

# --- size ---------------------------------------------------------------------------------
size=$(du -sb "$B" | cut -f1)
[[ $size -lt $((64 * 1048576)) ]] || fail "the bundle is $size bytes, over 64 MiB"
echo "gpu_bundle_check: bundle $(awk -v s="$size" 'BEGIN { printf "%.1f MiB", s / 1048576 }') at $B"

# --- ldd ----------------------------------------------------------------------------------
runtime_re='^(linux-vdso\.so\.1|ld-linux-x86-64\.so\.2|libc\.so\.6|libm\.so\.6|libmvec\.so\.1|libstdc\+\+\.so\.6|libgcc_s\.so\.1|libpthread\.so\.0|libdl\.so\.2|librt\.so\.1)$'
bad=()
checked=0
for f in "$B"/bin/* "$B"/lib/*.so*; do
  checked=$((checked + 1))
  while read -r name arrow path _; do
    if [[ $arrow != "=>" ]]; then  # "linux-vdso.so.1 (0x...)", "/lib64/ld-linux-x86-64.so.2 (0x...)"
      [[ $(basename "$name") =~ $runtime_re ]] || bad+=("$(basename "$f"): $name")
    elif [[ $path == not ]]; then
      bad+=("$(basename "$f"): $name not found")
    elif [[ $path != "$B"/lib/* ]] && ! [[ $name =~ $runtime_re ]]; then
      bad+=("$(basename "$f"): $name => $path")
    fi
  done < <("${clean[@]}" /usr/bin/ldd "$f" | grep -v 'statically linked')
done
[[ ${#bad[@]} == 0 ]] || fail "resolved outside the bundle:"$'\n'"$(printf '  %s\n' "${bad[@]}")"
echo "gpu_bundle_check: ldd: $checked files, nothing outside the bundle but the C and C++ runtimes"

# --- what a GL render loads ---------------------------------------------------------------
# (Only where the build itself gets a GL context here, as the GL tests.)
"$build/bin/isocast" render --backend gl --volume builtin:sphere --builtin-size 16 --size 32x32 \
  --method baseline --out "$tmp/native.png" > "$tmp/native.out" 2>&1 ||
  skip "no OpenGL 4.5 context here ($(tail -1 "$tmp/native.out")); the size and ldd checks passed"
"${clean[@]}" LD_DEBUG=libs LD_DEBUG_OUTPUT="$tmp/lddebug" "$B/bin/isocast" render --backend gl \
  --volume builtin:sphere --builtin-size 16 --size 32x32 --method baseline --out "$tmp/r.png" --stats "$tmp/r.json" \
  > "$tmp/render.out" 2>&1 || { cat "$tmp/render.out"; fail "isocast render --backend gl failed"; }
grep -q '"backend": "gl"' "$tmp/r.json" || fail "the render did not run on gl: $(cat "$tmp/render.out")"
mapfile -t loaded < <(grep -h 'calling init:' "$tmp"/lddebug.* | awk '{print $NF}' | sort -u)
# The driver: the vendor library libEGL loaded (libEGL_mesa, libEGL_nvidia), what it loaded
# itself (Mesa's *_dri.so), and everything those need.
declare -A driver=()
for p in "${loaded[@]}"; do
  n=$(basename "$p")
  [[ $p != "$B"/* && $n =~ ^libEGL_|^libGLX_|_dri\.so$|^libgallium|^libnvidia- ]] || continue
  driver[$(readlink -f "$p")]=1
  while read -r _ arrow dep _; do
    [[ $arrow == "=>" && -e $dep ]] && driver[$(readlink -f "$dep")]=1
  done < <("${clean[@]}" /usr/bin/ldd "$p")
done
glvnd_re='^(libEGL\.so\.1|libOpenGL\.so\.0|libGLdispatch\.so\.0|libGL\.so\.1|libGLX\.so\.0)$'
counts=(0 0 0)
for p in "${loaded[@]}"; do
  n=$(basename "$p")
  if [[ $p == "$B"/lib/* || $p == "$B"/bin/* ]]; then
    counts[0]=$((counts[0] + 1))
  elif [[ $n =~ $glvnd_re ]]; then
    bad+=("$p: a GLVND loader from outside the bundle")
  elif [[ -e $B/lib/$n ]]; then
    bad+=("$p: the bundle has $n, but this one was loaded")
  elif [[ $n =~ $runtime_re ]]; then
    counts[1]=$((counts[1] + 1))
  elif [[ -n ${driver[$(readlink -f "$p")]:-} ]]; then
    counts[2]=$((counts[2] + 1))
  else
    bad+=("$p: neither the bundle, the C/C++ runtimes nor the GL driver")
  fi
done
for n in libEGL.so.1 libOpenGL.so.0 libGLdispatch.so.0; do
  printf '%s\n' "${loaded[@]}" | grep -qx "$B/lib/$n" || bad+=("$n was not loaded from the bundle")
done
[[ ${#bad[@]} == 0 ]] || fail "the GL render loaded:"$'\n'"$(printf '  %s\n' "${bad[@]}")"
echo "gpu_bundle_check: a GL render loaded ${#loaded[@]} objects: ${counts[0]} from the bundle" \
  "(the GLVND loaders among them), ${counts[1]} C/C++ runtimes, ${counts[2]} of the GL driver" \
  "($(printf '%s\n' "${!driver[@]}" | xargs -n1 basename | grep -E '^libEGL_|_dri\.so$|^libnvidia-' | sort | tr '\n' ' '))"

# --- the manifests of --quick and --full, which only a GPU machine runs: they must parse ----
for m in gpu gpu_scaling gpu_quick gpu_quick_scaling; do
  (cd "$B" && "${clean[@]}" bin/isocast bench --manifest "manifests/$m.json" --backend gl --dry-run \
     > "$tmp/dry_$m.log" 2>&1) || { cat "$tmp/dry_$m.log"; fail "manifests/$m.json does not parse"; }
done
echo "gpu_bundle_check: the --full and --quick manifests parse:" \
  "$(head -qn1 "$tmp"/dry_gpu*.log | sed 's/^manifests.//; s/ in the configurations//' | tr '\n' ';')"

# --- run.sh -------------------------------------------------------------------------------
out=$tmp/out
"${clean[@]}" OUT="$out" /bin/bash "$B/run.sh" --smoke > "$tmp/smoke.log" 2>&1 ||
  { cat "$tmp/smoke.log"; fail "run.sh --smoke failed"; }
n=0
for f in "$out"/*; do
  [[ -e $f ]] || continue
  [[ -f $f ]] || fail "run.sh left a folder in OUT: $f (only files come back here)"
  n=$((n + 1))
  [[ $(basename "$f") =~ ^[A-Za-z0-9._-]+$ ]] || fail "OUT: $f: a name that would not come back"
  [[ $(stat -c %s "$f") -lt $((16 * 1048576)) ]] || fail "OUT: $f is over 16 MiB"
done
[[ $n -le 8 ]] || fail "run.sh left $n files in OUT, more than the 8 that come back"
for f in summary.md run.log results_cpu.csv bench.tar.gz; do
  [[ -s $out/$f ]] || { cat "$tmp/smoke.log"; fail "run.sh --smoke wrote no $f"; }
done
grep -q '^- GL renderer and version: .*OpenGL' "$out/summary.md" || fail "summary.md names no GL renderer"
[[ ! -x $B/bin/isocast_tests ]] || grep -q '^- GL parity tests: [1-9][0-9]* passed, 0 failed' "$out/summary.md" ||
  fail "the smoke's GL tests: $(grep 'GL parity' "$out/summary.md")"
[[ $(wc -l < "$out/results_cpu.csv") -gt 1 ]] || fail "run.sh --smoke: empty results"
echo "gpu_bundle_check: run.sh --smoke: $(($(grep -c . "$out/results_cpu.csv") - 1)) CPU result rows, $n files in OUT:" \
  "$(cd "$out" && ls | tr '\n' ' ')"
for loader in cxx glibc; do
  "${clean[@]}" ISOCAST_BUNDLE_LOADER=$loader OUT="$tmp/probe_$loader" /bin/bash "$B/run.sh" --probe \
    > "$tmp/probe_$loader.log" 2>&1 || { cat "$tmp/probe_$loader.log"; fail "run.sh --probe with the $loader loader failed"; }
  grep -q '^GL renderer and version: .*OpenGL' "$tmp/probe_$loader.log" ||
    { cat "$tmp/probe_$loader.log"; fail "run.sh --probe with the $loader loader: no GL renderer"; }
done
echo "gpu_bundle_check: run.sh --probe through the bundle's libstdc++ and its glibc loader: ok"
echo "gpu_bundle_check: passed in $((SECONDS - t0)) s"
