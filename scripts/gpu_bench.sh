#!/usr/bin/env bash
# The GL benchmark on a real GPU (issue 4): builds Release with the benchmarks, checks GL parity
# with the CPU reference, and runs the baseline against two-pass n = 1..10 at 1920x1080 on the
# CT head (skin -400, bone 400) and the MRI brain. No network: the dependencies
# (scripts/install_deps.sh) and the data (data/ct/cranium.nrrd, data/mri/ch2better.nii.gz, or
# ISOCAST_DATA_DIR) must already be there. Writes gl_bench.csv and the logs to $OUT if set,
# else to out/gpu_bench/.
#
#   scripts/gpu_bench.sh [--size 1920x1080] [--reps 5] [--warmup 2] [--no-tests]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
size=1920x1080 reps=5 warmup=2 tests=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --size) size="$2"; shift 2 ;;
    --reps) reps="$2"; shift 2 ;;
    --warmup) warmup="$2"; shift 2 ;;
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
  -DISOCAST_BUILD_BENCHMARKS=ON -DISOCAST_BUILD_TESTS=$([[ $tests == 1 ]] && echo ON || echo OFF) \
  >> "$log" 2>&1
cmake --build "$build" -j"$(nproc)" >> "$log" 2>&1 || { tail -40 "$log"; exit 1; }

if [[ $tests == 1 ]]; then
  # GL against the CPU on this GPU's compiler: reported, not fatal for the benchmark.
  ISOCAST_DATA_DIR="$data" "$build/tests/isocast_tests" --gtest_filter='*Gl*' \
    > "$out/gl_parity.log" 2>&1 && echo "GL parity tests: passed" | tee -a "$log" \
    || echo "GL parity tests: FAILED (see gl_parity.log)" | tee -a "$log"
  grep -E '^\[gl parity\]|FAILED' "$out/gl_parity.log" | tee -a "$log" || true
fi

"$build/bin/gl_bench" --data "$data" --size "$size" --n-max 10 --warmup "$warmup" \
  --reps "$reps" --csv "$out/gl_bench.csv" 2>&1 | tee -a "$log"
grep -q "GL renderer: llvmpipe" "$log" && echo "WARNING: the benchmark ran on llvmpipe, not a GPU" | tee -a "$log"
echo "wrote $out/gl_bench.csv and $log"
