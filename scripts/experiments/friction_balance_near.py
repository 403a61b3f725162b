#!/usr/bin/env python3
"""The contact-line force balance on the near-wall angle, seed-averaged.

The tube probe's theta_near is the interface's mean slope at 1.5-3.5 L0 from
the walls, averaged over a run's stable samples before it becomes an angle.
This groups a study's runs by (zeta, speed, direction), averages theta_near,
theta_d and the friction's contact-line speed cl_v over the seeds (jitter
repeats) of each point, and checks the molecular-kinetic balance
gamma (cos theta_ref - cos theta_near) = zeta v_cl two ways:
  - against rest: theta_ref is theta_near of the tube at rest (--rest: the
    `dca run --json` outputs of the rest runs, averaged), the balance as the
    law states it, viscous bending at 1.5-3.5 L0 included;
  - against zeta = 0 at the same speed: theta_ref is theta_near of the
    frictionless runs, so that the bending which is there without friction
    cancels and the ratio is the friction's own share.
Ratios are 1 where the balance holds; +- is the standard error over seeds,
propagated. The macroscopic shift dcos theta_d / (zeta v_cl / gamma) against
zeta = 0 is printed beside them.

Usage: friction_balance_near.py STORE STUDY [--rest F ...] [--gamma G]
"""
import argparse
import json
import math
import sqlite3
import statistics
from collections import defaultdict


def mean_se(xs):
    m = statistics.fmean(xs)
    se = statistics.stdev(xs) / math.sqrt(len(xs)) if len(xs) > 1 else float("nan")
    return m, se


def load(store, study):
    con = sqlite3.connect(store)
    q = ("SELECT r.scene_json, r.summary_json, r.termination FROM runs r JOIN study_runs sr "
         "ON sr.run_id = r.id JOIN studies s ON s.id = sr.study_id WHERE s.name = ?")
    groups, failed = defaultdict(list), []
    for scene_json, summary_json, term in con.execute(q, (study,)):
        scene, s = json.loads(scene_json), json.loads(summary_json or "{}")
        zeta = scene["forces"].get("contact_line_friction", {}).get("zeta", 0.0)
        key = (zeta, scene["substrate"]["speed"], scene["substrate"]["direction"])
        if term not in ("time_limit", "steady", "step_limit") or "theta_near" not in s:
            failed.append((key, term))
            continue
        groups[key].append(s)
    if not groups:
        raise SystemExit(f"no runs with a theta_near in study '{study}'")
    return groups, failed


def cos_d(deg):
    return math.cos(math.radians(deg))


def ratio(ref, ref_se, th, th_se, force, gamma):
    """gamma (cos ref - cos th) / force, with the propagated error."""
    r = gamma * (cos_d(ref) - cos_d(th)) / force
    s = gamma / abs(force) * math.hypot(math.sin(math.radians(ref)) * math.radians(ref_se),
                                        math.sin(math.radians(th)) * math.radians(th_se))
    return r, s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("store")
    ap.add_argument("study")
    ap.add_argument("--rest", nargs="*", default=[], help="dca run --json outputs at rest")
    ap.add_argument("--gamma", type=float, default=0.259)
    a = ap.parse_args()
    groups, failed = load(a.store, a.study)
    rest = None
    if a.rest:
        near = [json.load(open(f))["theta_near"] for f in a.rest]
        macro = [json.load(open(f))["theta_d"] for f in a.rest]
        rest = mean_se(near)
        print(f"at rest ({len(near)} seeds): theta_near {rest[0]:.2f} +- {rest[1]:.2f}, "
              f"theta_s {statistics.fmean(macro):.2f} deg")
    print(f"gamma = {a.gamma} N/m; means over seeds, +- their standard error")
    print("dir  zeta  speed  n  theta_d        theta_near      cl_v     zeta v/gamma"
          "  vs rest        vs zeta=0      macro vs zeta=0")
    stats = {}
    for key, rows in groups.items():
        stats[key] = {k: mean_se([r[k] for r in rows]) for k in ("theta_d", "theta_near", "cl_v")
                      if all(k in r for r in rows)}
        stats[key]["n"] = len(rows)
    for key in sorted(stats):
        zeta, speed, d = key
        st = stats[key]
        td, tn = st["theta_d"], st["theta_near"]
        line = (f"{d[:3]}  {zeta:4.2f}  {speed:.3f}  {st['n']}  {td[0]:6.2f} +- {td[1]:4.2f}"
                f"  {tn[0]:6.2f} +- {tn[1]:4.2f}")
        base = stats.get((0.0, speed, d))
        if zeta == 0 or "cl_v" not in st:
            print(line)
            continue
        f = zeta * st["cl_v"][0]
        line += f"  {st['cl_v'][0]:7.4f}  {f / a.gamma:8.4f}"
        if rest:
            line += "  {:5.2f} +- {:4.2f}".format(*ratio(rest[0], rest[1], tn[0], tn[1], f, a.gamma))
        else:
            line += " " * 15
        if base:
            b = base["theta_near"]
            line += "  {:5.2f} +- {:4.2f}".format(*ratio(b[0], b[1], tn[0], tn[1], f, a.gamma))
            bd = base["theta_d"]
            line += "  {:5.2f} +- {:4.2f}".format(*ratio(bd[0], bd[1], td[0], td[1], f, a.gamma))
        print(line)
    for key, term in sorted(failed):
        print(f"left out: zeta {key[0]} speed {key[1]} {key[2]}: {term}")


if __name__ == "__main__":
    main()
