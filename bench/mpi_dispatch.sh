#!/usr/bin/env bash
# Distributed studies, measured (docs/usage.md, "Distributed studies (MPI)"):
#  1. the quick suite (studies/presets/quick.json, 17 runs) locally and on
#     mpirun -n 2 and -n 3 (1 and 2 worker ranks), each into a fresh store;
#  2. the dispatch overhead per run: studies of N tiny runs (12 x 12 droplet,
#     0.2 ms simulated, a few ms each) with N = 20 and 80, locally one at a time
#     and on one worker rank (mpirun -n 2), REPEATS times; the per-run cost is
#     the slope (T80 - T20) / 60, which leaves out mpirun's start-up, and the
#     overhead is the MPI slope minus the local one (medians).
# Usage: bench/mpi_dispatch.sh [BUILD_DIR] (default build); QUICK=0 skips part 1.
set -euo pipefail
cd "$(dirname "$0")/.."
dca=${1:-build}/cli/dca
repeats=${REPEATS:-5}
root=()
[ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
mpirun_=(mpirun --oversubscribe "${root[@]}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

secs() { # command... -> wall seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc
}

if [ "${QUICK:-1}" = 1 ]; then
  echo "quick suite (17 runs), wall seconds:"
  echo "  local (default parallelism): $(secs "$dca" study studies/presets/quick.json --db "$work/q0.db" -q)"
  echo "  mpirun -n 2 (1 worker):      $(secs "${mpirun_[@]}" -n 2 "$dca" study studies/presets/quick.json --db "$work/q2.db" -q)"
  echo "  mpirun -n 3 (2 workers):     $(secs "${mpirun_[@]}" -n 3 "$dca" study studies/presets/quick.json --db "$work/q3.db" -q)"
fi

tiny() { # N -> spec file of N tiny runs
  /usr/bin/python3 - "$1" "$PWD/scenes/free_droplet_quick.json" <<'EOF'
import json, sys
n, scene = int(sys.argv[1]), sys.argv[2]
print(json.dumps({"name": f"tiny{n}", "scene": scene,
                  "set": {"geometry.blocks": [{"phase": "liquid", "cells": [12, 12]}],
                          "time.t_max": 0.0002},
                  "stop": {"steady": None},
                  "vary": [{"param": "geometry.seed", "values": list(range(1, n + 1))},
                           {"param": "geometry.jitter", "values": [0.01]}]}))
EOF
}
tiny 20 >"$work/t20.json"
tiny 80 >"$work/t80.json"
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
l20=() l80=() m20=() m80=()
for r in $(seq "$repeats"); do
  rm -f "$work"/t*.db
  l20+=("$(secs "$dca" study "$work/t20.json" --db "$work/tl20.db" --jobs 1 --threads 1 -q)")
  l80+=("$(secs "$dca" study "$work/t80.json" --db "$work/tl80.db" --jobs 1 --threads 1 -q)")
  m20+=("$(secs "${mpirun_[@]}" -n 2 "$dca" study "$work/t20.json" --db "$work/tm20.db" --threads 1 -q)")
  m80+=("$(secs "${mpirun_[@]}" -n 2 "$dca" study "$work/t80.json" --db "$work/tm80.db" --threads 1 -q)")
done
L20=$(printf '%s\n' "${l20[@]}" | median) L80=$(printf '%s\n' "${l80[@]}" | median)
M20=$(printf '%s\n' "${m20[@]}" | median) M80=$(printf '%s\n' "${m80[@]}" | median)
echo "tiny runs, median of $repeats, wall seconds: local N=20 $L20, N=80 $L80; mpirun -n 2 N=20 $M20, N=80 $M80"
echo "per run: local $(echo "($L80 - $L20) * 1000 / 60" | bc -l | cut -c1-6) ms, MPI $(echo "($M80 - $M20) * 1000 / 60" | bc -l | cut -c1-6) ms;" \
  "dispatch overhead $(echo "(($M80 - $M20) - ($L80 - $L20)) * 1000 / 60" | bc -l | cut -c1-6) ms per run;" \
  "mpirun start-up and MPI_Init about $(echo "$M20 - $L20 - 20 * (($M80 - $M20) - ($L80 - $L20)) / 60" | bc -l | cut -c1-5) s"
