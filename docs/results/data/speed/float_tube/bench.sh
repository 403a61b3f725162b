#!/bin/bash
# Float against double pair loops on the paper's tube (eta* = 0.003), alternating.
# usage: DCA=build/cli/dca bash bench.sh > bench.txt
for rep in 1 2; do
  for P in double float; do
    echo "# $P rep=$rep"
    "$DCA" bench --scene tube --sizes 7000 --threads-list 1 --repeats 3 --min-time 0.2 --precision $P -q
  done
done
