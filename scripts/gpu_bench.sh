#!/usr/bin/env bash
# The benchmark suite on a real GPU: builds Release, checks GL parity with the
# CPU reference, and runs `isocast bench` with bench/manifests/gpu.json on the GL backend
# (1920x1080, n = 1..10 and auto, the scaling study up to 3840x2160, the VTK peers when VTK is
# there). No network: the dependencies (scripts/install_deps.sh) and the data (data/, or
# ISOCAST_DATA_DIR) must already be there. Writes the suite's outputs and the logs to $OUT if
# set, else to out/gpu_bench/.
#
#   scripts/gpu_bench.sh [--manifest FILE] [--no-tests]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
manifest=bench/manifests/gpu.json tests=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --manifest) manifest="$2"; shift 2 ;;
    --no-tests) tests=0; shift ;;
    *) echo "gpu_bench.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
out="${OUT:-out/gpu_bench}"
mkdir -p "$out"
data="${ISOCAST_DATA_DIR:-data}"
log="$out/gpu_bench.log"
{
  echo "# isocast gpu_bench $(date -u +%FT%TZ), commit $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
  command -v nvidia-smi > /dev/null && nvidia-smi --query-gpu=name,driver_version,memory.total \
    --format=csv,noheader || echo "(no nvidia-smi)"
} | tee "$log"

build=build-gpu-bench
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DISOCAST_WITH_GL=ON \
  -DISOCAST_BUILD_TESTS=$([[ $tests == 1 ]] && echo ON || echo OFF) \
  >> "$log" 2>&1
cmake --build "$build" -j"$(nproc)" >> "$log" 2>&1 || { tail -40 "$log"; exit 1; }

if [[ $tests == 1 ]]; then
  # GL against the CPU on this GPU's compiler: reported, not fatal for the benchmark.
  ISOCAST_DATA_DIR="$data" "$build/tests/isocast_tests" --gtest_filter='*Gl*' \
    > "$out/gl_parity.log" 2>&1 && echo "GL parity tests: passed" | tee -a "$log" \
    || echo "GL parity tests: FAILED (see gl_parity.log)" | tee -a "$log"
  grep -E '^\[gl parity\]|FAILED' "$out/gl_parity.log" | tee -a "$log" || true
fi

# The manifest's relative data paths resolve under $data.
sed "s|\"data/|\"$data/|g" "$manifest" > "$out/manifest.json"
"$build/bin/isocast" bench --manifest "$out/manifest.json" --backend gl --out "$out" 2>&1 |
  tee -a "$log"
grep -q "llvmpipe" "$out/results.csv" && echo "WARNING: the benchmark ran on llvmpipe, not a GPU" | tee -a "$log"
echo "wrote $out/results.csv, table1.md and $log"
