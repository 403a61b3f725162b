#!/usr/bin/env python3
"""theta_d(Ca) of the tube_slip study against Cox-Voinov with the wall's slip length.

    theta_d^3 = theta_s^3 + 9 Ca ln(L / (Ls + lambda))      (Ca < 0 receding)

L is the tube's half-width, theta_s the static angle measured at rest, lambda
one length fitted to every run (least squares in theta_d). Per slip length it
also fits the factor X = ln(L / l_eff) alone and reports l_eff - Ls.
Usage: tube_slip_cox.py STORE THETA_S_DEG [L_m] [--json OUT]
"""
import json
import math
import sqlite3
import sys


def runs(store):
    con = sqlite3.connect(f"file:{store}?mode=ro", uri=True)
    out = []
    for scene_json, summary_json, term in con.execute(
            "SELECT r.scene_json, r.summary_json, r.termination FROM runs r "
            "JOIN study_runs sr ON sr.run_id = r.id JOIN studies s ON s.id = sr.study_id "
            "WHERE s.name = 'tube_slip'"):
        sc, su = json.loads(scene_json), json.loads(summary_json)
        if su.get("theta_d") is None:
            continue
        sign = 1 if sc["substrate"]["direction"] == "advancing" else -1
        out.append({"Ls": sc["forces"]["laminar_viscosity"].get("slip_length", 0.0),
                    "speed": sc["substrate"]["speed"], "dir": sc["substrate"]["direction"],
                    "ca": sign * abs(su["ca"]), "theta": su["theta_d"],
                    "stderr": su.get("theta_d_stderr"), "film": su.get("film_height"),
                    "termination": term})
    return sorted(out, key=lambda r: (r["Ls"], r["dir"], r["speed"]))


def cox(theta_s, ca, x):
    c = math.radians(theta_s) ** 3 + 9 * ca * x
    return math.degrees(math.copysign(abs(c) ** (1 / 3), c))


def golden(f, lo, hi, n=200):
    g = (math.sqrt(5) - 1) / 2
    a, b = lo, hi
    for _ in range(n):
        c, d = b - g * (b - a), a + g * (b - a)
        if f(c) < f(d):
            b = d
        else:
            a = c
    return (a + b) / 2


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--json")]
    out_json = next((sys.argv[i + 1] for i, a in enumerate(sys.argv) if a == "--json"), None)
    args = [a for a in args if a != out_json]
    store, theta_s = args[0], float(args[1])
    L = float(args[2]) if len(args) > 2 else 6e-4
    rs = runs(store)

    def sse(log_lam):
        lam = math.exp(log_lam)
        return sum((cox(theta_s, r["ca"], math.log(L / (r["Ls"] + lam))) - r["theta"]) ** 2
                   for r in rs)

    lam = math.exp(golden(sse, math.log(1e-10), math.log(L * 0.999)))
    rms = math.sqrt(sse(math.log(lam)) / len(rs))
    print(f"theta_s = {theta_s:.2f} deg, L = {L * 1e6:.0f} um, {len(rs)} runs")
    print(f"one lambda for all runs: {lam * 1e6:.3g} um, rms misfit {rms:.2f} deg")
    # A second form, ln(L / (c Ls + lambda)): how much of the set slip the
    # contact line sees (c = 1 is the form above).

    def sse2(c, log_lam):
        lam2 = math.exp(log_lam)
        return sum((cox(theta_s, r["ca"], math.log(L / (c * r["Ls"] + lam2))) - r["theta"]) ** 2
                   for r in rs)

    best = min(((sse2(c, ll), c, ll) for c in [0.01 * k for k in range(1, 201)]
                for ll in [math.log(1e-10) + 0.1 * k for k in range(int(math.log(L / 1e-10) / 0.1))]))
    c2 = best[1]
    ll2 = golden(lambda ll: sse2(c2, ll), best[2] - 0.1, best[2] + 0.1)
    c2 = golden(lambda c: sse2(c, ll2), max(1e-4, c2 - 0.01), c2 + 0.01)
    rms2 = math.sqrt(sse2(c2, ll2) / len(rs))
    print(f"ln(L/(c Ls + lambda)): c = {c2:.3f}, lambda = {math.exp(ll2) * 1e6:.3g} um, "
          f"rms misfit {rms2:.2f} deg")
    print(f"{'Ls um':>7} {'dir':>9} {'U mm/s':>7} {'Ca':>9} {'theta_d':>8} {'Cox-V':>7} {'film um':>8}")
    for r in rs:
        cv = cox(theta_s, r["ca"], math.log(L / (r["Ls"] + lam)))
        film = "" if r["film"] is None else f"{r['film'] * 1e6:.0f}"
        print(f"{r['Ls'] * 1e6:7.0f} {r['dir']:>9} {r['speed'] * 1e3:7.0f} {r['ca']:9.5f} "
              f"{r['theta']:8.2f} {cv:7.2f} {film:>8}")
    per = []
    print("\nper slip length: X = ln(L/l_eff) fitted alone (through theta_s)")
    for Ls in sorted({r["Ls"] for r in rs}):
        sub = [r for r in rs if r["Ls"] == Ls]
        ts3 = math.radians(theta_s) ** 3
        num = sum(9 * r["ca"] * (math.radians(r["theta"]) ** 3 - ts3) for r in sub)
        den = sum((9 * r["ca"]) ** 2 for r in sub)
        x = num / den
        leff = L / math.exp(x)
        adv = {r["speed"]: r["theta"] for r in sub if r["dir"] == "advancing"}
        rec = {r["speed"]: r["theta"] for r in sub if r["dir"] == "receding"}
        # theta_s free as well: theta_d^3 = a + X2 * 9 Ca, least squares.
        xs = [9 * r["ca"] for r in sub]
        ys = [math.radians(r["theta"]) ** 3 for r in sub]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        x2 = sum((a - mx) * (b - my) for a, b in zip(xs, ys)) / sum((a - mx) ** 2 for a in xs)
        ts2 = math.degrees((my - x2 * mx) ** (1 / 3))
        per.append({"Ls": Ls, "X": x, "l_eff": leff, "X_free": x2, "theta_s_free": ts2,
                    "l_eff_free": L / math.exp(x2), "advancing": adv, "receding": rec})
        print(f"  Ls {Ls * 1e6:5.0f} um: X = {x:6.2f}, l_eff = {leff * 1e6:8.3g} um "
              f"(l_eff - Ls = {(leff - Ls) * 1e6:8.3g} um); Cox-V with one lambda: "
              f"X = {math.log(L / (Ls + lam)):6.2f}; theta_s free: {ts2:5.2f} deg, "
              f"X = {x2:5.2f}, l_eff = {L / math.exp(x2) * 1e6:8.3g} um")
    if out_json:
        with open(out_json, "w") as f:
            json.dump({"theta_s": theta_s, "L": L, "lambda": lam, "rms_deg": rms,
                       "c_form": {"c": c2, "lambda": math.exp(ll2), "rms_deg": rms2}, "runs": rs,
                       "per_slip_length": per}, f, indent=1)


if __name__ == "__main__":
    main()
