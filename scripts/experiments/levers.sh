#!/usr/bin/env bash
# Speed levers against their error (docs/results/speed_vs_error.md):
# each run is the scene with one lever changed; `ref_*` / `drop_ref` are the
# references. One thread per run, two lanes in parallel; results in OUT.
#   scripts/experiments/levers.sh OUT
set -euo pipefail
out=$1
dca=${DCA:-build/cli/dca}
mkdir -p "$out"
T="scenes/capillary_tube.json -q --json --threads 1"
F="scenes/free_droplet.json -q --json --threads 1"
lane1() {
  $dca run $T --set substrate.speed=0.13 --set direction=advancing > "$out/ref_adv_130.json"
  $dca run $T --set substrate.speed=0.13 --set direction=advancing --set numerics.pair_precision=float > "$out/float_adv_130.json"
  $dca run $T --set substrate.speed=0.02 --set direction=advancing > "$out/ref_adv_20.json"
  $dca run $T --set substrate.speed=0.02 --set direction=advancing --set numerics.mass_scaling=4 > "$out/mass4_adv_20.json"
}
lane2() {
  $dca run $T --set substrate.speed=0.13 --set direction=receding > "$out/ref_rec_130.json"
  $dca run $T --set substrate.speed=0.13 --set direction=receding --set numerics.pair_precision=float > "$out/float_rec_130.json"
  $dca run $T --set substrate.speed=0.02 --set direction=advancing --set probes.tube.stop_stderr=0.3 > "$out/steady_adv_20.json"
  $dca run $F > "$out/drop_ref.json"
  $dca run $F --set numerics.pair_precision=float > "$out/drop_float.json"
  $dca run $F --set kernel.cutoff_over_h=2.5 > "$out/drop_cut25.json"
  $dca run $F --set kernel.cutoff_over_h=2.5 --set forces.pair_force.cutoff_over_h=2.5 > "$out/drop_cut25_law.json"
  $dca run $F --set time.cfl_sound=0.4 --set time.cfl_force=0.4 > "$out/drop_cfl04.json"
  $dca run scenes/free_droplet_quick.json -q --json --threads 1 > "$out/drop_L50.json"
}
lane1 & lane2 & wait
