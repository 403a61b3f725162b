"""Figures of the static calibrations and of the final particles: Figs. 3b, 4b, 4a and 5."""
import math

import numpy as np
import matplotlib.pyplot as plt

from report_common import FAILED, NoData, dig, dir_of, errbar, fmt, fnum, ok, probe_of
from report_store import lever_only


# ----------------------------------------------------------------------------- figures

def calibration_points(ctx, kind, xkey, ykey, what, quick_preset):
    """The latest calibration of a kind, its fit, all points, those with a value, and the x for
    the target (interpolated between points, else from the line; NaN without a target)."""
    cal = ctx["store"].latest_calibration(kind)
    if not cal:
        raise NoData(f"no {kind.replace('_', '-')} calibration in the store: run "
                     f"`dca calibrate {kind.replace('_', '-')} --db {ctx['db']}` or "
                     f"`dca study studies/presets/{quick_preset}.json --db {ctx['db']}`")
    res = cal["res"]
    pts = [p for p in res.get("points") or [] if isinstance(p, dict)]
    good = sorted([p for p in pts if ok(p.get(xkey), p.get(ykey))], key=lambda p: p[xkey])
    if not good:
        raise NoData(f"calibration #{cal['id']} ({kind}) has no point with a measured {what}")
    x_t = fnum(res.get(f"{xkey}_for_target_interp"))
    if not math.isfinite(x_t):
        x_t = fnum(res.get(f"{xkey}_for_target"))
    return cal, res, res.get("fit") or {}, pts, good, x_t


def fig_gamma_alpha1(ctx):
    store = ctx["store"]
    cal, res, fit, pts, good, a_t = calibration_points(ctx, "surface_tension", "alpha1", "gamma", "γ",
                                                       "surface_tension_quick")
    a1 = np.array([p["alpha1"] for p in good])
    g = np.array([p["gamma"] for p in good])
    fig, ax = plt.subplots(figsize=(6, 4.2))
    errbar(ax, a1, g, np.array([fnum(p.get("gamma_std")) for p in good]), fmt="o",
           label="free droplet (Young–Laplace)")
    if ok(fit.get("slope"), fit.get("intercept")):
        xs = np.linspace(0, a1.max() * 1.05, 50)
        ax.plot(xs, fit["slope"] * xs + fit["intercept"], "-",
                label=f"γ = {fit['slope']:.4g}·α1 + {fit['intercept']:.3g} "
                      f"(R² = {fnum(fit.get('r2')):.4f})")
    tgt = fnum(res.get("target_gamma"))
    if math.isfinite(tgt) and math.isfinite(a_t):
        ax.plot([a_t], [tgt], "r*", ms=11, label=f"target γ = {tgt:g} N/m at α1 = {a_t:.4g} J")
    ax.set_xlabel("α1 (J)")
    ax.set_ylabel("γ (N/m)")
    ax.grid(alpha=0.25)
    ax.legend(fontsize=8)
    ax.set_title("Surface tension against α1 (Fig. 3b)")
    failed = len(pts) - len(good)
    rows = [[p.get("alpha1"), p.get("gamma"), p.get("gamma_std"), p.get("radius"),
             p.get("shape_error"), p.get("steps"), p.get("wall_s"), p.get("termination")] for p in pts]
    return {"fig": fig,
            "caption": f"Calibration #{cal['id']} (scene {res.get('scene', '?')}): "
                       f"{len(good)} points with a γ" + (f", {failed} without" if failed else "") + ".",
            "tables": [
                ("Fit", ["slope (1/m²)", "± slope", "intercept (N/m)", "± intercept", "R²",
                         "target γ (N/m)", "α1 for target (J)"],
                 [[fit.get("slope"), fit.get("slope_stderr"), fit.get("intercept"),
                   fit.get("intercept_stderr"), fit.get("r2"), res.get("target_gamma"), a_t]]),
                ("Points", ["α1 (J)", "γ (N/m)", "γ std (N/m)", "radius (m)", "shape error",
                            "steps", "wall (s)", "termination"], rows)],
            "prov": store.provenance(cal["run_ids"], [res.get("study")])}


def fig_theta_alpha2(ctx):
    store = ctx["store"]
    cal, res, fit, pts, good, a_t = calibration_points(ctx, "contact_angle", "alpha2", "theta_s", "θs",
                                                       "contact_angle_quick")
    a2 = np.array([p["alpha2"] for p in good])
    fig, ax = plt.subplots(figsize=(6, 4.2))
    errbar(ax, a2, np.array([p["theta_s"] for p in good]),
           np.array([fnum(p.get("theta_std")) for p in good]), fmt="o", label="sessile drop")
    if ok(fit.get("slope"), fit.get("intercept")):
        xs = np.linspace(a2.min() * 0.9, a2.max() * 1.05, 100)
        c = fit["slope"] * xs + fit["intercept"]
        ax.plot(xs, np.degrees(np.arccos(np.where(np.abs(c) <= 1, c, np.nan))), "-",
                label=f"cos θs = {fit['slope']:.4g}·α2 + {fit['intercept']:.3g} "
                      f"(R² = {fnum(fit.get('r2')):.4f})")
    tgt = fnum(res.get("target_theta"))
    if math.isfinite(tgt) and math.isfinite(a_t):
        ax.plot([a_t], [tgt], "r*", ms=11, label=f"target θs = {tgt:g}° at α2 = {a_t:.4g} J")
    ax.set_xlabel("α2 (J)")
    ax.set_ylabel("θs (deg)")
    ax.grid(alpha=0.25)
    ax.legend(fontsize=8)
    ax.set_title("Static contact angle against α2 (Fig. 4b)")
    rows = [[p.get("alpha2"), p.get("theta_s"), p.get("theta_std"), p.get("theta_left"),
             p.get("theta_right"), p.get("foot_left"), p.get("foot_right"), p.get("wall_s"),
             p.get("termination")] for p in pts]
    return {"fig": fig,
            "caption": f"Calibration #{cal['id']} (scene {res.get('scene', '?')}, "
                       f"α1 = {fmt(fnum(res.get('alpha1')))} J): {len(good)} points with a θs.",
            "tables": [("Fit", ["model", "slope (1/J)", "intercept", "R²", "target θs (deg)",
                                "α2 for target (J)"],
                        [[fit.get("model"), fit.get("slope"), fit.get("intercept"), fit.get("r2"),
                          res.get("target_theta"), a_t]]),
                       ("Points", ["α2 (J)", "θs (deg)", "θ std (deg)", "θ left", "θ right",
                                   "foot left (m)", "foot right (m)", "wall (s)", "termination"],
                        rows)],
            "prov": store.provenance(cal["run_ids"], [res.get("study")])}


def load_snapshot(store, probe, cmd, closeness=None):
    if "snapshots" not in store.tables:
        raise NoData(f"the store has no snapshots table (schema version {store.version}; snapshots "
                     "come with schema 3); runs made by a current dca store their final particles: "
                     f"`{cmd} --db NEW.db` (stored runs are reused, not rerun, so a new store)")
    ids = [r[0] for r in store.rows("snapshots", "SELECT run_id FROM snapshots ORDER BY run_id DESC")]
    ids = [i for i in ids if i in store.runs and probe_of(store.runs[i]) == probe]
    # A failed run's last state (NaN, escaped particles) is a poor picture, and a levers_* run
    # is a speed setting: prefer a good run of a regular study.
    good = [i for i in ids if store.runs[i]["termination"] not in FAILED]
    pool = [i for i in good if not lever_only(store, i)] or good or ids
    if closeness and pool:
        # The most typical picture, not merely the latest run (a calibration's
        # last run is its extreme setting).
        pool = sorted(pool, key=lambda i: (closeness(store.runs[i]), -i))
    rid = (pool or [None])[0]
    if rid is None:
        raise NoData(f"no {probe} run with a snapshot in the store: run `{cmd} --db {store.path}` "
                     "(runs stored before schema 3 have none; a new store makes them)")
    t, n, xb, yb, pb = store.rows("snapshots", "SELECT t, n, x, y, phase FROM snapshots"
                                  " WHERE run_id = ?", (rid,))[0]
    x, y = np.frombuffer(xb, "<f4").astype(float), np.frombuffer(yb, "<f4").astype(float)
    ph = np.frombuffer(pb, "<u1")
    if not (len(x) == len(y) == len(ph) == n):
        raise ValueError(f"snapshot of run #{rid}: n = {n} but arrays of {len(x)}, {len(y)}, {len(ph)}")
    keep = np.isfinite(x) & np.isfinite(y)
    if not keep.any():
        raise ValueError(f"snapshot of run #{rid} has no finite particle position")
    return rid, fnum(t), x[keep], y[keep], ph[keep]


def last_finite_sample(samples, keys):
    """The run's last sample whose keys are all finite: the state the snapshot shows."""
    for i in range(len(samples) - 1, -1, -1):
        if all(ok(samples[i].get(k)) for k in keys):
            return i, samples[i]
    return None, None


def draw_particles(fig, ax, x, y, ph, L0, xlim, ylim):
    """Dots of about the particle spacing: their size needs the axes' final scale in points."""
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal")
    fig.canvas.draw()
    s = 1.0
    if L0 > 0:
        bb = ax.get_window_extent()
        pts_per_mm = bb.width / (xlim[1] - xlim[0]) * 72.0 / fig.dpi
        s = max(0.05, (0.85 * L0 * 1e3 * pts_per_mm) ** 2)
    for code, colour, label in ((1, "0.6", "solid"), (0, "tab:blue", "liquid")):
        m = ph == code
        ax.scatter(x[m] * 1e3, y[m] * 1e3, s=s, c=colour, marker="o", linewidths=0,
                   rasterized=True, label=f"{label} ({int(m.sum())})")
    other = ~np.isin(ph, (0, 1))
    if other.any():
        ax.scatter(x[other] * 1e3, y[other] * 1e3, s=s, c="k", rasterized=True, label="other phase")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")


def tangent(ax, x0, y0, d, length, theta, colour, at_end, left):
    """The fitted tangent at a contact point, its angle written on the side away from the liquid."""
    x1, y1 = x0 + d[0] * length, y0 + d[1] * length
    ax.plot([x0 * 1e3, x1 * 1e3], [y0 * 1e3, y1 * 1e3], "-", color=colour, lw=1.6)
    ax.plot([x0 * 1e3], [y0 * 1e3], "o", color=colour, ms=4)
    ax.annotate(f"θ = {theta:.1f}°", ((x1 if at_end else x0) * 1e3, (y1 if at_end else y0) * 1e3),
                textcoords="offset points", xytext=(-6 if left == at_end else 6, 6), fontsize=8,
                color=colour, ha="right" if left == at_end else "left")


def particle_legend(ax, **kw):
    leg = ax.legend(fontsize=7, **kw)
    for h in getattr(leg, "legend_handles", None) or getattr(leg, "legendHandles", []):
        if hasattr(h, "set_sizes"):
            h.set_sizes([16])  # the dots are drawn at particle size, far too small or big for a key


NO_CIRCLE = ("no fitted circle stored for this run (engine before the probes wrote circle_x/circle_y "
             "to samples.data_json): particles only")


def fig_sessile_snapshot(ctx):
    store = ctx["store"]
    cal = store.latest_calibration("contact_angle")
    target = fnum((cal["res"] or {}).get("target_theta")) if cal else float("nan")

    def closeness(run):
        th = fnum(run["summary"].get("theta_s"))
        return abs(th - target) if ok(th) and ok(target) else float("inf")

    rid, t, x, y, ph = load_snapshot(store, "sessile", "dca study studies/presets/contact_angle_quick.json",
                                     closeness if ok(target) else None)
    run = store.runs[rid]
    L0 = fnum(dig(run["scene"], "resolution", "L0"))
    sp = dig(run["scene"], "probes", "sessile") or {}
    samples = store.samples([rid])[rid]
    liq = ph == 0
    if not liq.any():
        raise ValueError(f"snapshot of run #{rid} holds no liquid particle")
    xl, yl = x[liq], y[liq]
    px, py = 0.15 * xl.ptp(), max(0.35 * yl.ptp(), 0.05 * xl.ptp())  # room for the angle labels
    xlim = ((xl.min() - px) * 1e3, (xl.max() + px) * 1e3)
    ylim = ((yl.min() - py) * 1e3, (yl.max() + py) * 1e3)
    # Equal aspect: size the figure to the drop so a flat drop leaves no empty band.
    aspect = (ylim[1] - ylim[0]) / (xlim[1] - xlim[0])
    fig, ax = plt.subplots(figsize=(7.5, min(7.0, max(2.5, 6.5 * aspect + 1.6))), layout="constrained")
    draw_particles(fig, ax, x, y, ph, L0, xlim, ylim)
    circle_keys = [f"circle_{k}_{s}" for s in ("left", "right") for k in "xyr"]
    has_circles = any(any(k in s for k in circle_keys) for s in samples)
    rows, note = [], ""
    if not has_circles:
        note = NO_CIRCLE + "."
    else:
        seq = None
        arc = (fnum(sp.get("exclude_layers")) + fnum(sp.get("fit_height_over_L0"))) * L0
        arc = arc if arc > 0 else 0.2 * xl.ptp()
        for side, sign, colour in (("left", 1, "tab:red"), ("right", -1, "tab:orange")):
            keys = [f"circle_x_{side}", f"circle_y_{side}", f"circle_r_{side}",
                    f"x_contact_{side}", "y_wall", f"theta_{side}"]
            i, s = last_finite_sample(samples, keys)
            if s is None:
                note += f" No finite circle fit on the {side} in any sample."
                continue
            seq = i if seq is None else max(seq, i)
            cx, cy, r = s[keys[0]], s[keys[1]], s[keys[2]]
            xc, yw, th = s[keys[3]], s["y_wall"], s[keys[5]]
            # theta is measured from the wall direction under the liquid: +x on the left, -x on the right.
            d = np.array([sign * math.cos(math.radians(th)), math.sin(math.radians(th))])
            phi0 = math.atan2(yw - cy, xc - cx)
            turn = 1.0 if np.dot(d, [-math.sin(phi0), math.cos(phi0)]) >= 0 else -1.0
            phi = phi0 + turn * np.linspace(0, 1.5 * arc / r, 60)
            ax.plot((cx + r * np.cos(phi)) * 1e3, (cy + r * np.sin(phi)) * 1e3, "--", color=colour,
                    lw=1.2, label=f"circle fit, {side}")
            tangent(ax, xc, yw, d, 0.8 * arc, th, colour, True, side == "left")
            rows.append([side, i, s.get("theta_" + side), xc, yw, cx, cy, r, s.get("rms_" + side)])
        ax.axhline(samples[seq]["y_wall"] * 1e3 if seq is not None else ylim[0], color="k", lw=0.6)
    # No legend: a flat drop leaves no free corner for one.
    ax.set_title(f"Sessile drop at t = {t * 1e3:.2f} ms, run #{rid} (Fig. 4a)\nblue: {int(liq.sum())} "
                 f"liquid, grey: {int((ph == 1).sum())} solid particles; dashed: fitted circles", fontsize=9)
    summ = run["summary"]
    return {"fig": fig,
            "caption": f"Final particles of run #{rid} ({run['scene_name']}, {len(x)} particles, "
                       f"θs = {fmt(fnum(summ.get('theta_s')))}° over the last window). " + note,
            "tables": [("Circle fits at the contact lines (last sample with finite values)",
                        ["side", "sample seq", "θ (deg)", "x contact (m)", "y wall (m)",
                         "centre x (m)", "centre y (m)", "radius (m)", "rms (m)"], rows)] if rows else [],
            "prov": store.provenance([rid])}


def fig_tube_snapshot(ctx):
    store = ctx["store"]
    rid, t, x, y, ph = load_snapshot(store, "tube", "dca study studies/presets/quick_sweep.json")
    run = store.runs[rid]
    L0 = fnum(dig(run["scene"], "resolution", "L0"))
    samples = store.samples([rid])[rid]
    keys = ["circle_x", "circle_y", "radius", "x_wall_left", "x_wall_right", "y_contact_left",
            "y_contact_right", "theta_left", "theta_right"]
    has_circle = any("circle_x" in s for s in samples)
    i, s = last_finite_sample(samples, keys) if has_circle else (None, None)
    liq = ph == 0
    if not liq.any():
        raise ValueError(f"snapshot of run #{rid} holds no liquid particle")
    pad = 4 * (L0 if L0 > 0 else 2.5e-5)
    full = ((x.min() - pad) * 1e3, (x.max() + pad) * 1e3), ((y.min() - pad) * 1e3, (y.max() + pad) * 1e3)
    if s is not None:
        w = s["x_wall_right"] - s["x_wall_left"]
        yc = 0.5 * (s["y_contact_left"] + s["y_contact_right"])
        zx = s["x_wall_left"] - 0.15 * w, s["x_wall_right"] + 0.15 * w
    else:
        w = x[liq].ptp()
        yc = y[liq].max()
        zx = x[liq].min() - 0.15 * w, x[liq].max() + 0.15 * w
    zoom = (zx[0] * 1e3, zx[1] * 1e3), ((yc - 0.5 * w) * 1e3, (yc + 0.3 * w) * 1e3)
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(8, 5.2), gridspec_kw={"width_ratios": [1, 1.6]})
    draw_particles(fig, a0, x, y, ph, L0, *full)
    draw_particles(fig, a1, x, y, ph, L0, *zoom)
    a0.indicate_inset_zoom(a1, edgecolor="k")
    rows, note = [], ""
    if s is None:
        note = NO_CIRCLE + "." if not has_circle else "No sample with a finite circle fit."
    else:
        R = abs(s["radius"])
        xs = np.linspace(s["x_wall_left"], s["x_wall_right"], 200)
        # Signed radius > 0: concave up, the meniscus below the centre.
        ys = s["circle_y"] - math.copysign(1.0, s["radius"]) * np.sqrt(R * R - (xs - s["circle_x"]) ** 2)
        for ax in (a0, a1):
            ax.plot(xs * 1e3, ys * 1e3, "--", color="tab:red", lw=1.2, label="circle fit")
            for xw in (s["x_wall_left"], s["x_wall_right"]):
                ax.axvline(xw * 1e3, color="k", lw=0.5)
        for side, sign, colour in (("left", 1, "tab:red"), ("right", -1, "tab:orange")):
            th = s["theta_" + side]
            # theta: from the wall direction down into the liquid (-y), turning towards the liquid.
            d = np.array([sign * math.sin(math.radians(th)), -math.cos(math.radians(th))])
            tangent(a1, s["x_wall_" + side], s["y_contact_" + side], d, 0.3 * w, th, colour, False,
                    side == "left")
            rows.append([side, i, th, s["x_wall_" + side], s["y_contact_" + side]])
        rows.append(["circle", i, None, s["circle_x"], s["circle_y"]])
    a0.set_title("whole tube")
    a1.set_title("meniscus")
    particle_legend(a1, loc="lower right")
    fig.suptitle(f"Capillary tube at t = {t * 1e3:.2f} ms, run #{rid}, {dir_of(run)} (Fig. 5)")
    summ = run["summary"]
    extra = f" Signed circle radius {fmt(s['radius'])} m." if s is not None else ""
    return {"fig": fig,
            "caption": f"Final particles of run #{rid} ({len(x)} particles; θd = "
                       f"{fmt(fnum(summ.get('theta_d')))}° over the stable samples, Ca = "
                       f"{fmt(fnum(summ.get('ca')))}). " + note + extra,
            "tables": [("Meniscus fit (last sample with finite values)",
                        ["side", "sample seq", "θ (deg)", "x (m)", "y (m)"], rows)] if rows else [],
            "prov": store.provenance([rid])}
