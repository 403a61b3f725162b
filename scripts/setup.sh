#!/usr/bin/env bash
# Installs the Debian packages dca needs. Run as root on Debian 12.
# A no-op (no apt-get call at all) when every package is already installed.
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  # A compiler cache for scripts/build.sh and the sanitizer build: a rebuild of
  # an unchanged file (another clone of the same commit, as CI's) is a lookup.
  ccache
  libeigen3-dev libceres-dev libnlopt-cxx-dev
  libsqlite3-dev sqlite3 nlohmann-json3-dev
  catch2 libcli11-dev libbenchmark-dev libomp-dev
  python3 python3-matplotlib
  # The Python module (cli/python) and its tests: pybind11, the interpreter's
  # headers, numpy and pandas; pytest; the example notebook's headless runner.
  pybind11-dev python3-dev python3-numpy python3-pandas python3-pytest
  python3-nbclient python3-nbformat python3-ipykernel
  # Style checks (scripts/lint.sh): C++ formatting and the reports' Python.
  clang-format python3-flake8
  # The sanitizer build and the fuzz targets (scripts/sanitize.sh): clang with
  # OpenMP (libomp-dev), the ASan/UBSan/libFuzzer runtimes, llvm-symbolizer.
  clang libclang-rt-14-dev llvm
  # Distributed studies (mpirun -n P dca study) and their tests.
  libopenmpi-dev openmpi-bin
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Optional: Debian's Chromium, for the report's headless browser check
# (reports/browser_check.sh). Without it that one test is skipped.
optional=(chromium)
missing_optional=()
for p in "${optional[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing_optional+=("$p")
done
if [ ${#missing[@]} -eq 0 ] && [ ${#missing_optional[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
echo "setup: installing ${missing[*]} ${missing_optional[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo="sudo"
  elif [ ${#missing[@]} -eq 0 ]; then
    echo "setup: not root: skipping optional ${missing_optional[*]} (the browser check will be skipped)" >&2
    exit 0
  else
    echo "setup: need root to install: ${missing[*]} (run: su -c $0)" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
if [ ${#missing[@]} -gt 0 ]; then
  $sudo apt-get update -q
else
  $sudo apt-get update -q || true
fi
if [ ${#missing[@]} -gt 0 ]; then
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
if [ ${#missing_optional[@]} -gt 0 ]; then
  $sudo apt-get install -y -q --no-install-recommends "${missing_optional[@]}" ||
    echo "setup: could not install ${missing_optional[*]} (optional: the browser check will be skipped)" >&2
fi
