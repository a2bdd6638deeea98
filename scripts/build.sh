#!/usr/bin/env bash
# Configures and builds isocast into build/ (Release, warnings as errors); incremental on re-runs.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DISOCAST_WERROR=ON
cmake --build build -j2
