#!/usr/bin/env bash
# Runs scenes/capillary_tube.json over substrate speeds and eta* for one
# direction and writes one JSON per run (dca run --json) into OUT.
#   scripts/experiments/tube_sweep.sh OUT DIRECTION "SPEEDS_M_PER_S" "ETA_STARS" [TAG] [extra dca run args...]
# e.g. scripts/experiments/tube_sweep.sh out/tube advancing "0.13 0.065" "0 0.003" paper --threads 1
set -euo pipefail
out=$1 dir=$2 speeds=$3 etas=$4 tag=${5:-default}
shift 5 || shift $#
dca=${DCA:-build/cli/dca}
mkdir -p "$out"
for eta in $etas; do
  for v in $speeds; do
    f="$out/${tag}_${dir}_v${v}_eta${eta}.json"
    [ -s "$f" ] && { echo "skip $f (exists)"; continue; }
    echo "run $f" >&2
    "$dca" run scenes/capillary_tube.json -q --json --set substrate.speed="$v" \
      --set direction="$dir" --set eta_star="$eta" "$@" > "$f.part" || true
    mv "$f.part" "$f"
  done
done
