#!/usr/bin/env bash
# Installs deps, fetches the real data (so the real-data tests run), builds, runs the tests.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/install_deps.sh
scripts/fetch_data.sh
scripts/build.sh
ctest --test-dir build --output-on-failure -j2
