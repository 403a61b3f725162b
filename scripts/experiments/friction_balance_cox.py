#!/usr/bin/env python3
"""The contact-line force balance through Cox-Voinov: the microscopic angle
inferred from the macroscopic one.

The near-wall circle fit cannot resolve the microscopic angle (it jumps by tens
of degrees between neighbouring runs), so this takes it from the macroscopic
angle instead. Without friction the microscopic angle is theta_s and the
bending between the two is Cox-Voinov, theta_d^3 = theta_s^3 +- 9 Ca X
(radians; + advancing, - receding), X = ln(L / lambda) fitted per direction
to the zeta = 0 runs. With friction the same bending sits on a microscopic
angle theta_m, so theta_m^3 = theta_d^3 -+ 9 Ca X, and the molecular-kinetic
balance says gamma (cos theta_s - cos theta_m) = zeta v_cl (v_cl < 0
receding). Printed per run: theta_d, theta_m, and the ratio of
gamma (cos theta_s - cos theta_m) to zeta v_cl (1 where the balance holds;
negative where theta_m lies on the wrong side of theta_s), with v_cl the
friction's own contact-line speed (`cl_v`).

Usage: friction_balance_cox.py STORE STUDY [--theta-s DEG] [--gamma G] [--eta E]
"""
import argparse
import json
import math
import sqlite3


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("store")
    ap.add_argument("study")
    ap.add_argument("--theta-s", type=float, default=69.53)
    ap.add_argument("--gamma", type=float, default=0.259)
    ap.add_argument("--eta", type=float, default=0.04)
    a = ap.parse_args()
    con = sqlite3.connect(a.store)
    q = ("SELECT r.scene_json, r.summary_json FROM runs r JOIN study_runs sr ON sr.run_id = r.id "
         "JOIN studies s ON s.id = sr.study_id WHERE s.name = ? AND r.termination != 'failed'")
    runs = []
    for scene_json, summary_json in con.execute(q, (a.study,)):
        scene, s = json.loads(scene_json), json.loads(summary_json)
        if "theta_d" not in s or not s.get("ca"):
            continue
        zeta = scene["forces"].get("contact_line_friction", {}).get("zeta", 0.0)
        runs.append({"zeta": zeta, "dir": scene["substrate"]["direction"], "ca": s["ca"],
                     "theta_d": s["theta_d"], "cl_v": s.get("cl_v"), "speed": scene["substrate"]["speed"]})
    if not runs:
        raise SystemExit(f"no runs with a theta_d in study '{a.study}'")
    ts = math.radians(a.theta_s)
    print(f"theta_s = {a.theta_s} deg, gamma = {a.gamma} N/m, eta = {a.eta} Pa s")
    for d in ("advancing", "receding"):
        sign = 1 if d == "advancing" else -1
        base = [r for r in runs if r["dir"] == d and r["zeta"] == 0]
        if not base:
            print(f"{d}: no zeta = 0 runs for X")
            continue
        # Least squares through the origin: theta_d^3 - theta_s^3 = sign 9 Ca X.
        num = sum(sign * 9 * r["ca"] * (math.radians(r["theta_d"]) ** 3 - ts ** 3) for r in base)
        den = sum((9 * r["ca"]) ** 2 for r in base)
        X = num / den
        rms = math.sqrt(sum((math.degrees((ts ** 3 + sign * 9 * r["ca"] * X) ** (1 / 3)) - r["theta_d"]) ** 2
                            for r in base) / len(base))
        print(f"{d}: X = ln(L/lambda) = {X:.3f} from {len(base)} zeta = 0 runs (rms {rms:.2f} deg)")
        print("   zeta  speed    Ca       theta_d  theta_m   cl_v (m/s)  gamma dcos  zeta v_cl  ratio")
        for r in sorted((r for r in runs if r["dir"] == d and r["zeta"] > 0),
                        key=lambda r: (r["zeta"], r["speed"])):
            c3 = math.radians(r["theta_d"]) ** 3 - sign * 9 * r["ca"] * X
            v = r["cl_v"] if r["cl_v"] is not None else sign * r["ca"] * a.gamma / a.eta
            if c3 <= 0:
                print(f"  {r['zeta']:5.2f}  {r['speed']:.3f}  {r['ca']:.2e}  {r['theta_d']:7.2f}  (no angle)")
                continue
            tm = c3 ** (1 / 3)
            lhs = a.gamma * (math.cos(ts) - math.cos(tm))
            rhs = r["zeta"] * v
            print(f"  {r['zeta']:5.2f}  {r['speed']:.3f}  {r['ca']:.2e}  {r['theta_d']:7.2f}  {math.degrees(tm):7.2f}"
                  f"  {v:10.4f}  {lhs:11.4f}  {rhs:10.4f}  {lhs / rhs:5.2f}")


if __name__ == "__main__":
    main()
