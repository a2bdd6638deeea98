#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) into build-fuzz and runs each for a
# bounded time from its seed corpus (fuzz/corpus/<reader>/). Exits non-zero on the first crash,
# leak, sanitizer report or timeout; the finding is left as build-fuzz/findings/<reader>/crash-*
# (keep it as tests/data/regressions/<reader>-<what>.<ext> with a test once fixed).
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET (default 60)] [READER...]; FUZZ_JOBS readers run at
# once (default: one per core).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds=${1:-60}
shift || true
readers=("$@")
[[ ${#readers[@]} -gt 0 ]] || readers=(nrrd metaimage nifti dicom raw)

CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DISOCAST_BUILD_FUZZERS=ON -DISOCAST_BUILD_TESTS=OFF -DISOCAST_WITH_GL=OFF \
  -DISOCAST_BUILD_PYTHON=OFF -DISOCAST_WERROR=ON >/dev/null
cmake --build build-fuzz -j"${FUZZ_BUILD_JOBS:-2}" --target "${readers[@]/#/fuzz_}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0}
# In CI the runs are reproducible: a fixed seed and a fixed number of runs, so a submission's CI
# does not fail on a finding that chance brought up this time. By hand: random seeds, for time.
repeat=()
[[ ${CI:-} == true ]] && repeat=(-seed=1 -runs=$((seconds * 1500)))
# One reader per core at a time (FUZZ_JOBS), each for its own bounded time.
fuzz_one() { # reader: runs it, prints its result line; non-zero on a finding
  local r=$1 work=build-fuzz/findings/$1 start
  mkdir -p "$work" build-fuzz/corpus/$r
  # New inputs go to build-fuzz/corpus (not the checked-in seeds); both are read.
  start=$(date +%s)
  if ! (cd "$work" && TMPDIR=$PWD "../../fuzz/fuzz_$r" -max_total_time="$seconds" "${repeat[@]}" -timeout=10 \
      -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
      ../../corpus/$r ../../../fuzz/corpus/$r >log.txt 2>&1); then
    tail -n 60 "$work/log.txt"
    echo "fuzz: $r FAILED after $(($(date +%s) - start))s; inputs: $(ls "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-* 2>/dev/null | tr '\n' ' ')"
    return 1
  fi
  local execs
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log.txt" | grep -o '[0-9]*$' | tail -n 1 || true)
  echo "fuzz: $r ok: ${execs:-?} runs in $(($(date +%s) - start))s, corpus $(ls build-fuzz/corpus/$r | wc -l) files"
}
jobs_max=${FUZZ_JOBS:-$(nproc)}
status=0
running=0
for r in "${readers[@]}"; do
  if [[ $running -ge $jobs_max ]]; then
    wait -n || status=1
    running=$((running - 1))
  fi
  echo "fuzz: $r for ${seconds}s"
  fuzz_one "$r" &
  running=$((running + 1))
done
while [[ $running -gt 0 ]]; do
  wait -n || status=1
  running=$((running - 1))
done
exit $status
