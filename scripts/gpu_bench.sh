#!/usr/bin/env bash
# The benchmark suite on a GPU, through the GPU bundle: makes gpu-bundle/ (scripts/gpu_bundle.sh:
# the Release binary, the GL parity tests, their libraries, the data) and runs its run.sh here:
# the machine, the GL renderer, the GL parity tests, then `isocast bench` with
# bench/manifests/gpu.json on --backend gl and the same frames on --backend cpu. Writes the
# summary (Table 1 for both), the CSVs, the logs and bench.tar.gz to $OUT if set, else to
# out/gpu_bench/.
#
# This needs our build here. A GPU machine without our dependencies (a CUDA image, no network)
# takes the bundle instead: make it here, carry gpu-bundle/ there and run
# `OUT=DIR bash gpu-bundle/run.sh [--quick]` (docs/benchmarks.md, "Running on a GPU machine").
#
#   scripts/gpu_bench.sh [--build-dir DIR] [--no-bundle] [run.sh options: --quick, --no-tests, ...]
#
# --build-dir DIR: make the bundle from this Release build (default: build build-gpu/);
# --no-bundle: run the gpu-bundle/ already there, as it is.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bundle_args=() run_args=() make=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) bundle_args+=(--build-dir "$2"); shift 2 ;;
    --no-bundle) make=0; shift ;;
    -h|--help) sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) run_args+=("$1"); shift ;;
  esac
done
bundle=$PWD/gpu-bundle
if [[ $make == 1 ]]; then
  bundle=$(scripts/gpu_bundle.sh "${bundle_args[@]}" | tee /dev/stderr | tail -1)
fi
[[ -f $bundle/run.sh ]] || { echo "gpu_bench.sh: no $bundle/run.sh (scripts/gpu_bundle.sh)" >&2; exit 1; }
export OUT=${OUT:-$PWD/out/gpu_bench}
exec bash "$bundle/run.sh" "${run_args[@]}"
