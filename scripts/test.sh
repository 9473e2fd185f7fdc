#!/usr/bin/env bash
# Builds (Release, warnings as errors) and runs the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
CMAKE_ARGS="-DCONSTRAINT_WARNINGS_AS_ERRORS=ON ${CMAKE_ARGS:-}" bash scripts/build.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "$(nproc)" --timeout 900
