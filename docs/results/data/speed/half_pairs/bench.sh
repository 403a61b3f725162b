#!/bin/bash
# The step before and after the pair loops took each pair once
# (docs/results/speed.md, "2026-12-24 (evening): each pair once").
# BASE = dca at 4f3c009, NEW = dca at fe6808a; they alternate within one run.
# usage: BASE=... NEW=... bash bench.sh > bench.txt
for B in "$BASE" "$NEW" "$BASE" "$NEW"; do
  echo "# $B"
  "$B" bench --scene all --sizes 7000 --threads-list 1,2 --repeats 3 -q
done
# The targets: 2 threads, 1e4 to 1e6 particles, double and float.
for P in double float; do
  for B in "$BASE" "$NEW"; do
    echo "# $B $P"
    "$B" bench --scene all --sizes 1e4,1e5,1e6 --threads-list 2 --repeats 3 --precision $P -q
  done
done
