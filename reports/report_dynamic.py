"""Figures of the dynamic contact angle against Ca: Figs. 6, 7 and 8."""
import math

import numpy as np
import matplotlib.pyplot as plt
from matplotlib.colors import LogNorm

from report_common import (
    DIRECTIONS,
    NoData,
    PAPER_B_ETA,
    dig,
    errbar,
    eta_key,
    fnum,
    lever_label,
    lever_of,
    lever_sym,
    LEVERS,
    log_axes,
    ok,
    plain_log,
)
from report_store import (
    fit_ca_grid,
    fit_theta,
    fit_y,
    fits_table,
    latest_fits,
    point_table,
    skipped_note,
    tube_points,
    usable_fit,
)


def fig_theta_ca(ctx):
    store = ctx["store"]
    pts, skip = tube_points(store)
    if not pts:
        raise NoData("no tube run with a measured θd and Ca > 0: run "
                     f"`dca study studies/presets/fig6_fast.json --db {ctx['db']}` "
                     "(or fig6_quick.json / quick_sweep.json)" +
                     (f" ({skipped_note(skip)})" if any(skip.values()) else ""))
    lever = lever_of(pts)
    sym, force = LEVERS[lever]
    etas = sorted({p["lever"] for p in pts})
    nonzero = [e for e in etas if e != 0]
    # Fig. 6 is with against without: the paper's eta* = 0.003, else the best-sampled value > 0
    # (the largest of those: the friction configuration's claim is its widest span).
    paper = PAPER_B_ETA if lever == "eta_star" else None
    with_e = paper if paper in nonzero else (
        max(nonzero, key=lambda e: (sum(p["lever"] == e for p in pts), e)) if nonzero else None)
    shown = [e for e in (0.0, with_e) if e is not None and e in etas]
    use = [p for p in pts if p["lever"] in shown]
    fits, _ = latest_fits(store, runs={p["run"] for p in pts}, lever=lever)
    fig, ax = plt.subplots(figsize=(6.5, 4.6))
    colours = {0.0: "tab:blue", with_e: "tab:red"}
    for e in shown:
        for d, mk, ls in (("advancing", "o", "-"), ("receding", "s", "--")):
            g = [p for p in use if p["lever"] == e and p["direction"] == d]
            if not g:
                continue
            errbar(ax, [p["ca"] for p in g], [p["theta_d"] for p in g], np.array([p["err"] for p in g]),
                   fmt=mk, color=colours[e], mfc=colours[e] if d == "advancing" else "none",
                   label=f"{d}, {lever_label(lever, e)}")
            f = fits.get((e, d))
            if f:
                ca = fit_ca_grid(f["res"], g)
                ax.plot(ca, fit_theta(f["res"], ca), ls, color=colours[e], lw=1,
                        label=f"fit #{f['id']}: B = {fnum(f['res']['B']):.3g}")
    log_axes(ax, "Ca (–)", "θd (deg)")
    ax.legend(fontsize=7)
    ax.set_title(f"θd against Ca with and without {force} (Fig. 6)")
    notes = [skipped_note(skip)]
    if 0.0 not in etas:
        notes.append(f"no run without {force} ({sym} = 0)")
    if not nonzero:
        notes.append(f"no run with {sym} > 0")
    left = sorted(set(etas) - set(shown))
    if left:
        notes.append(f"{sym} = {', '.join(f'{e:g}' for e in left)} Pa s are in Fig. 8")
    shown_fits = [f for k, f in fits.items() if k[0] in shown]
    return {"fig": fig, "caption": "; ".join(n for n in notes if n) + ("." if any(notes) else ""),
            "tables": [point_table(use), fits_table(shown_fits, lever)],
            "prov": store.provenance([p["run"] for p in use])}


def fig_density(ctx):
    store = ctx["store"]
    pts, skip = tube_points(store)
    if not pts:
        raise NoData("no tube run with a measured θd and Ca > 0: run "
                     f"`dca study studies/presets/fig6_fast.json --db {ctx['db']}` and "
                     f"`dca fit --db {ctx['db']} --study fig6_fast`")
    lever = lever_of(pts)
    groups = {}
    for p in pts:
        groups.setdefault((p["lever"], p["direction"]), []).append(p)
    paper = (PAPER_B_ETA, "advancing") if lever == "eta_star" else None
    key = paper if paper in groups else max(sorted(groups), key=lambda k: len(groups[k]))
    runs = groups[key]
    # The histogram is of plain |cos θ − cos θs|: prefer a plain fit, else convert a normalised one.
    shown_runs = {p["run"] for p in runs}
    cands = [f for f in store.fits("power_law") if usable_fit(f)
             and (eta_key(f["res"].get(lever, 0.0)), f["res"]["direction"]) == key
             and shown_runs.intersection(f["run_ids"])]
    plain = [f for f in cands if f["res"].get("form", "plain") == "plain"]
    fit = (plain or cands or [None])[-1]
    if fit:
        ts, ts_src = fnum(fit["res"]["theta_s"]), f"fit #{fit['id']}"
    else:
        slow = min(runs, key=lambda p: p["ca"])
        ts, ts_src = slow["theta_d"], f"slowest run #{slow['run']} (no power_law fit: run `dca fit`)"
    cs = math.cos(math.radians(ts))
    smp = store.samples([p["run"] for p in runs])
    ca, y, nonpos = [], [], 0
    for rid in sorted(smp):
        for s in smp[rid]:
            if fnum(s.get("stable")) == 1 and fnum(s.get("ca")) > 0 and ok(s.get("theta_mean")):
                v = abs(math.cos(math.radians(s["theta_mean"])) - cs)
                if v > 0:
                    ca.append(s["ca"])
                    y.append(v)
                else:
                    nonpos += 1
    if len(ca) < 2:
        raise NoData(f"fewer than 2 stable samples with Ca > 0 in the {key[1]} runs at "
                     f"{lever_label(lever, key[0])}")
    ca, y = np.array(ca), np.array(y)
    lx, ly = np.log10(ca), np.log10(y)
    xe = np.logspace(lx.min() - 0.05, lx.max() + 0.05, 41)
    ye = np.logspace(ly.min() - 0.05, ly.max() + 0.05, 41)
    H, _, _ = np.histogram2d(ca, y, bins=[xe, ye])
    fig, ax = plt.subplots(figsize=(6.5, 4.6))
    H = np.where(H > 0, H, np.nan)
    mesh = ax.pcolormesh(xe, ye, H.T, norm=LogNorm(vmin=1, vmax=max(1.0, np.nanmax(H))), cmap="viridis",
                         rasterized=True)
    plain_log(fig.colorbar(mesh, ax=ax, label="samples per bin (–)").ax.yaxis)
    rc = np.array([p["ca"] for p in runs])
    ry = np.abs(np.cos(np.radians([p["theta_d"] for p in runs])) - cs)
    m = ry > 0
    ax.plot(rc[m], ry[m], "o", mfc="w", mec="k", mew=1.0, label="run means (θd)")
    tab = []
    if fit:
        r = fit["res"]
        grid = np.logspace(lx.min(), lx.max(), 60)
        ax.plot(grid, fit_y(r, grid, False), "r-", lw=1.5,
                label=f"fit #{fit['id']}: A = {fnum(r['A']):.3g}, B = {fnum(r['B']):.3g}, "
                      f"COR = {fnum(r.get('cor')):.3f}")
        tab = [fits_table([fit], lever)]
    log_axes(ax, "Ca (–)", "|cos θ − cos θs| (–)", logy=True)
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title(f"Stable samples, {key[1]}, {lever_label(lever, key[0])} (Fig. 7)")
    note = f"{len(ca)} stable samples of {len(runs)} runs; θs = {ts:.2f}° from {ts_src}"
    if nonpos:
        note += f"; {nonpos} samples with |cos θ − cos θs| = 0 cannot be drawn on log axes"
    return {"fig": fig, "caption": note + ".", "tables": tab + [point_table(runs)],
            "prov": store.provenance([p["run"] for p in runs], [dig(fit, "res", "study")])}


def fig_theta_ca_eta(ctx):
    store = ctx["store"]
    pts, skip = tube_points(store)
    if not pts:
        raise NoData("no tube run with a measured θd and Ca > 0: run "
                     f"`dca study studies/presets/fig8_12_quick.json --db {ctx['db']}` "
                     "(or fig8_12.json)")
    lever = lever_of(pts)
    etas = sorted({p["lever"] for p in pts})
    cmap = plt.get_cmap("viridis")
    colour = {e: cmap(i / max(1, len(etas) - 1) * 0.9) for i, e in enumerate(etas)}
    fits, _ = latest_fits(store, runs={p["run"] for p in pts}, lever=lever)
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.2), sharey=True)
    for ax, d in zip(axes, DIRECTIONS):
        any_d = False
        for e in etas:
            g = [p for p in pts if p["lever"] == e and p["direction"] == d]
            if not g:
                continue
            any_d = True
            errbar(ax, [p["ca"] for p in g], [p["theta_d"] for p in g], np.array([p["err"] for p in g]),
                   fmt="o", color=colour[e], label=lever_label(lever, e))
            f = fits.get((e, d))
            if f:
                ca = fit_ca_grid(f["res"], g)
                ax.plot(ca, fit_theta(f["res"], ca), "-", color=colour[e], lw=1)
        if not any_d:
            ax.text(0.5, 0.5, f"no {d} runs", transform=ax.transAxes, ha="center")
        log_axes(ax, "Ca (–)", "θd (deg)" if d == "advancing" else "")
        ax.set_title(d)
        if any_d:
            ax.legend(fontsize=7)
    sym = lever_sym(lever)
    fig.suptitle(f"θd against Ca for each {sym} (Fig. 8); lines: latest power-law fit per {sym}")
    return {"fig": fig, "caption": skipped_note(skip),
            "tables": [point_table(pts), fits_table(list(fits.values()), lever)],
            "prov": store.provenance([p["run"] for p in pts])}
