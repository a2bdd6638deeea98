#!/usr/bin/env bash
# Builds the library and the CLI with AddressSanitizer + UndefinedBehaviorSanitizer, and the
# test suite against them, into build-asan, and runs it with ctest; incremental on re-runs.
# Its kernels are the baseline x86-64 ones alone (ISOCAST_ISA_CLONES=OFF): the suite checks
# them, and its images are compared with those of build/, whose kernels the CPU picks (x86-64-v3
# where it has AVX2), byte for byte.
# Leaks inside the GL driver (Mesa) are suppressed by tests/lsan.supp, nothing else. The Python module is left out: it would need
# libasan preloaded into python3.
# Usage: scripts/test_sanitizers.sh [extra ctest arguments]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# The library and the CLI are instrumented (ISOCAST_SANITIZE), the test harness is not
# (CMakeLists.txt says why). GCC 12 gives false -Wmaybe-uninitialized warnings inside
# <functional>/<regex> under ASan.
# -O1 -g1 (line tables): the reports keep their file:line stacks, and the suite compiles in about
# half the time of -O2 -g (src/cpu/twopass.cpp: 72 s against 164 s here).
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DISOCAST_WERROR=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DISOCAST_SANITIZE=address,undefined -DCMAKE_CXX_FLAGS=-Wno-maybe-uninitialized \
  -DISOCAST_BUILD_PYTHON=OFF -DISOCAST_ISA_CLONES=OFF >/dev/null
cmake --build build-asan -j2
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Left to the normal build: the install test (it builds a consumer project without the
# sanitizer flags, which cannot link an instrumented library), and the GL image-equality tests
# and the real scans' comparison with the double-precision reference, which run the host code
# the tests kept here run (GlBricks' errors and stats, GlAdaptive, GlCli, GlShaders, GlStats:
# context, uploads, dispatches, read-backs) at 10-30x its time: 140-630 s each under ASan on
# llvmpipe, the suite's whole time before.
heavy='^install\.|^Builtins/GlEveryBuiltin\.|^GlParity\.|^GlCertify\.|^GlSkipping\.'
heavy+='|^GlBricks\.(NonCubic|Transparent|EveryUpload|CtHead|Thousands|BeyondTheMax)'
heavy+='|^Exact\.RealScansAgreeWithTheReference$'
ctest --test-dir build-asan --output-on-failure -j2 -E "$heavy" "$@"

# The same images from both versions of the kernels: build/'s (the main build, x86-64-v3 where
# this CPU has it) and this one's (baseline x86-64), every voxel type the scans and built-ins
# have, exact and sampled, two-pass and the baseline, one and several surfaces.
if [[ -x build/bin/isocast ]]; then
  isa_dir=$(mktemp -d)
  trap 'rm -rf "$isa_dir"' EXIT
  isa_cases=(
    "builtin:ribs --iso 0"
    "builtin:ribs --iso 0 --intersect sampled"
    "builtin:metaballs --iso 0.5:ffffff:0.4 --iso 0.8"
    "builtin:shells --method baseline"
    "builtin:filaments"
  )
  [[ -f data/ct/cranium.nrrd ]] && isa_cases+=("data/ct/cranium.nrrd --iso 400" "data/ct/cranium.nrrd --iso -400:e8c4a8:0.3 --iso 400")
  [[ -f data/mri/aal.nii.gz ]] && isa_cases+=("data/mri/aal.nii.gz --iso 45.5")
  for c in "${isa_cases[@]}"; do
    read -r -a args <<<"$c"
    build/bin/isocast render "${args[@]}" --size 320x256 --backend cpu --out "$isa_dir/main.png" >/dev/null
    build-asan/bin/isocast render "${args[@]}" --size 320x256 --backend cpu --out "$isa_dir/base.png" >/dev/null
    cmp -s "$isa_dir/main.png" "$isa_dir/base.png" ||
      { echo "test_sanitizers: build/ and build-asan/ draw different images of: $c" >&2; exit 1; }
  done
  echo "test_sanitizers: ${#isa_cases[@]} images the same from both kernel versions"
fi
