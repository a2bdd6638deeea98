#!/usr/bin/env bash
# Installs deps, fetches the real data (so the real-data tests run), builds, runs the tests
# (docs.commands among them: the documented commands) and the demo;
# builds the web target and runs its tests (Node, headless Chromium); then the same suite under
# ASan + UBSan and each reader's fuzzer for a bounded time.
# ISOCAST_FUZZ_SECONDS (default 30) is the time per fuzzer; 0 skips the fuzzers.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
step() { # name, command...: runs it and says how long it took
  local name=$1 start=$SECONDS
  shift
  "$@"
  echo "test.sh: $name took $((SECONDS - start)) s"
}
step install_deps scripts/install_deps.sh
step fetch_data scripts/fetch_data.sh
step build scripts/build.sh
step ctest ctest --test-dir build --output-on-failure -j2
step demo scripts/demo.sh  # the README's first command, to its table (adds only its renders)
step web_build nice -n 10 scripts/build_web.sh
step web_tests scripts/test_web.sh
step sanitizers scripts/test_sanitizers.sh
fuzz_seconds=${ISOCAST_FUZZ_SECONDS:-30}
if [[ $fuzz_seconds -gt 0 ]]; then
  step fuzzers scripts/fuzz.sh "$fuzz_seconds"
fi
