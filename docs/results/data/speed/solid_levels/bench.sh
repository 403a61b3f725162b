#!/bin/bash
# The tube's step before and after the per-particle split of the solid-only
# forms (docs/results/speed.md, "2026-12-24: the solid-only forms per particle").
# BASE and NEW are two dca binaries; they alternate within one run.
# usage: BASE=... NEW=... bash bench.sh > bench.txt
for rep in 1 2; do
  for E in 0 0.003; do
    for B in "$BASE" "$NEW"; do
      echo "# $B eta_star=$E rep=$rep"
      "$B" bench --scene tube --sizes 7000 --threads-list 1 2 --repeats 5 \
        --set forces.interfacial_viscosity.eta_star=$E -q
    done
  done
done
