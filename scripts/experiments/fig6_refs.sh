#!/usr/bin/env bash
# Literal reference runs for the fast Fig. 6 study (scripts/experiments/fig6_fast.sh): the
# capillary tube in double, no steady stop, stable samples after 0.3 mm of
# travel, at the four run speeds; travel shortened below 20 mm/s (0.6 mm, and
# 0.45 mm at 1.62 mm/s) to fit in minutes. Two lanes, one thread each.
#   scripts/experiments/fig6_refs.sh OUT
set -euo pipefail
out=$1
sweep() { scripts/experiments/tube_sweep.sh "$out" "$@" --threads 1; }
(sweep advancing "0.02" "0 0.003" ref
 sweep advancing "0.00866" "0 0.003" ref --set substrate.travel=6e-4
 sweep advancing "0.00375" "0 0.003" ref --set substrate.travel=6e-4
 sweep advancing "0.00162" "0.003" ref --set substrate.travel=4.5e-4) &
(sweep receding "0.02" "0 0.003" ref
 sweep receding "0.00866" "0 0.003" ref --set substrate.travel=6e-4
 sweep receding "0.00375" "0 0.003" ref --set substrate.travel=6e-4
 sweep receding "0.00162" "0.003" ref --set substrate.travel=4.5e-4) &
wait
