#!/usr/bin/env bash
# The main job: set-up, build, then the quick calibrations: alpha1 -> gamma on the
# 30 x 30 free droplet, then alpha2 -> theta_s on the quick sessile droplet with the
# alpha1 found for gamma = 0.28 N/m. Results: out/surface_tension_quick.json,
# out/contact_angle_quick.json.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build.sh
mkdir -p out
./build/cli/dca calibrate surface-tension --quick --target-gamma 0.28 \
  --out out/surface_tension_quick.json
./build/cli/dca calibrate contact-angle --quick --target-theta 65 \
  --alpha1-from out/surface_tension_quick.json --out out/contact_angle_quick.json
