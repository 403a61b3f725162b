"""The report's read-only view of a dca store, and the tube points and fits its figures draw."""
import math
import os
import sqlite3
import urllib.parse

import numpy as np

from report_common import (DIRECTIONS, FAILED, dig, dir_of, eta_key, fnum, jload, lever_of, lever_sym,
                           ok, probe_of)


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
            # runs.physics_version exists from schema version 4 on; older runs read as 0.
            has_pv = any(c[1] == "physics_version" for c in q("PRAGMA table_info(runs)"))
            pv = "physics_version" if has_pv else "0"
            for row in q("SELECT id, scene_name, scene_json, engine_version, git_hash, build_type,"
                         " threads, wall_s, steps, particles, termination, summary_json, " + pv +
                         " FROM runs ORDER BY id"):
                keys = ("id", "scene_name", "scene", "engine_version", "git_hash", "build_type",
                        "threads", "wall_s", "steps", "particles", "termination", "summary",
                        "physics_version")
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
        es = eta_key(es) if ok(es) else 0.0
        friction = dig(r["scene"], "forces", "contact_line_friction")
        z = dig(friction, "zeta") if isinstance(friction, dict) else None
        z = eta_key(z) if ok(z) else 0.0
        lever = "zeta" if isinstance(friction, dict) else "eta_star"
        lam = dig(r["scene"], "forces", "laminar_viscosity")
        slip = dig(lam, "slip_length") if isinstance(lam, dict) and lam.get("wall") == "navier" else 0.0
        pts.append({"run": r["id"], "ca": ca, "theta_d": td, "err": fnum(s.get("theta_d_stderr")),
                    "slip": eta_key(slip) if ok(slip) else 0.0, "eta_star": es, "zeta": z, "lever_name": lever,
                    "lever": z if lever == "zeta" else es, "direction": dir_of(r),
                    "eta": eta_key(dig(r["scene"], "material", "eta")), "speed": fnum(
                        s.get("substrate_speed")),
                    "wetting": wetting_of(r), "bulk": bulk_of(r)})
    # One curve is one wettability: runs at another (alpha1, alpha2) (a calibrated sweep
    # beside a preset's default, say) would put two static angles on one plot. Likewise one
    # bulk viscosity model: the paper's Monaghan term does not read η, the laminar one does
    # (fig13_laminar*.json), so their θd(Ca) are different curves.
    pts = keep_largest_group(pts, "wetting", skip)
    pts = keep_largest_group(pts, "bulk", skip)
    # One configuration: the paper's (drawn against η*) or the friction one (against ζ).
    pts = keep_largest_group(pts, "lever_name", skip)
    # One wall: a Navier slip length is a lever of its own (a grid over zeta and slip length).
    pts = keep_largest_group(pts, "slip", skip)
    pts.sort(key=lambda p: (p["lever"], p["direction"], p["ca"], p["run"]))
    return pts, skip


def keep_largest_group(pts, key, skip):
    """The points of the value of `key` with the most runs (ties: the latest run); the
    number left out and the value kept go to skip[key] and skip[key + "_kept"]."""
    counts = {}
    for p in pts:
        c = counts.setdefault(p[key], [0, 0])
        c[0] += 1
        c[1] = max(c[1], p["run"])
    if len(counts) <= 1:
        return pts
    keep = max(counts, key=lambda k: tuple(counts[k]))
    skip[key] = sum(1 for p in pts if p[key] != keep)
    skip[key + "_kept"] = keep
    return [p for p in pts if p[key] == keep]


def bulk_of(run):
    """The run's bulk viscosity: the scene's forces name at most one."""
    forces = dig(run["scene"], "forces") or {}
    if "laminar_viscosity" in forces:
        return "laminar"
    return "Monaghan" if "artificial_viscosity" in forces else "none"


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
    if skip.get("lever_name"):
        kept = "the friction configuration (against ζ)" if skip["lever_name_kept"] == "zeta" else \
            "the paper's configuration (against η*)"
        parts.append(f"{skip['lever_name']} tube run(s) of the other configuration left out (shown: "
                     f"{kept}, the one with the most runs)")
    if skip.get("slip"):
        parts.append(f"{skip['slip']} tube run(s) at another wall slip length left out (shown: slip "
                     f"length {skip['slip_kept']:g} m, the one with the most runs)")
    if skip.get("bulk"):
        parts.append(f"{skip['bulk']} tube run(s) with another bulk viscosity left out (shown: "
                     f"{skip['bulk_kept']}, the model with the most runs)")
    return "; ".join(parts)


def usable_fit(f):
    r = f["res"]
    return ok(r.get("A"), r.get("B"), r.get("theta_s"), r.get("eta_star")) and \
        r.get("direction") in DIRECTIONS


def latest_fits(store, with_form=False, runs=None, lever="eta_star"):
    """Latest usable power_law fit per (lever, direction[, form, space]): later rows supersede;
    the lever is eta_star or zeta (report_common.LEVERS).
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
        k = (eta_key(r.get(lever, 0.0)), r["direction"])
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
    g = [p for p in pts if p["lever"] == e and p["direction"] == d]
    if not g:
        return math.nan, "none"
    slow = min(g, key=lambda p: p["ca"])
    return slow["theta_d"], f"slowest run #{slow['run']} (no fit)"


def point_table(pts):
    sym = lever_sym(lever_of(pts))
    return ("Runs", ["run", "direction", f"{sym} (Pa s)", "η (Pa s)", "speed (m/s)", "Ca (–)",
                     "θd (deg)", "± stderr (deg)"],
            [[p["run"], p["direction"], p["lever"], p["eta"], p["speed"], p["ca"],
              p["theta_d"], p["err"]] for p in pts])


def fits_table(fits, lever="eta_star"):
    rows = []
    for f in fits:
        r = f["res"]
        rows.append([f["id"], r.get(lever), r.get("direction"), r.get("form"), r.get("space"),
                     r.get("A"), r.get("A_stderr"), r.get("B"), r.get("B_stderr"), r.get("cor"),
                     r.get("theta_s"), r.get("n"), r.get("study")])
    return ("Power-law fits (fits, kind power_law)",
            ["fit id", f"{lever_sym(lever)} (Pa s)", "direction", "form", "space", "A", "± A", "B", "± B", "COR",
             "θs (deg)", "n", "study"], rows)
