#!/usr/bin/env bash
# Why theta_s / theta_d depend on details that should not matter (2026-12-18):
# the smooth kernel cut-off, origin shifts, float, cells_per_radius, a jittered
# start, the drop's starting shape and size, a longer drop run, the gentle start.
# alpha2 = 0.6 alpha1 on the paper's drop; the paper's tube at 20 mm/s advancing.
# One thread per run (two runs side by side on the 2-core machine).
# Usage: DCA=build/cli/dca OUT=/tmp/x docs/results/data/static_macro/arrest/commands.sh
set -u
D=${OUT:-$PWD}
cd "$(dirname "$0")/../../../../.."  # the repository root
dca=${DCA:-build/cli/dca}
L0=2.5e-05
py() { python3 -c "print($1)"; }
# run NAME drop|tube SHIFT_L0 [--set ...]: every block moved by SHIFT_L0 along x
run() {
  local name=$1 kind=$2 f=$3; shift 3
  local sh; sh=$(py "$f*$L0")
  local S O=()
  if [ "$kind" = drop ]; then
    S="scenes/sessile_droplet.json --set alpha2=0.0003252"
    [ "$f" != 0 ] && O=(--set "geometry.blocks.0.origin=[$sh,0]" --set "geometry.blocks.1.origin=[$(py "0.0032125+$sh"),0.00035]")
  else
    S="scenes/capillary_tube.json"
    [ "$f" != 0 ] && O=(--set "geometry.blocks.0.origin=[$sh,0]" --set "geometry.blocks.1.origin=[$(py "0.00145+$sh"),0]"
      --set "geometry.blocks.2.origin=[$(py "0.00025+$sh"),0]" --set "geometry.blocks.3.origin=[$(py "0.00025+$sh"),0.00025]")
  fi
  OMP_NUM_THREADS=1 $dca run $S "${O[@]}" --threads 1 "$@" --json -q > "$D/$name.json"
}
# block W x H cells for the drop, centred on the substrate
blk() { echo --set "geometry.blocks.1.size=[$(py "$1*$L0"),$(py "$2*$L0")]" --set "geometry.blocks.1.origin=[$(py "0.004-$1*$L0/2"),0.00035]"; }
SM=(--set 'kernel.cutoff="smooth"')
J=(--set geometry.jitter=0.1 --set geometry.seed=1)
# (t_tr_s0 and t_tr_s0.37 were run at 2 threads as ../repro/t_base.json and t_shift.json,
# t_rlx_s0 as ../repro/r_tube.json; this directory holds the others)
for f in 0 0.13 0.37 0.61; do run t_tr_s$f tube $f; run t_sm_s$f tube $f "${SM[@]}"; done
run t_sm_float tube 0 "${SM[@]}" --set 'numerics.pair_precision="float"'
for s in 1 2 3 4 5 6 7; do run t_jit$s tube 0 --set geometry.jitter=0.1 --set geometry.seed=$s; done
run t_jit1_s0.37 tube 0.37 "${J[@]}"
run t_jit1_float tube 0 "${J[@]}" --set 'numerics.pair_precision="float"'
run t_jit1_cpr1 tube 0 "${J[@]}" --set numerics.cells_per_radius=1
for f in 0.13 0.37; do run t_rlx_s$f tube $f --set time.relax=0.004; done
run d_sm_s0 drop 0 "${SM[@]}"; run d_sm_s0.37 drop 0.37 "${SM[@]}"
run d_sm_cpr1 drop 0 "${SM[@]}" --set numerics.cells_per_radius=1
run d_sm_float drop 0 "${SM[@]}" --set 'numerics.pair_precision="float"'
run d_tr_long drop 0 --set stop.steady.t_min=0.12
for wh in 126x32 32x126 200x20; do run d_shape$wh drop 0 $(blk ${wh%x*} ${wh#*x}); done
run d_shape126x32_long drop 0 $(blk 126 32) --set stop.steady.t_min=0.12
for n in 45 90; do run d_size$n drop 0 $(blk $n $n); done
for s in 1 2 3; do run d_jit$s drop 0 --set geometry.jitter=0.1 --set geometry.seed=$s; done
run d_jit1_s0.37 drop 0.37 "${J[@]}"
run d_jit1_float drop 0 "${J[@]}" --set 'numerics.pair_precision="float"'
for wh in 126x32 200x20; do run d_shape${wh}_jit1 drop 0 $(blk ${wh%x*} ${wh#*x}) "${J[@]}"; done
JR=("${J[@]}" --set time.relax=0.005)
run d_jr1 drop 0 "${JR[@]}"; run d_jr1_s0.37 drop 0.37 "${JR[@]}"
run d_jr2 drop 0 --set geometry.jitter=0.1 --set geometry.seed=2 --set time.relax=0.005
run d_jr1_float drop 0 "${JR[@]}" --set 'numerics.pair_precision="float"'
run d_shape126x32_jr1 drop 0 $(blk 126 32) "${JR[@]}"
# The tube at rest, started jittered (the shipped scene since this page), for the transfer table
for r in 0.35 0.45 0.6 0.75 0.85; do
  OMP_NUM_THREADS=1 $dca run scenes/capillary_tube.json --threads 1 --set alpha2=$(py "5.42e-4*$r") \
    --set substrate.speed=0 --set time.t_max=0.03 --json -q > "$D/tube_rest_jittered_$r.json"
done
