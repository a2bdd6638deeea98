#!/usr/bin/env bash
# Builds the web target (scripts/build_web.sh) and serves the page (web/) on 127.0.0.1 with the
# COOP/COEP headers, so that it runs multi-threaded; prints the address. `scripts/web.sh [PORT]`.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
nice -n 10 scripts/build_web.sh
exec node web/serve.mjs "${1:-8080}"
