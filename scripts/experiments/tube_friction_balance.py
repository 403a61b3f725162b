#!/usr/bin/env python3
"""The contact-line force balance of a tube_friction store.

For each speed, the runs with contact-line friction zeta > 0 against the run
with zeta = 0 at the same speed: the change of cos(theta) of the macroscopic
theta_d and of the near-wall theta_local, beside zeta * v_cl / gamma (v_cl the
friction's own measured contact-line speed, `cl_v`).

Usage: tube_friction_balance.py STORE [GAMMA]   (GAMMA in N/m, default 0.259)
"""
import json
import math
import sqlite3
import sys


def main():
    store = sys.argv[1]
    gamma = float(sys.argv[2]) if len(sys.argv) > 2 else 0.259
    con = sqlite3.connect(store)
    runs = {}
    for scene_json, summary_json in con.execute(
            "select scene_json, summary_json from runs where termination != 'failed'"):
        scene, s = json.loads(scene_json), json.loads(summary_json)
        clf = scene.get("forces", {}).get("contact_line_friction")
        if clf is None or "theta_d" not in s:
            continue
        runs[(scene["substrate"]["speed"], clf["zeta"])] = s

    def cos(deg):
        return math.cos(math.radians(deg))

    print("speed [m/s]  zeta [Pa s]  theta_d  theta_local  v_t [m/s]  cl_v [m/s]"
          "  dcos(theta_d)  dcos(theta_local)  zeta*cl_v/gamma  ratio(theta_d)")
    for (v, z) in sorted(runs):
        s = runs[(v, z)]
        base = runs.get((v, 0.0))
        line = "%11.3f  %11.2f  %7.2f  %11.2f  %9.4f  %10.4f" % (
            v, z, s["theta_d"], s.get("theta_local", float("nan")), s["v_t"],
            s.get("cl_v", float("nan")))
        if base is not None and z > 0:
            dm = cos(base["theta_d"]) - cos(s["theta_d"])
            dl = cos(base["theta_local"]) - cos(s["theta_local"])
            pred = z * s["cl_v"] / gamma
            line += "  %13.4f  %17.4f  %15.4f  %14.2f" % (dm, dl, pred, dm / pred)
        print(line)


if __name__ == "__main__":
    main()
