#!/usr/bin/env bash
# The main job: set-up, build, then the quick study (studies/presets/quick.json):
# the quick surface-tension calibration (alpha1 -> gamma, 30 x 30 free droplet),
# the quick contact-angle calibration with that alpha1, and a short eta* x speed
# sweep in the capillary tube with the calibrated alpha1, alpha2 and gamma, all
# into one SQLite store, out/quick.db. A rerun reuses the stored runs.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build.sh
mkdir -p out
./build/cli/dca study studies/presets/quick.json --db out/quick.db
