#!/usr/bin/env bash
# Builds the WebAssembly module of the page (bindings/web/) into build-web/ with Debian's
# emscripten, and installs the page's npm packages (web/package-lock.json). Incremental.
# emscripten's cache (EM_CACHE) is build-web/em-cache: links to the libc, libc++ and embind
# variants that Debian's package ships prebuilt in its own, read-only cache, and anything else
# emscripten builds on first use, so that a clean build compiles none of them.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export EM_CACHE=$PWD/build-web/em-cache
export EM_FROZEN_CACHE=  # Debian's config freezes its own cache in /usr/share; ours is writable
# emscripten's JavaScript passes need node-acorn, which Debian installs where its own node looks
# (/usr/share/nodejs) and another node (NodeSource's) does not.
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}
if [[ ! -e $EM_CACHE/sysroot_install.stamp ]]; then
  mkdir -p "$EM_CACHE"
  cp -as /usr/share/emscripten/cache/. "$EM_CACHE"/
  rm -f "$EM_CACHE"/cache.lock
fi
[[ -d web/node_modules ]] && [[ web/node_modules/.package-lock.json -nt web/package-lock.json ]] ||
  (cd web && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund)
[[ -f build-web/CMakeCache.txt ]] ||
  emcmake cmake -S . -B build-web -DISOCAST_WEB=ON -DCMAKE_BUILD_TYPE=Release -DISOCAST_WERROR=ON
cmake --build build-web -j2
