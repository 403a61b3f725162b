#!/usr/bin/env bash
# the tube's origin-shift test with the kernel cut a hair inside 9 L0 (no lattice pair on the cut-off)
D=${OUT:-$PWD}  # where the JSON goes
cd "$(dirname "$0")/../../../../.."  # the repository root
dca=${DCA:-build/cli/dca}
sh=9.25e-06
K="--set kernel.cutoff_over_h=2.995"
T="scenes/capillary_tube.json"
$dca run $T $K --json -q > $D/tk_base.json
$dca run $T $K --set "geometry.blocks.0.origin=[$sh,0]" --set "geometry.blocks.1.origin=[0.00145925,0]" \
  --set "geometry.blocks.2.origin=[0.00025925,0]" --set "geometry.blocks.3.origin=[0.00025925,0.00025]" --json -q > $D/tk_shift.json
