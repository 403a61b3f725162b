#!/usr/bin/python3
"""Static HTML report of a dca store: the paper's figures and a speed-against-error view.

    /usr/bin/python3 reports/report.py --db FILE --out DIR [--data report_data.json]

Reads the SQLite store read-only (db/SCHEMA.md) and writes DIR/index.html,
DIR/figures/NAME.{png,svg} for every figure that has data, and DIR/report.json.
reports/README_report.md says what each figure shows and where its data comes from.
Only the standard library, numpy and matplotlib (Debian's python3-matplotlib).
"""
import argparse
import datetime
import html
import json
import math
import os
import shlex
import sqlite3
import sys
import urllib.parse

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402
from matplotlib.ticker import LogFormatter  # noqa: E402

# Reproducible SVG ids and no timestamps in the files: two reports of one store
# differ only in index.html's generation time.
matplotlib.rcParams["svg.hashsalt"] = "dca-report"
matplotlib.rcParams["figure.dpi"] = 100
matplotlib.rcParams["font.size"] = 9
np.seterr(all="ignore")  # NaN is the "missing" value throughout; it is filtered explicitly

FAILED = ("unstable_nan", "escaped_domain", "penetration", "density_error", "dt_collapsed", "refused")
PAPER_B = {"advancing": 0.531, "receding": 0.406}  # Bao et al., eta* = 0.003 Pa s
PAPER_B_ETA = 0.003
MAX_ROWS = 30
DIRECTIONS = ("advancing", "receding")


class NoData(Exception):
    """A figure has nothing to draw; the message says what is missing and how to make it."""


# ----------------------------------------------------------------------------- small helpers

def fnum(v):
    """v as a finite float, else NaN: the store writes non-finite numbers as NULL/null,
    and a hand-edited or older row may hold a string or nothing at all."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return math.nan
    v = float(v)
    return v if math.isfinite(v) else math.nan


def ok(*vs):
    return all(math.isfinite(fnum(v)) for v in vs)


def jload(text):
    try:
        v = json.loads(text) if isinstance(text, (str, bytes)) else None
    except ValueError:
        return {}
    return v if isinstance(v, dict) else {}


def dig(d, *keys):
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def fmt(v):
    if v is None:
        return "–"
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "–" if not math.isfinite(v) else f"{v:.4g}"
    return str(v)


def eta_key(v):
    """Group key for eta* and eta: stored values come from JSON and arithmetic (0.075 * eta)."""
    return float(f"{fnum(v):.6g}") if ok(v) else math.nan


def eta_label(e):
    return "η* = 0 (without)" if e == 0 else f"η* = {e:g} Pa s"


def dir_of(run):
    d = dig(run["scene"], "substrate", "direction")
    return d if isinstance(d, str) else "unknown"


def probe_of(run):
    probes = run["scene"].get("probes")
    if isinstance(probes, dict):
        for p in ("tube", "sessile", "droplet", "slip"):
            if p in probes:
                return p
    return None


# ----------------------------------------------------------------------------- the store

def open_store(path):
    """Open read-only; raise SystemExit-worthy ValueError with a one-line reason otherwise."""
    if not os.path.exists(path):
        raise ValueError(f"store '{path}' does not exist")
    if not os.path.isfile(path):
        raise ValueError(f"store '{path}' is not a file")
    with open(path, "rb") as f:
        head = f.read(16)
    # A zero-length file is a valid, empty SQLite database; anything else must carry the header.
    if head and head != b"SQLite format 3\x00":
        raise ValueError(f"'{path}' is not an SQLite database")
    uri = "file:" + urllib.parse.quote(os.path.abspath(path)) + "?mode=ro"
    try:
        con = sqlite3.connect(uri, uri=True)
        con.execute("SELECT count(*) FROM sqlite_master").fetchone()
    except sqlite3.Error as e:
        raise ValueError(f"cannot read '{path}' as an SQLite database: {e}")
    return con


class Store:
    def __init__(self, path):
        self.path = path
        self.con = open_store(path)
        q = self.con.execute
        self.tables = {r[0] for r in q("SELECT name FROM sqlite_master WHERE type = 'table'")}
        self.version = q("PRAGMA user_version").fetchone()[0]
        self.studies = {}
        if "studies" in self.tables:
            for sid, name, typ in q("SELECT id, name, type FROM studies ORDER BY id"):
                self.studies[sid] = {"name": name, "type": typ}
        self.runs = {}
        if "runs" in self.tables:
            for row in q("SELECT id, scene_name, scene_json, engine_version, git_hash, build_type,"
                         " threads, wall_s, steps, particles, termination, summary_json"
                         " FROM runs ORDER BY id"):
                keys = ("id", "scene_name", "scene", "engine_version", "git_hash", "build_type",
                        "threads", "wall_s", "steps", "particles", "termination", "summary")
                r = dict(zip(keys, row))
                r["scene"], r["summary"] = jload(r["scene"]), jload(r["summary"])
                self.runs[r["id"]] = r
        self.links = []  # (study_id, run_id, point)
        self.run_studies = {}
        if "study_runs" in self.tables:
            for sid, rid, pj in q("SELECT study_id, run_id, point_json FROM study_runs"
                                  " ORDER BY study_id, run_id"):
                self.links.append((sid, rid, jload(pj)))
                name = self.studies.get(sid, {}).get("name", f"study {sid}")
                self.run_studies.setdefault(rid, set()).add(name)
        self.sample_counts = {}
        if "samples" in self.tables:
            for rid, n in q("SELECT run_id, count(*) FROM samples GROUP BY run_id"):
                self.sample_counts[rid] = n

    def rows(self, table, sql, params=()):
        return list(self.con.execute(sql, params)) if table in self.tables else []

    def latest_calibration(self, kind):
        r = self.rows("calibrations", "SELECT id, study_id, result_json FROM calibrations"
                      " WHERE kind = ? ORDER BY id DESC LIMIT 1", (kind,))
        if not r:
            return None
        cid, sid, res = r[0]
        runs = [x[0] for x in self.rows("calibration_runs", "SELECT run_id FROM calibration_runs"
                                        " WHERE calibration_id = ? ORDER BY run_id", (cid,))]
        return {"id": cid, "study_id": sid, "res": jload(res), "run_ids": runs}

    def fits(self, kind):
        out = []
        for fid, sid, res in self.rows("fits", "SELECT id, study_id, result_json FROM fits"
                                       " WHERE kind = ? ORDER BY id", (kind,)):
            runs = [x[0] for x in self.rows("fit_runs", "SELECT run_id FROM fit_runs"
                                            " WHERE fit_id = ? ORDER BY run_id", (fid,))]
            out.append({"id": fid, "study_id": sid, "res": jload(res), "run_ids": runs})
        return out

    def samples(self, run_ids):
        out = {}
        for rid in sorted(set(run_ids)):
            out[rid] = [jload(t) for (t,) in self.rows(
                "samples", "SELECT data_json FROM samples WHERE run_id = ? ORDER BY seq", (rid,))]
        return out

    def provenance(self, run_ids, extra_studies=()):
        ids = sorted(set(r for r in run_ids if r in self.runs))
        names = set(n for n in extra_studies if isinstance(n, str) and n)
        for r in ids:
            names |= self.run_studies.get(r, set())
        wall = sum(fnum(self.runs[r]["wall_s"]) for r in ids if ok(self.runs[r]["wall_s"]))
        return {"studies": sorted(names), "runs": len(ids),
                "samples": sum(self.sample_counts.get(r, 0) for r in ids), "wall_s": wall}


# ----------------------------------------------------------------------------- shared data views

def lever_only(store, rid):
    """A run that only a levers_* study made: one accuracy setting of a speed study (mass
    scaling, float loops, an early stop), not a point of the paper's curves."""
    names = store.run_studies.get(rid)
    return bool(names) and all(n.startswith("levers_") for n in names)


def tube_points(store):
    """Tube runs with a measured theta_d and Ca > 0, and the counts of those left out."""
    pts, skip = [], {"failed": 0, "empty": 0, "levers": 0, "wetting": 0}
    for r in store.runs.values():
        if probe_of(r) != "tube":
            continue
        if r["termination"] in FAILED:
            skip["failed"] += 1
            continue
        if lever_only(store, r["id"]):
            skip["levers"] += 1
            continue
        s = r["summary"]
        td, ca = fnum(s.get("theta_d")), fnum(s.get("ca"))
        if not (math.isfinite(td) and ca > 0 and dir_of(r) in DIRECTIONS):
            skip["empty"] += 1  # a substrate at rest (Ca = 0) or no stable sample
            continue
        es = s.get("eta_star")
        if not ok(es):
            es = dig(r["scene"], "forces", "interfacial_viscosity", "eta_star")
        pts.append({"run": r["id"], "ca": ca, "theta_d": td, "err": fnum(s.get("theta_d_stderr")),
                    "eta_star": eta_key(es) if ok(es) else 0.0, "direction": dir_of(r),
                    "eta": eta_key(dig(r["scene"], "material", "eta")), "speed": fnum(
                        s.get("substrate_speed")),
                    "wetting": wetting_of(r)})
    # One curve is one wettability: runs at another (alpha1, alpha2) (a calibrated sweep
    # beside a preset's default, say) would put two static angles on one plot. Keep the
    # pair with the most runs (ties: the latest).
    counts = {}
    for p in pts:
        c = counts.setdefault(p["wetting"], [0, 0])
        c[0] += 1
        c[1] = max(c[1], p["run"])
    if len(counts) > 1:
        keep = max(counts, key=lambda k: tuple(counts[k]))
        skip["wetting"] = sum(1 for p in pts if p["wetting"] != keep)
        skip["wetting_kept"] = keep
        pts = [p for p in pts if p["wetting"] == keep]
    pts.sort(key=lambda p: (p["eta_star"], p["direction"], p["ca"], p["run"]))
    return pts, skip


def wetting_of(run):
    """(alpha1, alpha2) of a run's pair force, to 4 significant digits."""
    pf = dig(run["scene"], "forces", "pair_force") or {}
    return tuple(float(f"{fnum(pf.get(k)):.4g}") if ok(pf.get(k)) else None
                 for k in ("alpha1", "alpha2"))


def skipped_note(skip):
    parts = []
    if skip["failed"]:
        parts.append(f"{skip['failed']} tube run(s) skipped for a failure termination ({', '.join(FAILED)})")
    if skip["empty"]:
        parts.append(f"{skip['empty']} tube run(s) left out: no θd, Ca = 0 or no substrate.direction")
    if skip["levers"]:
        parts.append(f"{skip['levers']} tube run(s) of levers_* studies only left out (see speed_error)")
    if skip.get("wetting"):
        a1, a2 = skip["wetting_kept"]
        parts.append(f"{skip['wetting']} tube run(s) at another α1/α2 left out (shown: α1 = {a1} J, "
                     f"α2 = {a2} J, the pair with the most runs)")
    return "; ".join(parts)


def usable_fit(f):
    r = f["res"]
    return ok(r.get("A"), r.get("B"), r.get("theta_s"), r.get("eta_star")) and \
        r.get("direction") in DIRECTIONS


def latest_fits(store, with_form=False, runs=None):
    """Latest usable power_law fit per (eta*, direction[, form, space]): later rows supersede.
    With runs (the run ids a figure shows), only fits of those runs: a fit of runs at another
    wettability would draw its curve, and lend its θs, to points it never saw."""
    best, bad = {}, []
    for f in store.fits("power_law"):
        if not usable_fit(f):
            bad.append(f["id"])
            continue
        if runs is not None and not runs.intersection(f["run_ids"]):
            continue
        r = f["res"]
        k = (eta_key(r["eta_star"]), r["direction"])
        if with_form:
            k += (str(r.get("form", "plain")), str(r.get("space", "linear")))
        best[k] = f
    return dict(sorted(best.items())), bad


def fit_y(res, ca, normalised_out):
    """A·Ca^B in the requested form: plain y = |cos θd − cos θs| or x = y/(1 + cos θs)."""
    y = fnum(res["A"]) * np.power(ca, fnum(res["B"]))
    cs = 1 + math.cos(math.radians(fnum(res["theta_s"])))
    is_norm = res.get("form") == "normalised"
    if is_norm and not normalised_out:
        y = y * cs
    elif normalised_out and not is_norm:
        y = y / cs
    return y


def fit_theta(res, ca):
    c = math.cos(math.radians(fnum(res["theta_s"])))
    y = fit_y(res, ca, False)
    c = c - y if res["direction"] == "advancing" else c + y
    return np.degrees(np.arccos(np.where(np.abs(c) <= 1, c, np.nan)))


def fit_ca_grid(res, pts):
    lo, hi = fnum(res.get("ca_lo")), fnum(res.get("ca_hi"))
    if not (lo > 0 and hi > lo):
        cas = [p["ca"] for p in pts] or [1e-4, 1e-2]
        lo, hi = min(cas), max(cas) * 1.0001
    return np.logspace(math.log10(lo), math.log10(hi), 80)


def theta_s_for(fits, pts, e, d):
    """θs of a group: the latest fit's, else the slowest run's θd (dca fit's own default)."""
    f = fits.get((e, d))
    if f:
        return fnum(f["res"]["theta_s"]), f"fit #{f['id']}"
    g = [p for p in pts if p["eta_star"] == e and p["direction"] == d]
    if not g:
        return math.nan, "none"
    slow = min(g, key=lambda p: p["ca"])
    return slow["theta_d"], f"slowest run #{slow['run']} (no fit)"


def point_table(pts):
    return ("Runs", ["run", "direction", "η* (Pa s)", "η (Pa s)", "speed (m/s)", "Ca (–)",
                     "θd (deg)", "± stderr (deg)"],
            [[p["run"], p["direction"], p["eta_star"], p["eta"], p["speed"], p["ca"],
              p["theta_d"], p["err"]] for p in pts])


def fits_table(fits):
    rows = []
    for f in fits:
        r = f["res"]
        rows.append([f["id"], r.get("eta_star"), r.get("direction"), r.get("form"), r.get("space"),
                     r.get("A"), r.get("A_stderr"), r.get("B"), r.get("B_stderr"), r.get("cor"),
                     r.get("theta_s"), r.get("n"), r.get("study")])
    return ("Power-law fits (fits, kind power_law)",
            ["fit id", "η* (Pa s)", "direction", "form", "space", "A", "± A", "B", "± B", "COR",
             "θs (deg)", "n", "study"], rows)


def errbar(ax, x, y, err, **kw):
    err = np.where(np.isfinite(err), err, 0.0)
    return ax.errorbar(x, y, yerr=err, capsize=2, **kw)


class PlainLogFormatter(LogFormatter):
    """Log-axis labels as plain numbers (0.002, 30) rather than 2×10⁻³: most of these axes
    span one or two decades, where matplotlib labels the minor ticks too."""

    def _num_to_string(self, x, vmin, vmax):
        return f"{x:.6g}"


def plain_log(axis):
    axis.set_major_formatter(PlainLogFormatter())
    axis.set_minor_formatter(PlainLogFormatter(labelOnlyBase=False, minor_thresholds=(1, 0.5)))


def log_axes(ax, xlabel, ylabel, logy=False):
    ax.set_xscale("log")
    plain_log(ax.xaxis)
    if logy:
        ax.set_yscale("log")
        plain_log(ax.yaxis)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.25)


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
            "tables": [("Fit", ["slope (1/m²)", "± slope", "intercept (N/m)", "± intercept", "R²",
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


def fig_theta_ca(ctx):
    store = ctx["store"]
    pts, skip = tube_points(store)
    if not pts:
        raise NoData("no tube run with a measured θd and Ca > 0: run "
                     f"`dca study studies/presets/fig6_fast.json --db {ctx['db']}` "
                     "(or fig6_quick.json / quick_sweep.json)" +
                     (f" ({skipped_note(skip)})" if any(skip.values()) else ""))
    etas = sorted({p["eta_star"] for p in pts})
    nonzero = [e for e in etas if e != 0]
    # Fig. 6 is with against without: the paper's 0.003, else the best-sampled eta* > 0.
    with_e = PAPER_B_ETA if PAPER_B_ETA in nonzero else (
        max(nonzero, key=lambda e: (sum(p["eta_star"] == e for p in pts), -e)) if nonzero else None)
    shown = [e for e in (0.0, with_e) if e is not None and e in etas]
    use = [p for p in pts if p["eta_star"] in shown]
    fits, _ = latest_fits(store, runs={p["run"] for p in pts})
    fig, ax = plt.subplots(figsize=(6.5, 4.6))
    colours = {0.0: "tab:blue", with_e: "tab:red"}
    for e in shown:
        for d, mk, ls in (("advancing", "o", "-"), ("receding", "s", "--")):
            g = [p for p in use if p["eta_star"] == e and p["direction"] == d]
            if not g:
                continue
            errbar(ax, [p["ca"] for p in g], [p["theta_d"] for p in g], np.array([p["err"] for p in g]),
                   fmt=mk, color=colours[e], mfc=colours[e] if d == "advancing" else "none",
                   label=f"{d}, {eta_label(e)}")
            f = fits.get((e, d))
            if f:
                ca = fit_ca_grid(f["res"], g)
                ax.plot(ca, fit_theta(f["res"], ca), ls, color=colours[e], lw=1,
                        label=f"fit #{f['id']}: B = {fnum(f['res']['B']):.3g}")
    log_axes(ax, "Ca (–)", "θd (deg)")
    ax.legend(fontsize=7)
    ax.set_title("θd against Ca with and without the interfacial viscous force (Fig. 6)")
    notes = [skipped_note(skip)]
    if 0.0 not in etas:
        notes.append("no run without the interfacial viscous force (η* = 0)")
    if not nonzero:
        notes.append("no run with η* > 0")
    left = sorted(set(etas) - set(shown))
    if left:
        notes.append(f"η* = {', '.join(f'{e:g}' for e in left)} Pa s are in Fig. 8")
    shown_fits = [f for k, f in fits.items() if k[0] in shown]
    return {"fig": fig, "caption": "; ".join(n for n in notes if n) + ("." if any(notes) else ""),
            "tables": [point_table(use), fits_table(shown_fits)],
            "prov": store.provenance([p["run"] for p in use])}


def fig_density(ctx):
    store = ctx["store"]
    pts, skip = tube_points(store)
    if not pts:
        raise NoData("no tube run with a measured θd and Ca > 0: run "
                     f"`dca study studies/presets/fig6_fast.json --db {ctx['db']}` and "
                     f"`dca fit --db {ctx['db']} --study fig6_fast`")
    groups = {}
    for p in pts:
        groups.setdefault((p["eta_star"], p["direction"]), []).append(p)
    key = (PAPER_B_ETA, "advancing") if (PAPER_B_ETA, "advancing") in groups else \
        max(sorted(groups), key=lambda k: len(groups[k]))
    runs = groups[key]
    # The histogram is of plain |cos θ − cos θs|: prefer a plain fit, else convert a normalised one.
    shown_runs = {p["run"] for p in runs}
    cands = [f for f in store.fits("power_law") if usable_fit(f)
             and (eta_key(f["res"]["eta_star"]), f["res"]["direction"]) == key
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
                     f"{eta_label(key[0])}")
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
        tab = [fits_table([fit])]
    log_axes(ax, "Ca (–)", "|cos θ − cos θs| (–)", logy=True)
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title(f"Stable samples, {key[1]}, {eta_label(key[0])} (Fig. 7)")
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
    etas = sorted({p["eta_star"] for p in pts})
    cmap = plt.get_cmap("viridis")
    colour = {e: cmap(i / max(1, len(etas) - 1) * 0.9) for i, e in enumerate(etas)}
    fits, _ = latest_fits(store, runs={p["run"] for p in pts})
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.2), sharey=True)
    for ax, d in zip(axes, DIRECTIONS):
        any_d = False
        for e in etas:
            g = [p for p in pts if p["eta_star"] == e and p["direction"] == d]
            if not g:
                continue
            any_d = True
            errbar(ax, [p["ca"] for p in g], [p["theta_d"] for p in g], np.array([p["err"] for p in g]),
                   fmt="o", color=colour[e], label=eta_label(e))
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
    fig.suptitle("θd against Ca for each η* (Fig. 8); lines: latest power-law fit per η*")
    return {"fig": fig, "caption": skipped_note(skip),
            "tables": [point_table(pts), fits_table(list(fits.values()))],
            "prov": store.provenance([p["run"] for p in pts])}


def fig_normalised(ctx):
    store, data = ctx["store"], ctx["data"]
    pts, skip = tube_points(store)
    fits, bad = latest_fits(store, runs={p["run"] for p in pts} if pts else None)
    if not pts and not fits:
        raise NoData("no tube runs and no power_law fits: run "
                     f"`dca study studies/presets/fig6_fast.json --db {ctx['db']}` and "
                     f"`dca fit --db {ctx['db']} --study fig6_fast --form normalised`")
    keys = sorted({(p["eta_star"], p["direction"]) for p in pts} | set(fits))
    etas = sorted({k[0] for k in keys})
    cmap = plt.get_cmap("viridis")
    colour = {e: cmap(i / max(1, len(etas) - 1) * 0.9) for i, e in enumerate(etas)}
    fig, ax = plt.subplots(figsize=(7.5, 7), layout="constrained")
    rows, nonpos, drawn = [], 0, 0
    for e, d in keys:
        ts, src = theta_s_for(fits, pts, e, d)
        g = [p for p in pts if p["eta_star"] == e and p["direction"] == d]
        if g and math.isfinite(ts):
            cs = math.cos(math.radians(ts))
            xs = [abs(math.cos(math.radians(p["theta_d"])) - cs) / (1 + cs) for p in g]
            c = [p["ca"] for p, v in zip(g, xs) if v > 0]
            nonpos += sum(v <= 0 for v in xs)
            drawn += len(c)
            ax.plot(c, [v for v in xs if v > 0], "o" if d == "advancing" else "s", color=colour[e],
                    mfc=colour[e] if d == "advancing" else "none", label=f"{d}, {eta_label(e)}")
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
                # Its two branches do not meet at Ca = 1e-3 (README "Fits and inversion"): where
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
    tabs = [("Points", ["run", "direction", "η* (Pa s)", "Ca (–)", "θd (deg)", "θs (deg)",
                        "θs from", "x (–)"], rows), fits_table(list(fits.values()))]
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
    fits, bad = latest_fits(store, with_form=True, runs={p["run"] for p in pts} if pts else None)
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
    for d, b in PAPER_B.items():
        aB.plot([PAPER_B_ETA], [b], "*", ms=12, color="r" if d == "advancing" else "m",
                label=f"paper B, {d} ({b})")
    allA = [fnum(f["res"]["A"]) for f in fits.values()]
    if all(a > 0 for a in allA):
        aA.set_yscale("log")
        plain_log(aA.yaxis)
    for ax, name in ((aA, "A (–)"), (aB, "B (–)")):
        ax.set_xlabel("η* (Pa s)")
        ax.set_ylabel(name)
        ax.grid(alpha=0.25, which="both")
    fig.legend(fontsize=7, loc="lower center", ncol=4)
    aA.set_title("A of |cos θd − cos θs| = A·Ca^B")
    aB.set_title("B")
    fig.suptitle("Power-law coefficients against η* (Fig. 12): latest fit per η*, direction, form, space")
    note = f"{len(fits)} fits in {len(series)} series"
    if bad:
        note += f"; fits #{', #'.join(map(str, bad))} skipped (missing or non-finite A, B, θs)"
    return {"fig": fig, "caption": note + ".", "tables": [fits_table(list(fits.values()))],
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
    lab = [p for p in r.get("lab") or [] if isinstance(p, dict) and ok(p.get("ca"), p.get("theta_d"))]
    prof = r.get("profile") or {}
    pe = np.array([fnum(v) for v in prof.get("eta_star") or []])
    pm = np.array([fnum(v) for v in prof.get("misfit") or []])
    if not lab or len(pe) == 0 or len(pe) != len(pm):
        raise ValueError(f"inversion #{f['id']}: needs 'lab' points and a 'profile' with eta_star and "
                         "misfit of equal length")
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(10, 4.2))
    sig = np.array([fnum(p.get("sigma")) for p in lab])
    errbar(a0, [p["ca"] for p in lab], [p["theta_d"] for p in lab], np.where(sig > 0, sig, 0),
           fmt="ko", label=f"lab: {os.path.basename(str(r.get('target', '?')))}")
    cv = r.get("curve") or {}
    cc = np.array([fnum(v) for v in cv.get("ca") or []])
    ct = np.array([fnum(v) for v in cv.get("theta_d") or []])
    best, misfit = fnum(r.get("eta_star")), fnum(r.get("misfit"))
    if len(cc) and len(cc) == len(ct):
        a0.plot(cc, ct, "r-", label=f"surrogate at η* = {fmt(best)} Pa s")
    log_axes(a0, "Ca (–)", "θd (deg)")
    a0.legend(fontsize=7)
    a0.set_title(f"lab curve and fitted model ({r.get('direction', '?')})")
    a1.plot(pe, pm, "-", color="tab:blue", label="misfit profile")
    iv = dig(r, "interval", "eta_star")
    if isinstance(iv, list) and len(iv) == 2 and ok(iv[0], iv[1]):
        a1.axvspan(iv[0], iv[1], color="tab:orange", alpha=0.2,
                   label=f"interval [{fmt(fnum(iv[0]))}, {fmt(fnum(iv[1]))}] Pa s")
    if ok(best, misfit):
        a1.plot([best], [misfit], "r*", ms=12, label=f"best η* = {fmt(best)} Pa s")
    ver = r.get("verification")
    if isinstance(ver, dict) and ok(ver.get("eta_star"), ver.get("misfit")):
        a1.plot([ver["eta_star"]], [ver["misfit"]], "gD", label="verification (simulated)")
    steps = [s for s in dig(r, "refinement", "steps") or [] if isinstance(s, dict)]
    sm = [(s.get("eta_star"), s.get("simulated_misfit")) for s in steps if ok(s.get("eta_star"),
                                                                          s.get("simulated_misfit"))]
    if sm:
        a1.plot(*zip(*sm), "kx", label="refinement simulations")
    a1.set_xlabel("η* (Pa s)")
    a1.set_ylabel(f"misfit, {r.get('misfit_units', 'units unknown')}")
    a1.grid(alpha=0.25)
    a1.legend(fontsize=7)
    a1.set_title("misfit against η*")
    fig.suptitle(f"Inversion #{f['id']}: the η* that best matches a lab curve")
    cap = (f"Target {r.get('target', '?')}, {r.get('direction', '?')}; best η* = {fmt(best)} Pa s"
           f"{' (at a bound of the fitted range)' if r.get('at_bound') else ''}, misfit {fmt(misfit)} "
           f"{r.get('misfit_units', '')}; refinement: {dig(r, 'refinement', 'stop_reason') or '–'}; "
           + (f"verification misfit {fmt(fnum(ver.get('misfit')))} at η* = {fmt(fnum(ver.get('eta_star')))}."
              if isinstance(ver, dict) else "no verification stored."))
    tabs = [("Lab points", ["Ca (–)", "θd (deg)", "σ (deg)"],
             [[p.get("ca"), p.get("theta_d"), p.get("sigma")] for p in lab]),
            ("Surrogate fits", ["fit id", "η* (Pa s)", "A", "B", "θs (deg)", "study"],
             [[s.get("fit_id"), s.get("eta_star"), s.get("A"), s.get("B"), s.get("theta_s"), s.get("study")]
              for s in dig(r, "surrogate", "fits") or [] if isinstance(s, dict)]),
            ("Refinement steps", ["η* (Pa s)", "reason", "predicted misfit", "simulated misfit",
                                  "best after", "misfit after"],
             [[s.get("eta_star"), s.get("reason"), s.get("predicted_misfit"), s.get("simulated_misfit"),
               s.get("best_after"), s.get("misfit_after")] for s in steps]),
            ("Misfit profile", ["η* (Pa s)", "misfit"], [[a, b] for a, b in zip(pe.tolist(), pm.tolist())])]
    return {"fig": fig, "caption": cap, "tables": tabs,
            "prov": store.provenance(f["run_ids"], [r.get("study")])}


# Reference setting per accuracy lever: the converged end of its range.
LEVER_RULES = {
    "kernel.cutoff_over_h": "max", "forces.pair_force.cutoff_over_h": "max",
    "time.cfl_sound": "min", "time.cfl_force": "min", "time.cfl_viscous": "min",
    "resolution.L0": "min", "numerics.pair_precision": "double", "numerics.mass_scaling": "min",
    "probes.tube.stop_stderr": "zero", "numerics.cells_per_radius": "any",
}
MEASURE = {"droplet": ("gamma", "γ", "N/m"), "sessile": ("theta_s", "θs", "deg"),
           "tube": ("theta_d", "θd", "deg")}


def lever_reference(lever_keys, entries):
    """entries: dicts with 'rvalue' (the lever's value), 'wall', 'run'; returns (entry, rule used)."""
    rule = next((LEVER_RULES[k] for k in lever_keys if k in LEVER_RULES), None)
    nums = [e for e in entries if ok(e["rvalue"])]
    if rule == "max" and nums:
        return max(nums, key=lambda e: (e["rvalue"], e["run"])), "largest setting"
    if rule == "min" and nums:
        return min(nums, key=lambda e: (e["rvalue"], e["run"])), "smallest setting"
    if rule == "zero" and nums:
        z = [e for e in nums if e["rvalue"] == 0]
        return (z[0], "setting 0") if z else (min(nums, key=lambda e: e["rvalue"]), "smallest setting")
    if rule == "double":
        d = [e for e in entries if e["rvalue"] == "double"]
        if d:
            return d[0], "double precision"
    why = "exact lever (any setting; the slowest taken)" if rule == "any" else \
        "no rule for this lever: the run with the largest wall time"
    return max(entries, key=lambda e: (fnum(e["wall"]), e["run"])), why


def lever_of(study_name, point, scene):
    """The lever a levers_* run varies, and its setting. The study is named levers_LEVER,
    levers_PREFIX_LEVER (tube_numerics.pair_precision) or levers_LEVER__SETTING (one study per
    resolution, with an empty point): the name picks the point's key among linked ones, and a
    point without the key has its setting read from the resolved scene."""
    base = study_name[len("levers_"):].split("__")[0]
    keys = sorted(k for k in point if k != "repeat")
    named = [k for k in keys if base == k or base.endswith("_" + k)]
    if named:
        return named[0], point[named[0]]
    if len(keys) == 1:
        return keys[0], point[keys[0]]
    if keys:
        rk = next((k for k in keys if k in LEVER_RULES), keys[0])
        return " & ".join(keys), point[rk]
    for i in [-1] + [j for j, c in enumerate(base) if c == "_"]:
        path = base[i + 1:]
        v = dig(scene, *path.split("."))
        if isinstance(v, (int, float, str)) and not isinstance(v, bool):
            return path, v
    return base, None


def fig_speed_error(ctx):
    store = ctx["store"]
    latest = {}
    for sid, s in store.studies.items():
        if s["name"].startswith("levers_"):
            latest[s["name"]] = sid  # ids ascend: the last row of a name is its latest spec
    levers = {}
    for name, sid in sorted(latest.items()):
        for lsid, rid, point in store.links:
            if lsid != sid or rid not in store.runs:
                continue
            run = store.runs[rid]
            probe = probe_of(run)
            qkey = MEASURE.get(probe, (None,))[0]
            lever, setting = lever_of(name, point, run["scene"])
            val = fnum(run["summary"].get(qkey)) if qkey and run["termination"] not in FAILED else math.nan
            ents = levers.setdefault((lever, probe), [])
            if any(e["run"] == rid for e in ents):
                continue  # one run in two studies of one lever
            ents.append({"run": rid, "setting": setting, "rvalue": setting, "wall": fnum(run["wall_s"]),
                         "value": val, "keys": lever.split(" & "), "term": run["termination"], "study": name})
    if not levers:
        raise NoData("no study named levers_* in the store: run the levers suite "
                     f"(`dca study studies/presets/levers_quick.json --db {ctx['db']}`)")
    quantities = sorted({MEASURE.get(k[1], (None, "?", ""))[1:] for k in levers})
    fig = plt.figure(figsize=(6.5 * len(quantities), 5.2))
    gs = fig.add_gridspec(2, len(quantities), height_ratios=[5, 1], hspace=0.08)
    axes = {}
    for j, q in enumerate(quantities):
        main = fig.add_subplot(gs[0, j])
        strip = fig.add_subplot(gs[1, j], sharex=main)
        axes[q] = (main, strip, [])
    rows, machines, all_ids = [], [], []
    for i, ((lever, probe), ents) in enumerate(sorted(levers.items())):
        name = ", ".join(sorted({e["study"] for e in ents}))
        qkey, qsym, unit = MEASURE.get(probe, (None, "?", ""))
        main, strip, ys = axes[(qsym, unit)]
        ents.sort(key=lambda e: ((0, fnum(e["rvalue"]), "") if ok(e["rvalue"]) else (1, 0, str(e["rvalue"])),
                                 e["run"]))
        all_ids += [e["run"] for e in ents]
        good = [e for e in ents if math.isfinite(e["value"])]
        keys = ents[0]["keys"]
        ref, why = lever_reference(keys, good) if good else (None, "no run with a value")
        for e in ents:
            err = e["value"] - ref["value"] if ref else math.nan
            rel = 100 * err / ref["value"] if ref and qkey == "gamma" and ref["value"] else math.nan
            e["err"], e["rel"] = err, rel
            rows.append([lever, e["setting"], e["run"], store.runs[e["run"]]["threads"], e["wall"],
                         e["value"] if math.isfinite(e["value"])
                         else f"failed ({e['term']})" if e["term"] in FAILED else "–",
                         err, rel, ref["wall"] / e["wall"] if ref and e["wall"] > 0 else None,
                         "reference" if e is ref else ""])
        c = f"C{i % 10}"
        # γ errors are compared relative (%), angle errors in degrees.
        mag = [(e, abs(e["rel"] if qkey == "gamma" else e["err"])) for e in good if e is not ref]
        pos = [(e, v) for e, v in mag if v > 0]
        main.plot([e["wall"] for e, _ in pos], [v for _, v in pos], "o-", color=c, label=lever)
        for e, v in pos:
            main.annotate(fmt(e["setting"]), (e["wall"], v), textcoords="offset points", xytext=(4, 3),
                          fontsize=7, color=c)
        ys += [v for _, v in pos]
        for e in [ref] * bool(ref) + [e for e, v in mag if v == 0]:
            strip.plot([e["wall"]], [0], "D" if e is ref else "o", color=c, mfc="none" if e is ref else c)
            strip.annotate(("ref " if e is ref else "") + fmt(e["setting"]), (e["wall"], 0),
                           textcoords="offset points", xytext=(4, 10 * (i % 3) - 10), fontsize=7,
                           color=c)  # staggered: levers often share the reference run's wall time
        m = sorted({(store.runs[e["run"]]["threads"], store.runs[e["run"]]["build_type"],
                     store.runs[e["run"]]["engine_version"], store.runs[e["run"]]["git_hash"]) for e in ents})
        machines.append([lever, name, why, ref["setting"] if ref else None,
                         "; ".join(f"{t} threads, {b}, dca {v} ({g})" for t, b, v, g in m)])
    for (qsym, unit), (main, strip, ys) in axes.items():
        main.set_xscale("log")
        plain_log(main.xaxis)
        if ys:
            main.set_yscale("log")
            plain_log(main.yaxis)
        main.set_ylabel(f"|{qsym} − reference| " + ("(%)" if qsym == "γ" else f"({unit})"))
        main.grid(alpha=0.25, which="both")
        main.legend(fontsize=7)
        main.tick_params(which="both", labelbottom=False)
        main.set_title(f"speed against error: {qsym}")
        strip.set_yticks([0])
        strip.set_yticklabels(["0 (ref.)"])
        strip.set_ylim(-1, 1.5)
        strip.set_xlabel("wall time of the run (s)")
        strip.grid(alpha=0.25, axis="x", which="both")
    return {"fig": fig, "caption": f"{len(levers)} lever(s); the reference of each lever is drawn on "
                                   "the strip below its panel (error 0 cannot be shown on a log axis).",
            "tables": [("Reference and machine per lever", ["lever", "study", "reference rule",
                                                             "reference setting", "runs made with"],
                        machines),
                       ("Runs (compare wall times at equal threads)",
                        ["lever", "setting", "run", "threads", "wall (s)", "value", "error",
                         "relative (%)", "speed-up vs ref.", ""], rows)],
            "prov": store.provenance(all_ids)}


FIGURES = [
    ("fig3b_gamma_alpha1", "Fig. 3b: surface tension γ against α1", fig_gamma_alpha1),
    ("fig4b_theta_alpha2", "Fig. 4b: static contact angle θs against α2", fig_theta_alpha2),
    ("fig4a_sessile_snapshot", "Fig. 4a: sessile drop, final particles and fitted circles",
     fig_sessile_snapshot),
    ("fig5_tube_snapshot", "Fig. 5: capillary tube, final particles and fitted meniscus", fig_tube_snapshot),
    ("fig6_theta_ca", "Fig. 6: θd against Ca with and without the interfacial viscous force", fig_theta_ca),
    ("fig7_density", "Fig. 7: density of stable samples, |cos θ − cos θs| against Ca", fig_density),
    ("fig8_theta_ca_eta", "Fig. 8: θd against Ca for each η*", fig_theta_ca_eta),
    ("fig11_normalised", "Fig. 11: normalised fits beside the empirical correlations", fig_normalised),
    ("fig12_A_B_eta", "Fig. 12: A and B against η*", fig_A_B_eta),
    ("fig13_collapse", "Fig. 13: θd against Ca for several bulk viscosities (η*/η collapse)",
     fig_collapse),
    ("inversion", "Inversion: the η* that matches a lab curve", fig_inversion),
    ("speed_error", "Speed against error: the accuracy levers", fig_speed_error),
]


# ----------------------------------------------------------------------------- output

def html_table(title, headers, rows):
    e = html.escape
    out = [f"<table><caption>{e(title)}</caption><tr>" +
           "".join(f"<th>{e(h)}</th>" for h in headers) + "</tr>"]
    for r in rows[:MAX_ROWS]:
        out.append("<tr>" + "".join(f"<td>{e(fmt(v))}</td>" for v in r) + "</tr>")
    out.append("</table>")
    if len(rows) > MAX_ROWS:
        out.append(f"<p class='note'>first {MAX_ROWS} of {len(rows)} rows shown</p>")
    return "\n".join(out)


def prov_text(p):
    studies = ", ".join(p["studies"]) if p["studies"] else "no study linked"
    return (f"Data: {studies}; {p['runs']} run(s), {p['samples']} sample(s), "
            f"total run wall time {p['wall_s']:.1f} s.")


def render_figure(name, title, func, ctx, figdir):
    entry = {"name": name, "title": title, "status": "no data", "message": "", "png": None, "svg": None,
             "studies": [], "runs": 0, "samples": 0, "wall_s": 0.0}
    for ext in ("png", "svg"):  # a figure that has no data now must not show a stale file
        old = os.path.join(figdir, f"{name}.{ext}")
        if os.path.exists(old):
            os.remove(old)
    result, fig = None, None
    try:
        result = func(ctx)
        fig = result["fig"]
        png, svg = os.path.join(figdir, name + ".png"), os.path.join(figdir, name + ".svg")
        fig.savefig(png, dpi=110, metadata={"Software": "dca report"})
        fig.savefig(svg, metadata={"Date": None, "Creator": "dca report"})
        entry.update(status="ok", png=f"figures/{name}.png", svg=f"figures/{name}.svg",
                     message=result.get("caption") or "", **result["prov"])
    except NoData as e:
        entry["message"] = str(e)
        result = None
    except Exception as e:  # one broken figure must not take the report down
        entry["message"] = f"could not draw: {type(e).__name__}: {e}"
        print(f"report.py: {name}: {entry['message']}", file=sys.stderr)
        result = None
    finally:
        if fig is not None:
            plt.close(fig)
        plt.close("all")
    return entry, result


def engine_summary(store):
    out = {}
    for r in store.runs.values():
        v = out.setdefault(r["engine_version"], {"runs": 0, "git": set(), "build": set()})
        v["runs"] += 1
        v["git"].add(r["git_hash"])
        v["build"].add(r["build_type"])
    return [f"{v} ({d['runs']} runs; commits {', '.join(sorted(map(str, d['git'])))}; "
            f"{', '.join(sorted(map(str, d['build'])))})" for v, d in sorted(out.items())]


CSS = """body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em;color:#222}
section{border-top:1px solid #ccc;margin-top:1.5em}img{max-width:100%;height:auto;border:1px solid #eee}
table{border-collapse:collapse;font-size:12px;margin:.6em 0}td,th{border:1px solid #ccc;padding:2px 6px;
text-align:right}caption{text-align:left;font-weight:bold;padding:2px 0}.missing{color:#a00;font-weight:bold}
.note{color:#555;font-size:12px}code{background:#f4f4f4;padding:0 3px}header p{margin:.2em 0}"""

SCRIPT = """<script>
window.addEventListener('load', function () {
  var imgs = document.getElementsByTagName('img'), n = 0;
  for (var i = 0; i < imgs.length; i++) if (imgs[i].complete && imgs[i].naturalWidth > 0) n++;
  var s = n + '/' + imgs.length;
  document.body.dataset.imagesLoaded = s;
  document.getElementById('image-check').textContent = 'images loaded: ' + s;
});
</script>"""


def md_code(text):
    """Backquoted commands in messages become <code>; everything else is escaped."""
    parts = html.escape(text).split("`")
    return "".join(f"<code>{p}</code>" if i % 2 else p for i, p in enumerate(parts))


def write_html(path, store, data, entries, results, generated):
    e = html.escape
    eng = dig(data, "engine", "version") if data else None
    eng_line = (f"dca {e(str(eng))} (commit {e(str(dig(data, 'engine', 'git_hash') or '?'))})"
                if eng else "unknown (no --data file from <code>dca report</code>)")
    runs_eng = engine_summary(store)
    h = ["<!DOCTYPE html>", "<html lang='en'><head><meta charset='utf-8'>",
         "<title>dca report</title>", f"<style>{CSS}</style></head><body>",
         "<header><h1>dca report</h1>",
         f"<p>Store: <code>{e(os.path.abspath(store.path))}</code> (schema version {store.version}, "
         f"{len(store.runs)} runs, {len(store.studies)} study rows)</p>",
         f"<p>Generated: {e(generated)}</p>", f"<p>Report engine: {eng_line}</p>",
         "<p>Engine versions in runs.engine_version: " +
         (e("; ".join(runs_eng)) if runs_eng else "none (no runs)") + "</p>",
         "<p id='image-check'>images loaded: (checking)</p></header>", "<nav><ul>"]
    for ent in entries:
        h.append(f"<li><a href='#{ent['name']}'>{e(ent['title'])}</a> — "
                 f"{'drawn' if ent['status'] == 'ok' else 'no data'}</li>")
    h.append("</ul></nav>")
    for ent, res in zip(entries, results):
        h.append(f"<section id='{ent['name']}'><h2>{e(ent['title'])}</h2>")
        if ent["status"] == "ok":
            h.append(f"<img src='{ent['png']}' alt='{e(ent['title'])}'>")
            h.append(f"<p><a href='{ent['svg']}'>SVG</a></p>")
            h.append(f"<p class='caption'>{md_code(ent['message'])} {e(prov_text(ent))}</p>")
            for t in res.get("tables") or []:
                h.append(html_table(*t))
        else:
            h.append(f"<p class='missing'>{md_code(ent['message'])}</p>")
        h.append("</section>")
    h += [SCRIPT, "</body></html>"]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(h) + "\n")


def main(argv=None):
    ap = argparse.ArgumentParser(description="HTML report of a dca store (figures of Bao et al.)")
    ap.add_argument("--db", required=True, help="the SQLite store (opened read-only)")
    ap.add_argument("--out", required=True, help="output folder: index.html, figures/, report.json")
    ap.add_argument("--data", help="JSON written by `dca report`: engine version, correlations")
    ap.add_argument("--quiet", action="store_true", help="print nothing on success")
    a = ap.parse_args(argv)
    try:
        store = Store(a.db)
    except (ValueError, sqlite3.Error) as err:
        print(f"report.py: error: {err}", file=sys.stderr)
        return 2
    data = None
    if a.data:
        try:
            with open(a.data, encoding="utf-8") as f:
                data = json.load(f)
            if not isinstance(data, dict):
                raise ValueError("not a JSON object")
        except (OSError, ValueError) as err:
            print(f"report.py: error: --data '{a.data}': {err}", file=sys.stderr)
            return 2
    figdir = os.path.join(a.out, "figures")
    os.makedirs(figdir, exist_ok=True)
    generated = (data or {}).get("generated") or \
        datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    # "db" goes into the commands the no-data messages suggest: quoted for a shell.
    ctx = {"store": store, "data": data, "db": shlex.quote(a.db)}
    entries, results = [], []
    for name, title, func in FIGURES:
        ent, res = render_figure(name, title, func, ctx, figdir)
        entries.append(ent)
        results.append(res)
    write_html(os.path.join(a.out, "index.html"), store, data, entries, results, str(generated))
    with open(os.path.join(a.out, "report.json"), "w", encoding="utf-8") as f:
        json.dump(entries, f, indent=1)
        f.write("\n")
    store.con.close()
    drawn = sum(x["status"] == "ok" for x in entries)
    if not a.quiet:
        print(f"report: {drawn}/{len(entries)} figures drawn, {os.path.join(a.out, 'index.html')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
