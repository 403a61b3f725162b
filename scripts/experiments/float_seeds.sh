#!/usr/bin/env bash
# The float pair loops' error on the tube's theta_d over several seeds
# (docs/results/speed_vs_error.md, "2026-12-24: the float lever over seeds"):
# 130 mm/s, advancing and receding, seeds 1-4, double and float. One thread
# per run, two lanes in parallel; results in OUT.
#   scripts/experiments/float_seeds.sh OUT
set -euo pipefail
out=$1
dca=${DCA:-build/cli/dca}
mkdir -p "$out"
T="scenes/capillary_tube.json -q --json --threads 1 --set substrate.speed=0.13"
lane() {
  local dir=$1
  for seed in 1 2 3 4; do
    for p in double float; do
      $dca run $T --set direction=$dir --set geometry.seed=$seed \
        --set numerics.pair_precision=$p > "$out/${dir}_${p}_seed$seed.json"
    done
  done
}
lane advancing &
lane receding &
wait
