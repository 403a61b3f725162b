#!/usr/bin/env bash
# theta_s / theta_d under changes that should not matter: origin shift 0.37 L0,
# cells_per_radius 1, float pair loops (paper drop at 0.6 alpha1; tube 20 mm/s advancing)
D=${OUT:-$PWD}  # where the JSON goes
cd "$(dirname "$0")/../../../../.."  # the repository root
dca=${DCA:-build/cli/dca}
A2=0.0003252
S="scenes/sessile_droplet.json --set alpha2=$A2"
sh=9.25e-06
$dca run $S --json -q > $D/s_base.json
$dca run $S --set "geometry.blocks.0.origin=[$sh,0]" --set "geometry.blocks.1.origin=[0.00322175,0.00035]" --json -q > $D/s_shift.json
$dca run $S --set numerics.cells_per_radius=1 --json -q > $D/s_cpr1.json
$dca run $S --set numerics.pair_precision='"float"' --json -q > $D/s_float.json
T="scenes/capillary_tube.json"
$dca run $T --json -q > $D/t_base.json
$dca run $T --set "geometry.blocks.0.origin=[$sh,0]" --set "geometry.blocks.1.origin=[0.00145925,0]" \
  --set "geometry.blocks.2.origin=[0.00025925,0]" --set "geometry.blocks.3.origin=[0.00025925,0.00025]" --json -q > $D/t_shift.json
$dca run $T --set numerics.cells_per_radius=1 --json -q > $D/t_cpr1.json
$dca run $T --set numerics.pair_precision='"float"' --json -q > $D/t_float.json
# resolution: the coarse scene's drop at 50 and 25 um at 0.6 alpha1
for L0 in 5e-05 2.5e-05; do
  $dca run scenes/sessile_droplet_coarse.json --set alpha2=$A2 --set resolution.L0=$L0 --json -q > $D/res_$L0.json
done
$dca run scenes/sessile_droplet_coarse.json --set alpha2=$A2 --set resolution.L0=1.25e-05 --json -q > $D/res_1.25e-05.json
