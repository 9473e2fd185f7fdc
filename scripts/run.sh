#!/usr/bin/env bash
# The main job: build (Release) and solve the 6R loop with 16 real solutions.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/tools/constraint solve data/mechanisms/6r-16-solutions.json "$@"
