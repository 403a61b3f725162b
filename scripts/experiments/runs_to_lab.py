#!/usr/bin/env python3
"""Write a study's tube runs as a lab curve (ca,theta_d,direction), for the
inversion's self-test: a curve dca simulated at a known parameter, inverted
back against a surrogate that does not hold that parameter.

Usage: runs_to_lab.py STORE STUDY OUT.csv
"""
import json
import sqlite3
import sys


def main():
    store, study, out = sys.argv[1:4]
    con = sqlite3.connect(store)
    rows = con.execute(
        "select r.summary_json, r.scene_json, r.termination from runs r "
        "join study_runs sr on sr.run_id = r.id join studies s on s.id = sr.study_id "
        "where s.name = ? order by r.id", (study,)).fetchall()
    pts = []
    for summary_json, scene_json, termination in rows:
        s, scene = json.loads(summary_json), json.loads(scene_json)
        if "theta_d" not in s or not s.get("ca"):
            print(f"left out: a run that ended '{termination}' without a theta_d", file=sys.stderr)
            continue
        pts.append((s["ca"], s["theta_d"], scene["substrate"].get("direction", "advancing")))
    if not pts:
        sys.exit(f"{store}: no runs with a theta_d in study '{study}'")
    with open(out, "w") as f:
        f.write(f"# dca runs of study {study} in {store} (scripts/experiments/runs_to_lab.py)\n")
        f.write("ca,theta_d,direction\n")
        for ca, th, d in sorted(pts):
            f.write(f"{ca:.6g},{th:.4f},{d}\n")
    print(f"{out}: {len(pts)} points")


if __name__ == "__main__":
    main()
