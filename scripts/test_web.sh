#!/usr/bin/env bash
# The web build's tests (after scripts/build.sh and scripts/build_web.sh): the kernels' tests in
# WebAssembly under Node, then the page in headless Chromium against the native CLI's frames.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
node --require ./tests/web/fflate_global.cjs build-web/tests/web_kernels_test.js
ISOCAST_CLI=$PWD/build/bin/isocast node --test tests/web/browser_test.mjs tests/web/webgl2_test.mjs
