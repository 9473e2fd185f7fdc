#!/usr/bin/env bash
# Builds (Release, warnings as errors) and runs the whole test suite with ctest. Then
# builds the fast tests (ctest label "fast": all but tests/cases and the command-line
# tests) again with AddressSanitizer and UndefinedBehaviorSanitizer into build-asan/ and
# runs them under the sanitizers.
# SANITIZE=0 skips that second pass; so does a CMAKE_ARGS that already sanitizes.
set -euo pipefail
cd "$(dirname "$0")/.."
CMAKE_ARGS="-DCONSTRAINT_WARNINGS_AS_ERRORS=ON ${CMAKE_ARGS:-}" bash scripts/build.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "$(nproc)" --timeout 900
case "${SANITIZE:-1} ${CMAKE_ARGS:-}" in
  0\ * | *CONSTRAINT_SANITIZE=ON*) exit 0 ;;
esac
asan_dir=${ASAN_BUILD_DIR:-build-asan}
# Debug (assertions on) at -O1 with line tables only, to keep the build short.
BUILD_DIR=$asan_dir BUILD_TYPE=Debug TARGETS="constraint_tests c_api_test c_api_coupling_test c_api_compound_test" CMAKE_ARGS="\
  -DCONSTRAINT_WARNINGS_AS_ERRORS=ON -DCONSTRAINT_SANITIZE=ON -DCMAKE_CXX_FLAGS=-O1 \
  -DCMAKE_C_FLAGS=-O1 -DCMAKE_CXX_FLAGS_DEBUG=-g1 -DCMAKE_C_FLAGS_DEBUG=-g1 \
  -DCONSTRAINT_BUILD_TOOLS=OFF -DCONSTRAINT_BUILD_EXAMPLES=OFF -DCONSTRAINT_BUILD_BENCH=OFF \
  ${CMAKE_ARGS:-}" bash scripts/build.sh
ctest --test-dir "$asan_dir" -L fast --output-on-failure -j "$(nproc)" --timeout 900
