#!/usr/bin/env bash
# Installs the Debian packages dca needs. Run as root on Debian 12.
# A no-op (no apt-get call at all) when every package is already installed.
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libeigen3-dev libceres-dev libnlopt-cxx-dev
  libsqlite3-dev sqlite3 nlohmann-json3-dev
  catch2 libcli11-dev libbenchmark-dev libomp-dev
  python3 python3-matplotlib
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo="sudo"
  else
    echo "setup: need root to install: ${missing[*]} (run: su -c $0)" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
