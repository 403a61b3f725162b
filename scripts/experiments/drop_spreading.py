#!/usr/bin/env python3
"""A spreading drop against the spreading law the tube's theta_d(Ca) predicts.

The drop (scenes/spreading_drop_friction.json, study spreading_friction) is
read from its sessile probe's samples: the macroscopic circle through the cap
(centre, radius) met with the wall gives the half base width b(t) and the
angle theta(t); the contact line's speed is the least-squares slope of b over
WINDOW. Its area A is conserved, so a circular cap ties b to theta,

    b(theta) = sin(theta) * sqrt(A / (theta - sin(theta) cos(theta))),

with A the effective area of the measured circles (least squares of b
against b(theta) over the samples compared: the fitted circles stand about
half a particle inside the liquid's edge, and the sum of m/rho counts the
surface particles' low density as area, so neither the block's area nor that
sum gives the circles' b(theta));
and if the contact line obeys the tube's measured law everywhere,
|cos theta - cos theta_s| = A_fit Ca^B (divided by 1 + cos theta_s in the
normalised form), the base width follows

    db/dt = (gamma / eta) * Ca(theta(b)),

integrated here from the drop's own state at T0 (after the first inertial
collapse of the square block), with theta_s the static angle of this drop:
the final angle of the zeta = 0 run, which comes to rest (or --theta-s). The
same ODE with the friction alone, Ca = gamma (cos theta_s - cos theta) / (zeta
gamma / eta) (the molecular-kinetic law without the hydrodynamic bending),
shows how much of the drop's slowness the friction carries.

Prints, per zeta: the drop's theta_s and A, the tube fit used, the time at
which the simulated and predicted b(t) cover half and 90 % of the spreading
from T0, their rms difference over the spreading as a fraction of it, and the
drop's (Ca, theta) points beside the tube law's theta at the same Ca.

Usage: drop_spreading.py DROP_STORE TUBE_STORE [--drop-study S] [--tube-study S]
         [--gamma G] [--eta E] [--t0 T] [--window W] [--out FIG.png]
"""
import argparse
import json
import math
import sqlite3

import numpy as np


def drop_runs(con, study):
    q = ("SELECT r.id, r.scene_json FROM runs r JOIN study_runs sr ON sr.run_id = r.id "
         "JOIN studies s ON s.id = sr.study_id WHERE s.name = ? AND r.termination != 'failed' "
         "ORDER BY r.id")
    out = {}
    for rid, scene_json in con.execute(q, (study,)):
        scene = json.loads(scene_json)
        zeta = scene["forces"].get("contact_line_friction", {}).get("zeta", 0.0)
        out[zeta] = rid  # the latest run of each zeta
    return out


def series(con, rid):
    t, b, th, area = [], [], [], []
    for ti, data in con.execute("SELECT t, data_json FROM samples WHERE run_id = ? ORDER BY seq",
                                (rid,)):
        d = json.loads(data)
        r, yc, yw = d.get("circle_r_macro"), d.get("circle_y_macro"), d.get("y_wall")
        if r is None or yc is None or not all(map(math.isfinite, (r, yc, yw))):
            continue
        if abs(yw - yc) >= r:
            continue
        t.append(ti)
        b.append(math.sqrt(r * r - (yw - yc) ** 2))
        th.append(d["theta_macro"])
        area.append(d["area"])
    return np.array(t), np.array(b), np.array(th), np.array(area)


def slope(t, y, window):
    """Least-squares slope of y over [t - window/2, t + window/2] at each sample."""
    v = np.full_like(y, np.nan)
    for k, tk in enumerate(t):
        m = np.abs(t - tk) <= window / 2
        if m.sum() >= 4:
            v[k] = np.polyfit(t[m], y[m], 1)[0]
    return v


def tube_law(con, study, zeta, direction="advancing"):
    best = None
    for (rj,) in con.execute("SELECT result_json FROM fits WHERE kind = 'power_law' ORDER BY id"):
        j = json.loads(rj)
        if j.get("study") != study or j.get("direction") != direction or "A" not in j:
            continue
        if abs(j.get("zeta", 0.0) - zeta) > 1e-12:
            continue
        best = j  # the latest fit
    return best


def b_of_theta(theta, area):
    return math.sin(theta) * math.sqrt(area / (theta - math.sin(theta) * math.cos(theta)))


def theta_of_b(b, area):
    """Inverse of b_of_theta on (0, pi): b falls as theta rises."""
    lo, hi = 1e-6, math.pi - 1e-6
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if b_of_theta(mid, area) > b:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def integrate(b0, t0, t1, area, ca_of_theta, gamma, eta, dt=1e-5):
    ts, bs = [t0], [b0]
    b, t = b0, t0
    while t < t1:
        def rate(bb):
            return gamma / eta * ca_of_theta(theta_of_b(bb, area))
        k1 = rate(b)
        k2 = rate(b + 0.5 * dt * k1)
        k3 = rate(b + 0.5 * dt * k2)
        k4 = rate(b + dt * k3)
        b += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t += dt
        ts.append(t)
        bs.append(b)
    return np.array(ts), np.array(bs)


def crossing(t, b, level):
    for k in range(1, len(b)):
        if (b[k - 1] - level) * (b[k] - level) <= 0 and b[k] != b[k - 1]:
            return t[k - 1] + (level - b[k - 1]) / (b[k] - b[k - 1]) * (t[k] - t[k - 1])
    return float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("drop_store")
    ap.add_argument("tube_store")
    ap.add_argument("--drop-study", default="spreading_friction")
    ap.add_argument("--tube-study", default="tube_friction_fig8_12")
    ap.add_argument("--gamma", type=float, default=0.259)
    ap.add_argument("--eta", type=float, default=0.04)
    ap.add_argument("--t0", type=float, default=0.005, help="start of the comparison (s)")
    ap.add_argument("--window", type=float, default=1e-3, help="speed: least squares over (s)")
    ap.add_argument("--final", type=float, default=0.005, help="final angle: mean over the last (s)")
    ap.add_argument("--theta-s", type=float, help="the drop's static angle (deg; default: the final "
                    "angle of the zeta = 0 run)")
    ap.add_argument("--out", help="figure: b(t) and theta(Ca) per zeta")
    a = ap.parse_args()

    dcon, tcon = sqlite3.connect(a.drop_store), sqlite3.connect(a.tube_store)
    runs = drop_runs(dcon, a.drop_study)
    if not runs:
        raise SystemExit(f"no finished runs of study '{a.drop_study}' in {a.drop_store}")
    panels = []
    theta_s = a.theta_s
    if theta_s is None:
        if 0.0 not in runs:
            raise SystemExit("no zeta = 0 run for the static angle: give --theta-s")
        t, b, th, area = series(dcon, runs[0.0])
        theta_s = float(np.mean(th[t >= t[-1] - a.final]))
    cs = math.cos(math.radians(theta_s))
    print(f"static angle of the drop: {theta_s:.2f} deg")
    for zeta in sorted(runs):
        t, b, th, area = series(dcon, runs[zeta])
        late = t >= a.t0
        unit = np.array([b_of_theta(math.radians(x), 1.0) for x in th[late]])
        A = float(np.sum(b[late] * unit) / np.sum(unit * unit)) ** 2
        end = t >= t[-1] - a.final
        v = slope(t, b, a.window)
        law = tube_law(tcon, a.tube_study, zeta)
        print(f"zeta = {zeta:g} Pa s (run {runs[zeta]}): {len(t)} samples to {t[-1] * 1e3:.1f} ms, "
              f"effective area {A * 1e6:.4f} mm^2 (sum of m/rho {np.mean(area) * 1e6:.4f}), "
              f"final theta {np.mean(th[end]):.2f} deg "
              f"(b {b[end].mean() * 1e3:.4f} mm; circular cap at that angle: "
              f"{b_of_theta(math.radians(float(np.mean(th[end]))), A) * 1e3:.4f} mm, at theta_s: "
              f"{b_of_theta(math.radians(theta_s), A) * 1e3:.4f} mm)")
        if law is None:
            print(f"  no stored {a.tube_study} advancing fit at zeta = {zeta:g}: run dca fit first")
            continue
        norm = (1 + math.cos(math.radians(law["theta_s"]))) if law.get("form") == "normalised" else 1
        print(f"  tube law: A {law['A']:.4g}, B {law['B']:.4g} ({law.get('form', 'plain')}, tube "
              f"theta_s {law['theta_s']:.2f} deg, Ca {law.get('ca_lo', 0):.2g}..{law.get('ca_hi', 0):.2g})")

        def ca_tube(theta, law=law, norm=norm):
            y = (cs - math.cos(theta)) / norm
            return (y / law["A"]) ** (1 / law["B"]) if y > 0 else 0.0

        def ca_friction(theta, zeta=zeta):
            return (cs - math.cos(theta)) / (zeta / a.eta) if zeta > 0 else float("nan")

        k0 = int(np.searchsorted(t, a.t0))
        t_sim, b_sim = t[k0:], b[k0:]
        # The spreading still to come from T0: to the cap at theta_s.
        b0, b_inf = b_sim[0], b_of_theta(math.radians(theta_s), A)
        preds = {"tube law": integrate(b0, t_sim[0], t_sim[-1], A, ca_tube, a.gamma, a.eta)}
        if zeta > 0:
            preds["friction alone"] = integrate(b0, t_sim[0], t_sim[-1], A, ca_friction,
                                                a.gamma, a.eta)
        span = b_inf - b0
        if span <= 0.01 * b_inf:
            print(f"  at {a.t0 * 1e3:g} ms the drop is already at its static shape (b {b0 * 1e3:.4f} mm, "
                  f"cap at theta_s {b_inf * 1e3:.4f} mm): no spreading left to compare")
            panels.append((zeta, t, b, th, v, {}, law, cs, norm))
            continue
        print(f"  from {a.t0 * 1e3:g} ms (b {b0 * 1e3:.4f} mm) to the cap at theta_s ({b_inf * 1e3:.4f} mm): "
              f"the drop covers {(b_sim[-1] - b0) / span * 100:.0f} % by {t_sim[-1] * 1e3:.1f} ms, the tube law "
              f"{(preds['tube law'][1][-1] - b0) / span * 100:.0f} %")
        for frac in (0.5, 0.9):
            lvl = b0 + frac * span
            line = f"  {int(frac * 100)} % of the spreading from {a.t0 * 1e3:g} ms: drop " \
                   f"{(crossing(t_sim, b_sim, lvl) - a.t0) * 1e3:.2f} ms"
            for name, (tp, bp) in preds.items():
                line += f", {name} {(crossing(tp, bp, lvl) - a.t0) * 1e3:.2f} ms"
            print(line)
        for name, (tp, bp) in preds.items():
            err = np.interp(t_sim, tp, bp) - b_sim
            print(f"  rms(b_pred - b_drop) / (b_final - b(t0)), {name}: "
                  f"{math.sqrt(np.mean(err ** 2)) / span:.3f}")
        print("   t (ms)   b (mm)   theta   v (m/s)      Ca   theta_tube(Ca)")
        for k in range(k0, len(t), max(1, (len(t) - k0) // 12)):
            if not math.isfinite(v[k]) or v[k] <= 0:
                continue
            ca = a.eta * v[k] / a.gamma
            y = law["A"] * ca ** law["B"] * norm
            tt = math.degrees(math.acos(max(-1.0, min(1.0, cs - y))))
            print(f"  {t[k] * 1e3:7.2f}  {b[k] * 1e3:7.4f}  {th[k]:6.2f}  {v[k]:8.4f}  "
                  f"{ca:.2e}  {tt:6.2f}")
        panels.append((zeta, t, b, th, v, preds, law, cs, norm))

    if a.out and panels:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        for zeta, t, b, th, v, preds, law, cs, norm in panels:
            line, = ax[0].plot(t * 1e3, b * 1e3, label=f"drop, zeta {zeta:g} Pa s")
            for name, (tp, bp) in preds.items():
                ax[0].plot(tp * 1e3, bp * 1e3, "--" if name == "tube law" else ":",
                           color=line.get_color(), label=f"{name}, zeta {zeta:g}")
            m = np.isfinite(v) & (v > 0) & (t >= a.t0)
            ca = a.eta * v[m] / a.gamma
            ax[1].semilogx(ca, th[m], ".", color=line.get_color(), label=f"drop, zeta {zeta:g}")
            cg = np.logspace(math.log10(max(ca.min(), 1e-5)), math.log10(ca.max()), 50)
            yy = np.clip(cs - law["A"] * cg ** law["B"] * norm, -1, 1)
            ax[1].semilogx(cg, np.degrees(np.arccos(yy)), "-", color=line.get_color(),
                           label=f"tube law, zeta {zeta:g}")
        ax[0].set_xlabel("t (ms)")
        ax[0].set_ylabel("half base width b (mm)")
        ax[1].set_xlabel("Ca = eta v_cl / gamma")
        ax[1].set_ylabel("theta (deg)")
        for x in ax:
            x.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(a.out, dpi=120)
        print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
