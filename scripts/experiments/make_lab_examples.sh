#!/usr/bin/env bash
# The shipped lab curves (studies/examples/): theta_d from the Jiang et al.
# (1979) and Bracke et al. (1989) correlations at the paper's quasi-static
# advancing angle 69.53 deg, 8 log-spaced Ca from 3e-4 to 2e-2 (the tube's
# range from 1.6 to 150 mm/s), written by dca correlations.
set -euo pipefail
cd "$(dirname "$0")/../.."
dca=${DCA:-build/cli/dca}
"$dca" correlations --theta-s 69.53 --ca 3e-4:2e-2 --points 8 --json |
  /usr/bin/python3 -c '
import json, sys
rows = json.load(sys.stdin)
for name in ("jiang", "bracke"):
    with open(f"studies/examples/{name}_advancing.csv", "w") as f:
        f.write(f"# {name} correlation at theta_s = 69.53 deg (scripts/experiments/make_lab_examples.sh)\n")
        f.write("ca,theta_d,direction\n")
        for r in rows:
            f.write("%.6g,%.4f,advancing\n" % (r["ca"], r[name]))
'
