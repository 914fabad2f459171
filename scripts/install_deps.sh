#!/usr/bin/env bash
# Installs the Debian packages csph needs (design.md section 3), only those that are missing.
set -euo pipefail
pkgs=(build-essential cmake git libopenmpi-dev openmpi-bin libhdf5-openmpi-dev
      libtomlplusplus-dev libcli11-dev libfmt-dev libspdlog-dev nlohmann-json3-dev
      libgtest-dev libgmock-dev libbenchmark-dev clang-format
      python3-matplotlib python3-numpy python3-h5py)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
