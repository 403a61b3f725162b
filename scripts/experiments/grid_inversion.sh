#!/bin/bash
# The inversion over zeta and the slip length of the friction configuration
# (docs/results/contact_line_friction.md, 2026-12-24): the grid (slip 0 and
# 100 um at zeta 0, 0.6, 1.2 Pa s), its fits, the self-test curve simulated
# off the grid (zeta 0.9, slip 50 um) as a lab file with both directions, and
# the inversions of it and of the shipped advancing curves.
#
# Usage: grid_inversion.sh [GRID_STORE [SELFTEST_STORE [OUT_DIR]]]   (dca on PATH, or DCA=...)
set -euo pipefail
R=$(cd "$(dirname "$0")/../.." && pwd)
DCA=${DCA:-dca}
DB=${1:-grid.db}
ST=${2:-selftest_grid.db}
OUT=${3:-grid_out}
mkdir -p "$OUT"
P=$R/studies/presets
G=tube_friction_fig8_12,tube_friction_slip_grid

"$DCA" study "$P/tube_friction_fig8_12.json" --db "$DB" --threads 1 -q
"$DCA" study "$P/tube_friction_slip_grid.json" --db "$DB" --threads 1 -q
"$DCA" study "$P/tube_friction_selftest_grid.json" --db "$ST" --threads 1 -q
for s in tube_friction_fig8_12 tube_friction_slip_grid; do
  "$DCA" fit --db "$DB" --study "$s" --form normalised --theta-s-adv 69.53 --theta-s-rec 69.53 \
    > "$OUT/fit_$s.txt"
done
python3 "$R/scripts/experiments/runs_to_lab.py" "$ST" tube_friction_selftest_grid "$OUT/selftest_both.csv"

"$DCA" invert --target "$OUT/selftest_both.csv" --db "$DB" --study "$G" \
  --param zeta,slip_length --direction both > "$OUT/invert_selftest_both.txt"
"$DCA" invert --target "$OUT/selftest_both.csv" --db "$DB" --study "$G" \
  --param zeta,slip_length --direction advancing > "$OUT/invert_selftest_advancing.txt"
for lab in jiang bracke; do
  "$DCA" invert --target "$R/studies/examples/${lab}_advancing.csv" --db "$DB" --study "$G" \
    --param zeta,slip_length > "$OUT/invert_${lab}_grid.txt"
  "$DCA" invert --target "$R/studies/examples/${lab}_advancing.csv" --db "$DB" \
    --study tube_friction_fig8_12 --param zeta > "$OUT/invert_${lab}_zeta.txt"
done
# The report's inversion figure shows the latest inversion: the self-test, both directions.
"$DCA" invert --target "$OUT/selftest_both.csv" --db "$DB" --study "$G" \
  --param zeta,slip_length --direction both --json > "$OUT/invert_selftest_both.json"
"$DCA" report --db "$DB" --out "$OUT/report"
