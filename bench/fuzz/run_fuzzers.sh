#!/usr/bin/env bash
# Builds the libFuzzer targets of the file readers with clang into build-fuzz/ (ASan,
# UBSan, libFuzzer) and runs each for RUNS inputs (default 10^6), seeded from data/,
# printing how many inputs each ran. A finding (crash, sanitizer report, hang > 1 s,
# uncaught exception, bad error message) stops that fuzzer; its input is left in
# build-fuzz/fuzz/<target>/ (crash-*, timeout-*) and the script exits non-zero.
# RUNS, BUILD_DIR, JOBS (build jobs, default 2) and FUZZERS (names) override.
# A bench target, not part of the test suite.
set -euo pipefail
cd "$(dirname "$0")/../.."
build_dir=${BUILD_DIR:-build-fuzz}
runs=${RUNS:-1000000}
CC=clang CXX=clang++ cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCONSTRAINT_BUILD_FUZZERS=ON -DCONSTRAINT_BUILD_TESTS=OFF -DCONSTRAINT_BUILD_EXAMPLES=OFF \
  -DCONSTRAINT_BUILD_BENCH=OFF -DCONSTRAINT_BUILD_TOOLS=OFF -DCONSTRAINT_WITH_CLP=OFF \
  ${CMAKE_ARGS:-} >/dev/null
fuzzers=${FUZZERS:-mechanism_file_fuzzer asmt_fuzzer step_joint_file_fuzzer}
targets=()
for f in $fuzzers; do
  if [ -d "$build_dir/bench/fuzz/CMakeFiles/$f.dir" ]; then
    targets+=("$f")
  else
    echo "$f: not configured (the STEP plugin needs OpenCASCADE); skipped"
  fi
done
cmake --build "$build_dir" -j "${JOBS:-2}" --target "${targets[@]}"

seed() {  # seed DIR FILES...: the seed corpus, rebuilt on every run
  local dir=$1 file
  shift
  rm -rf "$dir" && mkdir -p "$dir"
  for file in "$@"; do
    # Inputs beyond the TimeSeries (which the .asmt reader ignores) only slow the fuzzer.
    sed '/^TimeSeries/,$d' "$file" >"$dir/$(basename "$file")"
  done
}

status=0
for f in "${targets[@]}"; do
  work=$build_dir/fuzz/$f
  mkdir -p "$work/corpus"
  case $f in
    mechanism_file_fuzzer)
      seed "$work/seeds" data/mechanisms/*.json data/assemblies/*.json
      options=(-dict=bench/fuzz/json.dict -max_len=8192) ;;
    asmt_fuzzer)
      seed "$work/seeds" data/asmt/*.asmt
      options=(-dict=bench/fuzz/asmt.dict -max_len=16384) ;;
    step_joint_file_fuzzer)
      seed "$work/seeds" bench/fuzz/seeds/step_joints/*.json
      options=(-dict=bench/fuzz/json.dict -max_len=4096) ;;
  esac
  log=$work/log.txt
  echo "$f: $runs inputs (log: $log)"
  total=0
  : >"$log"
  while [ "$total" -lt "$runs" ]; do
    rm -f "$work"/timeout-*
    set +e
    LSAN_OPTIONS=suppressions=bench/fuzz/lsan.supp:print_suppressions=0 \
      "$build_dir/bench/fuzz/$f" "${options[@]}" -runs=$((runs - total)) -timeout=1 \
      -rss_limit_mb=2560 -print_final_stats=1 -artifact_prefix="$work/" \
      "$work/corpus" "$work/seeds" >>"$log" 2>&1
    rc=$?
    set -e
    executed=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    total=$((total + ${executed:-0}))
    [ "$rc" -eq 0 ] && break
    # On a busy machine a fast input can miss the 1 s deadline: a timeout counts only if
    # the input alone takes over 1 s again; otherwise fuzzing goes on from the corpus.
    timeout_input=
    for t in "$work"/timeout-*; do [ -e "$t" ] && timeout_input=$t; done
    if [ -n "$timeout_input" ] && LSAN_OPTIONS=suppressions=bench/fuzz/lsan.supp \
        "$build_dir/bench/fuzz/$f" -timeout=1 "$timeout_input" >>"$log" 2>&1; then
      echo "$f: $timeout_input: over 1 s once, not alone (a busy machine); going on"
      mv "$timeout_input" "$timeout_input.not-reproduced"
      continue
    fi
    break
  done
  if [ "$rc" -eq 0 ]; then
    echo "$f: ran $total inputs, no finding"
  else
    status=1
    echo "$f: FINDING after $total inputs (exit $rc):"
    grep -a -m 5 -E "FINDING|ERROR: |runtime error|deadly signal|uncaught|Test unit written" "$log" || tail -20 "$log"
  fi
done
exit $status
