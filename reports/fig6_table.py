#!/usr/bin/env python3
"""Table of the fast Fig. 6 study written by scripts/experiments/fig6_fast.sh.

    reports/fig6_table.py OUT [REF_DIR ...]

Every speed of OUT/speeds.txt, advancing and receding, eta* 0 and 0.003: theta_d
from its run, or from the floor speed's run below OUT/floor.txt ("floor"). Where
a REF_DIR holds a run of the same direction, speed and eta* (file name
<tag>_<direction>_v<speed>_eta<eta>.json, e.g. from scripts/experiments/tube_sweep.sh), the
error theta_d - theta_ref is shown. Standard library only.
"""
import glob
import json
import os
import re
import sys


def load(path):
    with open(path) as f:
        text = f.read()
    return json.loads(text) if text.strip() else None


def key(direction, v, eta):
    return (direction, float(f"{float(v):.3g}"), float(eta))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    speeds = [float(s) for s in open(os.path.join(out, "speeds.txt")).read().split()]
    floor = float(open(os.path.join(out, "floor.txt")).read())
    pat = re.compile(r"_(advancing|receding)_v([0-9.e-]+)_eta([0-9.e-]+)\.json$")
    runs, refs = {}, {}
    for f in glob.glob(os.path.join(out, "fig6_*.json")):
        m = pat.search(f)
        if m:
            runs[key(*m.groups())] = load(f)
    for d in sys.argv[2:]:
        for f in glob.glob(os.path.join(d, "*.json")):
            m = pat.search(f)
            r = load(f) if m else None
            if r and r.get("theta_d") is not None:
                refs.setdefault(key(*m.groups()), (r, f))
    run_speeds = [v for v in speeds if v >= floor * 0.999]
    v_floor = min(run_speeds)
    print("| v (mm/s) | Ca | η* (Pa·s) | adv θd (°) | rec θd (°) | source | steps adv / rec | "
          "wall s adv / rec | error vs reference adv / rec (°) |")
    print("|---|---|---|---|---|---|---|---|---|")
    total_wall = 0.0
    for v in speeds:
        for eta in (0.0, 0.003):
            src = v if v in run_speeds else v_floor
            cells, steps, walls, errs = [], [], [], []
            ca = None
            for direction in ("advancing", "receding"):
                r = runs.get(key(direction, src, eta))
                if not r or r.get("theta_d") is None:
                    cells.append("—"), steps.append("—"), walls.append("—"), errs.append("—")
                    continue
                cells.append(f"{r['theta_d']:.1f} ± {r['theta_d_stderr']:.2f}")
                if src == v:
                    steps.append(str(r["steps"]))
                    walls.append(f"{r['wall_s']:.0f}")
                    total_wall += r["wall_s"]
                else:
                    steps.append("0"), walls.append("0")
                # Measured Ca of the run; a floor row scales it to its own speed.
                ca = r["ca"] * v / src
                ref = refs.get(key(direction, v, eta))
                errs.append(f"{r['theta_d'] - ref[0]['theta_d']:+.1f}" if ref else "—")
            print(f"| {v * 1e3:.3g} | {ca if ca is not None else float('nan'):.2g} | {eta:g} | "
                  f"{cells[0]} | {cells[1]} | {'run' if src == v else 'floor'} | "
                  f"{' / '.join(steps)} | {' / '.join(walls)} | {' / '.join(errs)} |")
    el = os.path.join(out, "elapsed_s.txt")
    if os.path.exists(el):
        print(f"\nelapsed {float(open(el).read()):.0f} s for the study (2 runs at a time); "
              f"sum of run wall times {total_wall:.0f} s")


if __name__ == "__main__":
    main()
