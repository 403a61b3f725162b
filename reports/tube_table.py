#!/usr/bin/env python3
"""Markdown table of capillary-tube runs written by scripts/experiments/tube_sweep.sh.

    reports/tube_table.py DIR [TAG ...]

One row per (tag, substrate speed, eta*), tags in the order given, advancing and receding side by side:
theta_d +- its autocorrelation-aware standard error, Ca, steps and wall time.
Reads the JSON files <tag>_<direction>_v<speed>_eta<eta>.json in DIR.
"""
import glob
import json
import os
import re
import sys


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    tags = sys.argv[2:]
    runs = {}
    for f in glob.glob(os.path.join(d, "*.json")):
        m = re.match(r"(.+)_(advancing|receding)_v([0-9.e-]+)_eta([0-9.e-]+)\.json$",
                     os.path.basename(f))
        if not m:
            continue
        tag, direction, v, eta = m.group(1), m.group(2), float(m.group(3)), float(m.group(4))
        if tags and tag not in tags:
            continue
        try:
            runs[(tag, v, eta, direction)] = json.load(open(f))
        except json.JSONDecodeError:
            print(f"skipping {f}: not complete JSON", file=sys.stderr)
    # Rows in the order the tags were given (alphabetical without), then eta*, fastest first.
    rank = {t: i for i, t in enumerate(tags)}
    keys = sorted({(t, v, e) for (t, v, e, _) in runs},
                  key=lambda k: (rank.get(k[0], 0), k[0], k[2], -k[1]))
    print("| option | v (mm/s) | η* (Pa·s) | adv θd (°) | adv Ca | rec θd (°) | rec Ca "
          "| steps adv / rec | wall s adv / rec |")
    print("|---|---|---|---|---|---|---|---|---|")

    def cell(r):
        if r is None:
            return "–", "–"
        th, se = r.get("theta_d"), r.get("theta_d_stderr")
        if th is None:
            return f"no angle ({r['termination']})", "–"
        return f"{th:.1f} ± {se:.2f}", f"{r['ca']:.2g}"

    for t, v, e in keys:
        a, r = runs.get((t, v, e, "advancing")), runs.get((t, v, e, "receding"))
        ath, aca = cell(a)
        rth, rca = cell(r)
        steps = " / ".join(str(x["steps"]) if x else "–" for x in (a, r))
        wall = " / ".join(f"{x['wall_s']:.0f}" if x else "–" for x in (a, r))
        print(f"| {t} | {v * 1e3:g} | {e:g} | {ath} | {aca} | {rth} | {rca} | {steps} | {wall} |")


if __name__ == "__main__":
    main()
