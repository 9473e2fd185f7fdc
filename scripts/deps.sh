#!/usr/bin/env bash
# Installs the Debian packages the build needs, when they are missing (apt-get).
set -euo pipefail
packages=(build-essential cmake libeigen3-dev libboost-dev libboost-graph-dev libcgal-dev
          nlohmann-json3-dev libcli11-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev libtbb-dev coinor-libclp-dev
          libplplot-dev plplot-driver-cairo
          libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
          libocct-visualization-dev libocct-ocaf-dev libocct-data-exchange-dev
          pybind11-dev python3-dev python3-numpy python3-pytest)
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
