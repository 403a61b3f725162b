#!/usr/bin/env bash
# The periodic slip channels at several resolutions and slip lengths: one JSON
# line per run (scene, L0, Ls set, extra --set, measured slip, its std, shear
# rate, steps, wall time). Usage: slip_periodic.sh DCA OUT.jsonl SCENE [--set ...]
# with L0S and LSS (space-separated, m) from the environment.
set -euo pipefail
dca=$1 out=$2 scene=$3; shift 3
L0S=${L0S:-"5e-05 2.5e-05"}
LSS=${LSS:-"0 2.5e-05 1e-04 4e-04"}
for L0 in $L0S; do
  for Ls in $LSS; do
    start=$(date +%s.%N)
    json=$("$dca" run "$scene" --set resolution.L0="$L0" "$@" --set slip_length="$Ls" --json -q)
    end=$(date +%s.%N)
    python3 - "$scene" "$L0" "$Ls" "$start" "$end" "$*" <<PY >> "$out"
import json, sys
j = json.loads('''$json''')
scene, L0, Ls, t0, t1, extra = sys.argv[1:]
keep = ("slip_length_measured", "slip_length_std", "slip_bottom", "slip_top", "shear_rate",
        "slip_length_pooled", "slip_bottom_pooled", "slip_top_pooled", "shear_rate_pooled",
        "u_first_bottom", "u_first_top", "steps", "termination", "t_end")
row = {"scene": scene, "L0": float(L0), "Ls_set": float(Ls), "extra": extra,
       "wall_s": round(float(t1) - float(t0), 2)}
row.update({k: j.get(k) for k in keep})
print(json.dumps(row))
PY
    tail -1 "$out"
  done
done
