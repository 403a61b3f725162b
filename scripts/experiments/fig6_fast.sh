#!/usr/bin/env bash
# The paper's Fig. 6 study (theta_d against substrate speed, 12 speeds from
# 0.002 to 20 mm/s, advancing and receding, eta* in {0, 0.003} Pa s) with dca's
# study-level speed levers (docs/results/speed_vs_error.md):
#   - speeds at or above FLOOR run in the capillary tube with the pair loops in
#     float, the steady stop (theta_d standard error < STOP_SE deg, no drift)
#     and stable samples from SKIP m of travel on (0.3 mm, as the literal runs);
#   - speeds below FLOOR take the FLOOR run's angle (rate-independent regime).
# Two runs at a time, one thread each. reports/fig6_table.py OUT prints the table.
#   scripts/experiments/fig6_fast.sh OUT [FLOOR_M_PER_S] [STOP_SE] [SKIP] [STOP_WINDOW_S]
# docs/results/tube_theta_d.md ("The paper's Fig. 6 study in 17 minutes") ran it with the defaults.
set -euo pipefail
out=$1 floor=${2:-0.0016} stop_se=${3:-0.2} skip=${4:-3e-4} window=${5:-0}
dca=${DCA:-build/cli/dca}
mkdir -p "$out"
speeds=$(python3 -c "print(' '.join(f'{2e-6 * 1e4 ** (k / 11):.3g}' for k in range(12)))")
echo "$speeds" > "$out/speeds.txt"
echo "$floor" > "$out/floor.txt"
start=$(date +%s)
jobs=()
for v in $speeds; do
  python3 -c "import sys; sys.exit(0 if $v >= $floor * 0.999 else 1)" || continue
  for dir in advancing receding; do
    for eta in 0 0.003; do
      jobs+=("$v $dir $eta")
    done
  done
done
printf '%s\n' "${jobs[@]}" | xargs -P 2 -L 1 bash -c '
  v=$0 dir=$1 eta=$2 f="'"$out"'/fig6_${dir}_v${v}_eta${eta}.json"
  [ -s "$f" ] && exit 0
  echo "run $f" >&2
  "'"$dca"'" run scenes/capillary_tube.json -q --json --threads 1 \
    --set substrate.speed=$v --set direction=$dir --set eta_star=$eta \
    --set numerics.pair_precision=float --set probes.tube.stop_stderr='"$stop_se"' \
    --set probes.tube.skip_travel='"$skip"' --set probes.tube.stop_window='"$window"' \
    > "$f.part" || true
  mv "$f.part" "$f"'
echo "$(( $(date +%s) - start ))" > "$out/elapsed_s.txt"
echo "done in $(cat "$out/elapsed_s.txt") s" >&2
