#!/usr/bin/env bash
# Configures and builds into build/ (Release by default; BUILD_TYPE, BUILD_DIR and
# CMAKE_ARGS override; TARGETS builds only those targets).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
build_dir=${BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" ${CMAKE_ARGS:-} >/dev/null
cmake --build "$build_dir" -j "$(nproc)" ${TARGETS:+--target $TARGETS}
