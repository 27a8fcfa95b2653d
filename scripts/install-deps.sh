#!/usr/bin/env bash
# Installs the Debian 12 packages trochlea needs to build and test. Idempotent; run as root.
set -euo pipefail
packages=(build-essential cmake git pkg-config
  libsimbody-dev libeigen3-dev libassimp-dev libembree-dev libboost-program-options-dev
  libyaml-cpp-dev libtinyxml2-dev libtbb-dev libgtest-dev libbenchmark-dev
  librsvg2-bin)  # rsvg-convert: PNG copies of the study figures (scripts/run-default.sh)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all packages present"
fi
