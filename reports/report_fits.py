"""Figures of the power-law fits and the inversion: Figs. 11, 12, 13 and the lab-curve inversion."""
import math
import os

import numpy as np
import matplotlib.pyplot as plt

from report_common import (
    DIRECTIONS,
    NoData,
    PAPER_B,
    PAPER_B_ETA,
    dig,
    errbar,
    fmt,
    lever_label,
    lever_of,
    lever_sym,
    fnum,
    log_axes,
    ok,
    plain_log,
)
from report_store import (
    fit_ca_grid,
    fit_y,
    fits_table,
    latest_fits,
    skipped_note,
    theta_s_for,
    tube_points,
)


def fig_normalised(ctx):
    store, data = ctx["store"], ctx["data"]
    pts, skip = tube_points(store)
    lever = lever_of(pts)
    fits, bad = latest_fits(store, runs={p["run"] for p in pts} if pts else None, lever=lever)
    if not pts and not fits:
        raise NoData("no tube runs and no power_law fits: run "
                     f"`dca study studies/presets/fig6_fast.json --db {ctx['db']}` and "
                     f"`dca fit --db {ctx['db']} --study fig6_fast --form normalised`")
    keys = sorted({(p["lever"], p["direction"]) for p in pts} | set(fits))
    etas = sorted({k[0] for k in keys})
    cmap = plt.get_cmap("viridis")
    colour = {e: cmap(i / max(1, len(etas) - 1) * 0.9) for i, e in enumerate(etas)}
    fig, ax = plt.subplots(figsize=(7.5, 7), layout="constrained")
    rows, nonpos, drawn = [], 0, 0
    for e, d in keys:
        ts, src = theta_s_for(fits, pts, e, d)
        g = [p for p in pts if p["lever"] == e and p["direction"] == d]
        if g and math.isfinite(ts):
            cs = math.cos(math.radians(ts))
            xs = [abs(math.cos(math.radians(p["theta_d"])) - cs) / (1 + cs) for p in g]
            c = [p["ca"] for p, v in zip(g, xs) if v > 0]
            nonpos += sum(v <= 0 for v in xs)
            drawn += len(c)
            ax.plot(c, [v for v in xs if v > 0], "o" if d == "advancing" else "s", color=colour[e],
                    mfc=colour[e] if d == "advancing" else "none", label=f"{d}, {lever_label(lever, e)}")
            rows += [[p["run"], d, e, p["ca"], p["theta_d"], ts, src, v] for p, v in zip(g, xs)]
        f = fits.get((e, d))
        if f:
            drawn += 1
            ca = fit_ca_grid(f["res"], g)
            ax.plot(ca, fit_y(f["res"], ca, True), "-" if d == "advancing" else "--", color=colour[e],
                    lw=1, label=f"fit #{f['id']} ({f['res'].get('form', 'plain')}): "
                                f"B = {fnum(f['res']['B']):.3g}")
    corr = (data or {}).get("correlations") if isinstance(data, dict) else None
    note = []
    if isinstance(corr, dict) and isinstance(corr.get("ca"), list):
        ca = np.array([fnum(v) for v in corr["ca"]])
        for key, label, style, colour in (("jiang_x", "Jiang", "-", "tab:brown"),
                                          ("bracke_x", "Bracke", "-", "tab:purple"),
                                          ("seebergh_berg_x", "Seebergh–Berg", "-", "tab:olive"),
                                          ("cox_voinov_x", "Cox–Voinov", "--", "0.45")):
            v = corr.get(key)
            if not isinstance(v, list) or len(v) != len(ca):
                note.append(f"correlation {key} missing")
                continue
            v = np.array([fnum(t) for t in v])
            v = np.where(v > 0, v, np.nan)  # Seebergh–Berg is null outside its branches
            lab = f"{label} (θs = {fmt(fnum(corr.get('theta_s')))}°)"
            cx = ca
            if key == "seebergh_berg_x":
                # Its two branches do not meet at Ca = 1e-3 (docs/results/fits_inversion.md): where
                # x falls as Ca rises the next branch starts, and no line may join them.
                cut = np.where(np.diff(v) < 0)[0] + 1
                cx, v = np.insert(ca, cut, np.nan), np.insert(v, cut, np.nan)
            ax.plot(cx, v, style, color=colour, lw=2, alpha=0.75, label=lab)
    else:
        note.append("no correlations drawn: they come with the --data file that `dca report` writes")
    if bad:
        note.append(f"fits #{', #'.join(map(str, bad))} skipped (missing or non-finite A, B, θs)")
    if nonpos:
        note.append(f"{nonpos} points with x ≤ 0 not drawn on log axes")
    if not drawn:
        raise NoData("nothing to draw on log axes: no tube point with x > 0 (θs from the slowest run "
                     "gives that run x = 0) and no power_law fit" + (f" ({'; '.join(note)})" if note else ""))
    log_axes(ax, "Ca (–)", "x = |cos θd − cos θs| / (1 + cos θs) (–)", logy=True)
    ax.legend(fontsize=6.5, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    ax.set_title("Normalised angle against Ca, with the empirical correlations (Fig. 11)")
    tabs = [("Points", ["run", "direction", f"{lever_sym(lever)} (Pa s)", "Ca (–)", "θd (deg)",
                        "θs (deg)", "θs from", "x (–)"], rows), fits_table(list(fits.values()), lever)]
    if isinstance(corr, dict) and isinstance(corr.get("ca"), list):
        cols = [k for k in ("jiang_x", "bracke_x", "seebergh_berg_x", "cox_voinov_x")
                if isinstance(corr.get(k), list)]
        tabs.append(("Correlations (--data)", ["Ca (–)"] + cols,
                     [[c] + [corr[k][i] if i < len(corr[k]) else None for k in cols]
                      for i, c in enumerate(corr["ca"])]))
    run_ids = [p["run"] for p in pts] + [r for f in fits.values() for r in f["run_ids"]]
    return {"fig": fig, "caption": "; ".join(n for n in note + [skipped_note(skip)] if n),
            "tables": tabs,
            "prov": store.provenance(run_ids, [f["res"].get("study") for f in fits.values()])}


def fig_A_B_eta(ctx):
    store = ctx["store"]
    pts, _ = tube_points(store)
    lever = lever_of(pts)
    fits, bad = latest_fits(store, with_form=True, runs={p["run"] for p in pts} if pts else None,
                            lever=lever)
    if not fits:
        raise NoData("no power_law fits in the store" + (
            f" (fits #{', #'.join(map(str, bad))} lack finite A, B, θs)" if bad else "") +
            f": run `dca fit --db {ctx['db']} --study STUDY` after a tube study "
            "(e.g. studies/presets/fig8_12_quick.json)")
    series = {}
    for (e, d, form, space), f in fits.items():
        series.setdefault((d, form, space), []).append((e, f))
    fig, (aA, aB) = plt.subplots(1, 2, figsize=(9.5, 5.2))
    fig.subplots_adjust(bottom=0.2, wspace=0.25)
    markers = {"advancing": "o", "receding": "s"}
    for i, (k, lst) in enumerate(sorted(series.items())):
        d, form, space = k
        e = np.array([t[0] for t in lst])
        A = np.array([fnum(t[1]["res"]["A"]) for t in lst])
        B = np.array([fnum(t[1]["res"]["B"]) for t in lst])
        sA = np.array([fnum(t[1]["res"].get("A_stderr")) for t in lst])
        sB = np.array([fnum(t[1]["res"].get("B_stderr")) for t in lst])
        c = f"C{i % 10}"
        lab = f"{d}, {form}, {space}"
        lo = np.where(np.isfinite(sA), np.minimum(sA, A * 0.999), 0)  # keep log-axis bars positive
        style = markers.get(d, "^") + ("-" if form == "plain" else ":")  # forms share B: tell them apart
        aA.errorbar(e, A, yerr=[lo, np.where(np.isfinite(sA), sA, 0)], fmt=style,
                    color=c, capsize=2, label=lab, mfc=c if d == "advancing" else "none")
        errbar(aB, e, B, sB, fmt=style, color=c, mfc=c if d == "advancing" else "none")
    for d, b in (PAPER_B.items() if lever == "eta_star" else ()):  # the paper's B: at eta*
        aB.plot([PAPER_B_ETA], [b], "*", ms=12, color="r" if d == "advancing" else "m",
                label=f"paper B, {d} ({b})")
    allA = [fnum(f["res"]["A"]) for f in fits.values()]
    if all(a > 0 for a in allA):
        aA.set_yscale("log")
        plain_log(aA.yaxis)
    for ax, name in ((aA, "A (–)"), (aB, "B (–)")):
        ax.set_xlabel(f"{lever_sym(lever)} (Pa s)")
        ax.set_ylabel(name)
        ax.grid(alpha=0.25, which="both")
    fig.legend(fontsize=7, loc="lower center", ncol=4)
    aA.set_title("A of |cos θd − cos θs| = A·Ca^B")
    aB.set_title("B")
    sym = lever_sym(lever)
    fig.suptitle(f"Power-law coefficients against {sym} (Fig. 12): latest fit per {sym}, direction, "
                 "form, space")
    note = f"{len(fits)} fits in {len(series)} series"
    if bad:
        note += f"; fits #{', #'.join(map(str, bad))} skipped (missing or non-finite A, B, θs)"
    return {"fig": fig, "caption": note + ".", "tables": [fits_table(list(fits.values()), lever)],
            "prov": store.provenance([r for f in fits.values() for r in f["run_ids"]],
                                     [f["res"].get("study") for f in fits.values()])}


def fig_collapse(ctx):
    store = ctx["store"]
    pts, skip = tube_points(store)
    pts = [p for p in pts if math.isfinite(p["eta"])]
    etas = sorted({p["eta"] for p in pts})
    if len(etas) < 2:
        raise NoData(f"tube runs with {len(etas)} bulk viscosity (need ≥ 2 distinct material.eta): "
                     f"run `dca study studies/presets/fig13_quick.json --db {ctx['db']}` (or fig13.json)")
    for p in pts:
        p["ratio"] = p["eta_star"] / p["eta"] if p["eta"] > 0 else math.nan
        p["rkey"] = f"{p['ratio']:.3g}"
    # Colour: η; marker: η*/η, the collapse variable (runs of one ratio should fall on one
    # curve whatever their η); open markers: receding.
    rkeys = sorted({p["rkey"] for p in pts})
    shapes = dict(zip(rkeys, "os^vDP*Xph" * 10))
    fig, ax = plt.subplots(figsize=(6.5, 4.6))
    for i, e in enumerate(etas):
        for rk in rkeys:
            for d in DIRECTIONS:
                g = [p for p in pts if (p["eta"], p["direction"], p["rkey"]) == (e, d, rk)]
                if g:
                    errbar(ax, [p["ca"] for p in g], [p["theta_d"] for p in g],
                           np.array([p["err"] for p in g]), fmt=shapes[rk], color=f"C{i % 10}",
                           mfc=f"C{i % 10}" if d == "advancing" else "none",
                           label=f"η = {e:g} Pa s, η*/η = {rk}, {d}")
    rows = [[p["run"], p["direction"], p["eta"], p["eta_star"], p["ratio"], p["ca"], p["theta_d"], p["err"]]
            for p in sorted(pts, key=lambda p: (p["eta"], p["direction"], p["ca"], p["run"]))]
    log_axes(ax, "Ca (–)", "θd (deg)")
    ax.legend(fontsize=7)
    ax.set_title("θd against Ca for several bulk viscosities η (Fig. 13)")
    return {"fig": fig, "caption": skipped_note(skip),
            "tables": [("Runs", ["run", "direction", "η (Pa s)", "η* (Pa s)", "η*/η (–)", "Ca (–)",
                                 "θd (deg)", "± stderr (deg)"], rows)],
            "prov": store.provenance([p["run"] for p in pts])}


def fig_inversion(ctx):
    store = ctx["store"]
    rows = store.fits("inversion")
    if not rows:
        raise NoData("no inversion in the store: run `dca invert --target "
                     f"studies/examples/bracke_advancing.csv --db {ctx['db']} --study STUDY` "
                     "after `dca fit`")
    f = rows[-1]
    r = f["res"]
    if isinstance(r.get("params"), list) and isinstance(r.get("curves"), dict):
        return fig_inversion_grid(store, f, r)
    # The inverted parameter names the keys: eta_star (the paper's) or zeta (contact-line friction).
    key = r.get("param", "eta_star")
    sym = "ζ" if key == "zeta" else "η*"
    lab = [p for p in r.get("lab") or [] if isinstance(p, dict) and ok(p.get("ca"), p.get("theta_d"))]
    prof = r.get("profile") or {}
    pe = np.array([fnum(v) for v in prof.get(key) or []])
    pm = np.array([fnum(v) for v in prof.get("misfit") or []])
    if not lab or len(pe) == 0 or len(pe) != len(pm):
        raise ValueError(f"inversion #{f['id']}: needs 'lab' points and a 'profile' with {key} and "
                         "misfit of equal length")
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(10, 4.2))
    sig = np.array([fnum(p.get("sigma")) for p in lab])
    errbar(a0, [p["ca"] for p in lab], [p["theta_d"] for p in lab], np.where(sig > 0, sig, 0),
           fmt="ko", label=f"lab: {os.path.basename(str(r.get('target', '?')))}")
    cv = r.get("curve") or {}
    cc = np.array([fnum(v) for v in cv.get("ca") or []])
    ct = np.array([fnum(v) for v in cv.get("theta_d") or []])
    best, misfit = fnum(r.get(key)), fnum(r.get("misfit"))
    if len(cc) and len(cc) == len(ct):
        a0.plot(cc, ct, "r-", label=f"surrogate at {sym} = {fmt(best)} Pa s")
    # The other lab curves inverted for the same parameter and direction (the
    # latest inversion of each), so that e.g. Jiang and Bracke stand side by side.
    others = {}
    for g in rows[:-1]:
        gr = g["res"]
        if (gr.get("param", "eta_star") == key and gr.get("direction") == r.get("direction")
                and gr.get("target") != r.get("target")):
            others[gr.get("target")] = g
    colours = iter(["tab:green", "tab:purple", "tab:brown", "tab:olive", "tab:cyan"])
    extra = []
    for tgt, g in sorted(others.items(), key=lambda kv: str(kv[0]))[:5]:
        gr, col = g["res"], next(colours)
        glab = [p for p in gr.get("lab") or [] if isinstance(p, dict) and ok(p.get("ca"), p.get("theta_d"))]
        gcv = gr.get("curve") or {}
        gc = np.array([fnum(v) for v in gcv.get("ca") or []])
        gt = np.array([fnum(v) for v in gcv.get("theta_d") or []])
        name = os.path.basename(str(tgt))
        if glab:
            a0.plot([p["ca"] for p in glab], [p["theta_d"] for p in glab], "s", mfc="none", color=col,
                    label=f"lab: {name}")
        if len(gc) and len(gc) == len(gt):
            a0.plot(gc, gt, "-", color=col, label=f"surrogate at {sym} = {fmt(fnum(gr.get(key)))} Pa s")
        gp = gr.get("profile") or {}
        gx = np.array([fnum(v) for v in gp.get(key) or []])
        gy = np.array([fnum(v) for v in gp.get("misfit") or []])
        if len(gx) and len(gx) == len(gy):
            a1.plot(gx, gy, "--", color=col, label=f"misfit profile: {name}")
        extra.append(f"{name}: {sym} = {fmt(fnum(gr.get(key)))} Pa s, misfit {fmt(fnum(gr.get('misfit')))}"
                     f"{' (at a bound)' if gr.get('at_bound') else ''}")
    log_axes(a0, "Ca (–)", "θd (deg)")
    a0.legend(fontsize=7)
    a0.set_title(f"lab curve{'s' if extra else ''} and fitted model ({r.get('direction', '?')})")
    a1.plot(pe, pm, "-", color="tab:blue", label="misfit profile")
    iv = dig(r, "interval", key)
    if isinstance(iv, list) and len(iv) == 2 and ok(iv[0], iv[1]):
        a1.axvspan(iv[0], iv[1], color="tab:orange", alpha=0.2,
                   label=f"interval [{fmt(fnum(iv[0]))}, {fmt(fnum(iv[1]))}] Pa s")
    if ok(best, misfit):
        a1.plot([best], [misfit], "r*", ms=12, label=f"best {sym} = {fmt(best)} Pa s")
    ver = r.get("verification")
    if isinstance(ver, dict) and ok(ver.get(key), ver.get("misfit")):
        a1.plot([ver[key]], [ver["misfit"]], "gD", label="verification (simulated)")
    steps = [s for s in dig(r, "refinement", "steps") or [] if isinstance(s, dict)]
    sm = [(s.get(key), s.get("simulated_misfit")) for s in steps
          if ok(s.get(key), s.get("simulated_misfit"))]
    if sm:
        a1.plot(*zip(*sm), "kx", label="refinement simulations")
    a1.set_xlabel(f"{sym} (Pa s)")
    a1.set_ylabel(f"misfit, {r.get('misfit_units', 'units unknown')}")
    a1.grid(alpha=0.25)
    a1.legend(fontsize=7)
    a1.set_title(f"misfit against {sym}")
    fig.suptitle(f"Inversion #{f['id']}: the {sym} that best matches a lab curve")
    cap = (f"Target {r.get('target', '?')}, {r.get('direction', '?')}; best {sym} = {fmt(best)} Pa s"
           f"{' (at a bound of the fitted range)' if r.get('at_bound') else ''}, misfit {fmt(misfit)} "
           f"{r.get('misfit_units', '')}; refinement: {dig(r, 'refinement', 'stop_reason') or '–'}; "
           + (f"verification misfit {fmt(fnum(ver.get('misfit')))} at {sym} = {fmt(fnum(ver.get(key)))}."
              if isinstance(ver, dict) else "no verification stored.")
           + (" Also shown: " + "; ".join(extra) + "." if extra else ""))
    tabs = [("Lab points", ["Ca (–)", "θd (deg)", "σ (deg)"],
             [[p.get("ca"), p.get("theta_d"), p.get("sigma")] for p in lab]),
            ("Surrogate fits", ["fit id", f"{sym} (Pa s)", "A", "B", "θs (deg)", "study"],
             [[s.get("fit_id"), s.get(key), s.get("A"), s.get("B"), s.get("theta_s"), s.get("study")]
              for s in dig(r, "surrogate", "fits") or [] if isinstance(s, dict)]),
            ("Refinement steps", [f"{sym} (Pa s)", "reason", "predicted misfit", "simulated misfit",
                                  "best after", "misfit after"],
             [[s.get(key), s.get("reason"), s.get("predicted_misfit"), s.get("simulated_misfit"),
               s.get("best_after"), s.get("misfit_after")] for s in steps]),
            ("Misfit profile", [f"{sym} (Pa s)", "misfit"], [[a, b] for a, b in zip(pe.tolist(), pm.tolist())])]
    return {"fig": fig, "caption": cap, "tables": tabs,
            "prov": store.provenance(f["run_ids"], [r.get("study")])}


GRID_SYMS = {"eta_star": "η*", "zeta": "ζ", "slip_length": "slip length", "theta_r": "θr", "theta_a": "θa"}


def fig_inversion_grid(store, f, r):
    """Several levers or both directions (dca invert --param a,b / --direction both)."""
    params = [p for p in r["params"] if isinstance(p, str)]
    units = r.get("units") or {}
    lab = [p for p in r.get("lab") or [] if isinstance(p, dict) and ok(p.get("ca"), p.get("theta_d"))]
    if not lab or not params:
        raise ValueError(f"inversion #{f['id']}: needs 'lab' points and 'params'")
    fig, axes = plt.subplots(1, 1 + len(params), figsize=(5 + 3.6 * len(params), 4.2))
    a0 = axes[0]
    colours = {"advancing": "tab:red", "receding": "tab:blue"}
    for d in DIRECTIONS:
        pts = [p for p in lab if p.get("direction") == d]
        if pts:
            sig = np.array([fnum(p.get("sigma")) for p in pts])
            errbar(a0, [p["ca"] for p in pts], [p["theta_d"] for p in pts], np.where(sig > 0, sig, 0),
                   fmt="o", color=colours[d], label=f"lab, {d}")
        cv = (r.get("curves") or {}).get(d) or {}
        cc = np.array([fnum(v) for v in cv.get("ca") or []])
        ct = np.array([fnum(v) for v in cv.get("theta_d") or []])
        if len(cc) and len(cc) == len(ct):
            a0.plot(cc, ct, "-", color=colours[d], label=f"surrogate, {d}")
    log_axes(a0, "Ca (–)", "θd (deg)")
    a0.legend(fontsize=7)
    a0.set_title(f"lab curve{'s' if len(r.get('directions') or []) > 1 else ''} and fitted model")
    vals, iv = r.get("values") or {}, r.get("interval") or {}
    ver = r.get("verification") if isinstance(r.get("verification"), dict) else None
    for ax, p in zip(axes[1:], params):
        sym, unit = GRID_SYMS.get(p, p), units.get(p, "")
        prof = (r.get("profiles") or {}).get(p) or {}
        px = np.array([fnum(v) for v in prof.get("x") or []])
        pm = np.array([fnum(v) for v in prof.get("misfit") or []])
        if len(px) and len(px) == len(pm):
            ax.plot(px, pm, "-", color="tab:blue", label="profile misfit")
        lim = iv.get(p)
        if isinstance(lim, list) and len(lim) == 2 and ok(lim[0], lim[1]):
            ax.axvspan(lim[0], lim[1], color="tab:orange", alpha=0.2,
                       label=f"interval [{fmt(fnum(lim[0]))}, {fmt(fnum(lim[1]))}] {unit}")
        if ok(vals.get(p), r.get("misfit")):
            ax.plot([vals[p]], [r["misfit"]], "r*", ms=12, label=f"best {sym} = {fmt(fnum(vals[p]))} {unit}")
        if ver and ok(ver.get("misfit"), (ver.get("values") or {}).get(p)):
            ax.plot([ver["values"][p]], [ver["misfit"]], "gD", label="verification (simulated)")
        ax.set_xlabel(f"{sym} ({unit})")
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-3, 4))  # a slip length in m
        ax.set_ylabel(f"misfit, {r.get('misfit_units', 'units unknown')}")
        ax.grid(alpha=0.25)
        ax.legend(fontsize=7)
        ax.set_title(f"profile over {sym} (others re-optimised)")
    names = ", ".join(GRID_SYMS.get(p, p) for p in params)
    fig.suptitle(f"Inversion #{f['id']}: the {names} that best match a lab curve")
    bounds = [GRID_SYMS.get(p, p) for p, b in (r.get("at_bound_params") or {}).items() if b]
    best = "; ".join(f"{GRID_SYMS.get(p, p)} = {fmt(fnum(vals.get(p)))} {units.get(p, '')}" for p in params)
    held = ", ".join(f"{k} = {fmt(fnum(v))}" for k, v in (r.get("held") or {}).items())
    cap = (f"Target {r.get('target', '?')}, {' and '.join(r.get('directions') or [])}; best {best}"
           f"{' (at a bound of the fitted values: ' + ', '.join(bounds) + ')' if bounds else ''}; misfit "
           f"{fmt(fnum(r.get('misfit')))} {r.get('misfit_units', '')}; held {held or '–'}; "
           + (f"verification misfit {fmt(fnum(ver.get('misfit')))}." if ver else "no verification stored."))
    tabs = [("Lab points", ["Ca (–)", "θd (deg)", "σ (deg)", "direction"],
             [[p.get("ca"), p.get("theta_d"), p.get("sigma"), p.get("direction")] for p in lab]),
            ("Best values", ["lever", "value", "interval", "unit", "at a bound"],
             [[p, vals.get(p), iv.get(p), units.get(p), (r.get("at_bound_params") or {}).get(p)] for p in params]),
            ("Surrogate fits", ["fit id", "direction"] + params + ["A", "B", "θs (deg)", "study"],
             [[s.get("fit_id"), s.get("direction")] + [s.get(p) for p in params]
              + [s.get("A"), s.get("B"), s.get("theta_s"), s.get("study")]
              for s in dig(r, "surrogate", "fits") or [] if isinstance(s, dict)])]
    return {"fig": fig, "caption": cap, "tables": tabs,
            "prov": store.provenance(f["run_ids"], [r.get("study")])}
