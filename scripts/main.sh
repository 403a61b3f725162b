#!/usr/bin/env bash
# The main job: set-up, build, then the quick surface-tension calibration
# (alpha1 -> gamma on the 30 x 30 free droplet). Results: out/surface_tension_quick.json.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build.sh
mkdir -p out
./build/cli/dca calibrate surface-tension --quick --target-gamma 0.28 \
  --out out/surface_tension_quick.json "$@"
