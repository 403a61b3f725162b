#!/bin/bash
# The step before and after the x-sorted rows (docs/results/speed.md,
# "2026-12-24 (later): each particle's candidates by two pointers").
# BASE = dca at 23d3250 (the per-particle split), NEW = dca at a2986c4;
# they alternate within one run.
# usage: BASE=... NEW=... bash bench.sh > bench.txt
for B in "$BASE" "$NEW" "$BASE" "$NEW"; do
  echo "# $B"
  "$B" bench --scene all --sizes 7000 --threads-list 1 --repeats 5 -q
done
