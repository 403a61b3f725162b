#!/usr/bin/python3
"""Tests of reports/report.py against stores made by dca and filled with fake rows.

    /usr/bin/python3 reports/test_report.py --dca PATH_TO_DCA [unittest options]

dca makes the stores (so their schema is the real one); sqlite3 then adds
calibrations, tube/sessile/lever runs, samples, snapshots and fits in the
shapes db/SCHEMA.md documents. Without --dca, build/cli/dca of this checkout
is used; without that binary the tests are skipped.
"""
import argparse
import hashlib
import json
import math
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
REPORT = HERE / "report.py"
TINY = ROOT / "tests" / "data" / "tiny_study.json"
DCA = str(ROOT / "build" / "cli" / "dca")
FIGURES = ["fig3b_gamma_alpha1", "fig4b_theta_alpha2", "fig4a_sessile_snapshot", "fig5_tube_snapshot",
           "fig6_theta_ca", "fig7_density", "fig8_theta_ca_eta", "fig11_normalised", "fig12_A_B_eta",
           "fig13_collapse", "inversion", "speed_error"]
SNAPSHOTS_SQL = """CREATE TABLE IF NOT EXISTS snapshots (
  run_id INTEGER PRIMARY KEY REFERENCES runs(id), t REAL NOT NULL, n INTEGER NOT NULL,
  x BLOB NOT NULL, y BLOB NOT NULL, phase BLOB NOT NULL)"""
L0 = 2.5e-5
THETA_S = 67.0
GAMMA = 0.26


def run_report(db, out, *extra):
    return subprocess.run([sys.executable, str(REPORT), "--db", str(db), "--out", str(out), *extra],
                          capture_output=True, text=True, timeout=300)


def dca(*args):
    r = subprocess.run([DCA, *map(str, args)], capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        raise RuntimeError(f"dca {' '.join(map(str, args))} failed ({r.returncode}): {r.stderr}")


def sha(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


class Faker:
    """Adds rows to a store that dca created, in the column lists of db/schema.cpp."""

    def __init__(self, path):
        self.con = sqlite3.connect(path)
        self.con.execute(SNAPSHOTS_SQL)  # schema 2 stores lack it; schema 3 ones already have it
        self.n = 0

    def run(self, scene, summary, wall_s=5.0, termination="steady", threads=2):
        self.n += 1
        cur = self.con.execute(
            "INSERT INTO runs (hash, scene_name, scene_json, engine_version, git_hash, build_type,"
            " threads, started, finished, wall_s, steps, t_end, particles, termination, detail,"
            " summary_json, warnings_json) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
            (f"fake{self.n:04d}", scene["name"], json.dumps(scene), "0.1.0", "fakecommit", "Release",
             threads, "2026-12-13T20:00:00Z", "2026-12-13T20:01:00Z", wall_s, 1000, 0.01, 7000,
             termination, "", json.dumps(summary), "[]"))
        return cur.lastrowid

    def study(self, name, typ="sweep"):
        return self.con.execute(
            "INSERT INTO studies (name, type, spec_json, spec_hash, created) VALUES (?,?,?,?,?)",
            (name, typ, json.dumps({"name": name}), hashlib.sha256(name.encode()).hexdigest(),
             "2026-12-13T20:00:00Z")).lastrowid

    def link(self, study_id, run_id, point):
        self.con.execute("INSERT INTO study_runs VALUES (?,?,?)", (study_id, run_id, json.dumps(point)))

    def samples(self, run_id, datas):
        for seq, d in enumerate(datas):
            self.con.execute("INSERT INTO samples (run_id, seq, t, step, theta_mean, ca, data_json)"
                             " VALUES (?,?,?,?,?,?,?)",
                             (run_id, seq, 1e-3 * seq, 20 * seq, d.get("theta_mean"), d.get("ca"),
                              json.dumps(d)))

    def row(self, table, study_id, kind, result, run_ids):
        rid = self.con.execute(f"INSERT INTO {table} (study_id, kind, result_json, created) VALUES"
                               " (?,?,?,?)", (study_id, kind, result if isinstance(result, str)
                                              else json.dumps(result), "2026-12-13T20:02:00Z")).lastrowid
        link = "calibration_runs" if table == "calibrations" else "fit_runs"
        for r in run_ids:
            self.con.execute(f"INSERT INTO {link} VALUES (?,?)", (rid, r))
        return rid

    def snapshot(self, run_id, x, y, phase):
        self.con.execute("INSERT INTO snapshots VALUES (?,?,?,?,?,?)",
                         (run_id, 0.01, len(x), np.asarray(x, "<f4").tobytes(),
                          np.asarray(y, "<f4").tobytes(), np.asarray(phase, "<u1").tobytes()))

    def close(self):
        self.con.commit()
        self.con.close()


def theta_model(ca, eta_star, direction):
    y = (1 + 100 * eta_star) * 0.5 * ca ** 0.6
    c = math.cos(math.radians(THETA_S)) + (-y if direction == "advancing" else y)
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def tube_meniscus(theta):
    """Walls at 0.25 and 1.45 mm, contact line at 2.8 mm: the circle meeting both walls at theta."""
    xl, xr, yc = 2.5e-4, 1.45e-3, 2.8e-3
    half = 0.5 * (xr - xl)
    R = half / math.cos(math.radians(theta))
    return {"circle_x": 0.5 * (xl + xr), "circle_y": yc + R * math.sin(math.radians(theta)), "radius": R,
            "x_wall_left": xl, "x_wall_right": xr, "y_contact_left": yc, "y_contact_right": yc,
            "theta_left": theta, "theta_right": theta, "theta_mean": theta}


def tube_particles(m):
    g = np.arange(0, 1.7e-3, L0) + L0 / 2
    h = np.arange(0, 4e-3, L0) + L0 / 2
    X, Y = np.meshgrid(g, h)
    X, Y = X.ravel(), Y.ravel()
    solid = (X < m["x_wall_left"]) | (X > m["x_wall_right"]) | (Y < 2.5e-4)
    R = m["radius"]
    surf = m["circle_y"] - np.sqrt(np.maximum(0, R * R - (X - m["circle_x"]) ** 2))
    liquid = ~solid & (Y < surf)
    keep = solid | liquid
    return X[keep], Y[keep], np.where(solid[keep], 1, 0)


def sessile_particles_and_fit(theta=65.0):
    yw, xm, a = 2.5e-4, 1.25e-3, 6e-4  # wall top, drop centre, contact half-width (m)
    R = a / math.sin(math.radians(theta))
    yc = yw - R * math.cos(math.radians(theta))
    g = np.arange(0, 2.5e-3, L0) + L0 / 2
    h = np.arange(0, 1.2e-3, L0) + L0 / 2
    X, Y = np.meshgrid(g, h)
    X, Y = X.ravel(), Y.ravel()
    solid = Y < yw
    liquid = ~solid & ((X - xm) ** 2 + (Y - yc) ** 2 < R * R)
    keep = solid | liquid
    fit = {"theta_left": theta, "theta_right": theta, "theta_mean": theta, "y_wall": yw,
           "x_contact_left": xm - a, "x_contact_right": xm + a, "rms_left": 1e-6, "rms_right": 1e-6}
    for s in ("left", "right"):
        fit.update({f"circle_x_{s}": xm, f"circle_y_{s}": yc, f"circle_r_{s}": R})
    return X[keep], Y[keep], np.where(solid[keep], 1, 0), fit


def fill_full_store(path):
    """Every figure's data, in the shapes of db/SCHEMA.md (copied from real rows of out/quick.db)."""
    f = Faker(path)
    rng = np.random.default_rng(1)
    droplets = [r[0] for r in f.con.execute("SELECT id FROM runs ORDER BY id")]
    a1 = [2e-5, 1.1e-4, 2e-4, 2.85e-4, 3.7e-4, 4.6e-4, 5.5e-4]
    st = {"scene": "free_droplet_quick", "study": "surface_tension_quick", "target_gamma": 0.28,
          "alpha1_for_target": 5.04e-4, "alpha1_for_target_interp": 5.34e-4, "wall_s": 10.3,
          "engine": {"version": "0.1.0", "git_hash": "fakecommit"},
          "model": {"kernel": {"cutoff_over_h": 3.0, "type": "gaussian"}, "pair_law": "tartakovsky_panchenko",
                    "resolution": {"L0": L0, "h_over_L0": 3.0}},
          "fit": {"slope": 508.0, "intercept": 0.0239, "r2": 0.979, "slope_stderr": 33.2,
                  "intercept_stderr": 0.011},
          "points": [{"alpha1": a, "gamma": 508 * a + 0.024 + 0.005 * math.sin(9 * a / 5.5e-4),
                      "gamma_std": 0.004, "pressure_bulk": 500.0, "radius": 4.1e-4, "shape_error": 0.01,
                      "steps": 1500, "t": 0.009, "termination": "steady", "wall_s": 2.5} for a in a1]}
    st["points"].append({"alpha1": 6e-4, "gamma": None, "gamma_std": None, "termination": "unstable_nan"})
    f.row("calibrations", f.study("surface_tension_quick", "surface_tension"), "surface_tension", st,
          droplets)
    sess_study = f.study("contact_angle_quick", "contact_angle")
    a2 = [1.6e-4, 2.4e-4, 3.2e-4, 3.7e-4, 4.3e-4, 4.8e-4]
    ca_points = []
    for a in a2:
        th = math.degrees(math.acos(max(-1, min(1, 3246.8 * a - 0.4977))))
        ca_points.append({"alpha2": a, "theta_s": th + 1.5, "theta_std": 0.3, "theta_left": th + 1,
                          "theta_right": th + 2, "rms_left": 1e-6, "rms_right": 1e-6, "foot_left": 0.0,
                          "foot_right": 0.0, "steps": 1400, "t": 0.008, "termination": "steady",
                          "wall_s": 1.2})
    sx, sy, sph, sfit = sessile_particles_and_fit()
    sess = f.run({"name": "sessile_droplet_quick", "resolution": {"L0": L0},
                  "probes": {"sessile": {"exclude_layers": 3.0, "fit_height_over_L0": 10.0}}},
                 {"theta_s": 65.0, "theta_std": 0.2}, wall_s=1.3)
    f.link(sess_study, sess, {"forces.pair_force.alpha2": 2.64e-4})
    f.samples(sess, [dict(sfit, theta_mean=65 + 0.1 * k) for k in range(5)])
    f.snapshot(sess, sx, sy, sph)
    f.row("calibrations", sess_study, "contact_angle",
          {"scene": "sessile_droplet_quick", "study": "contact_angle_quick", "alpha1": 5.34e-4,
           "target_theta": 65.0, "alpha2_for_target": 2.83e-4, "alpha2_for_target_interp": 2.64e-4,
           "fit": {"model": "cos(theta_s) = slope * alpha2 + intercept", "slope": 3246.8,
                   "intercept": -0.4977, "r2": 0.937}, "points": ca_points, "wall_s": 7.9,
           "engine": {"version": "0.1.0", "git_hash": "fakecommit"}}, [sess])

    sweep = f.study("fake_sweep")
    groups = {}
    cases = [(0.04, es, d, v) for es in (0.0, 0.003) for d in ("advancing", "receding") for v in (0.02, 0.08)]
    cases += [(eta, 0.075 * eta, "advancing", v) for eta in (0.013, 0.185) for v in (0.02, 0.08)]
    for eta, es, d, v in cases:
        ca = eta * v / GAMMA
        td = theta_model(ca, es, d)
        scene = {"name": "capillary_tube", "resolution": {"L0": L0}, "material": {"eta": eta},
                 "substrate": {"direction": d, "speed": v}, "probes": {"tube": {"gamma": GAMMA}},
                 "forces": {"artificial_viscosity": {"alpha": 1.0},
                            "interfacial_viscosity": {"eta_star": es}}}
        rid = f.run(scene, {"theta_d": td, "theta_d_stderr": 0.2, "ca": ca, "eta_star": es,
                            "substrate_speed": v, "gamma": GAMMA}, wall_s=10 + 100 * es)
        f.link(sweep, rid, {"forces.interfacial_viscosity.eta_star": es, "material.eta": eta,
                            "substrate.direction": d, "substrate.speed": v})
        data = [{"stable": int(k >= 5), "ca": ca * (1 + 0.05 * rng.standard_normal()),
                 "theta_mean": td + 0.3 * rng.standard_normal(), "v_t": v} for k in range(40)]
        data[-1].update(tube_meniscus(td), stable=1, ca=ca)
        f.samples(rid, data)
        groups.setdefault((es, d), []).append((rid, ca, td))
    # A run with the laminar bulk viscosity (fig13_laminar*.json): another curve, left out.
    lam = f.run({"name": "capillary_tube_laminar", "resolution": {"L0": L0}, "material": {"eta": 0.185},
                 "substrate": {"direction": "advancing", "speed": 0.02}, "probes": {"tube": {"gamma": GAMMA}},
                 "forces": {"laminar_viscosity": {"solid_pairs": 1},
                            "interfacial_viscosity": {"eta_star": 0.0139}}},
                {"theta_d": 76.6, "theta_d_stderr": 0.1, "ca": 0.0135, "eta_star": 0.0139,
                 "substrate_speed": 0.02, "gamma": GAMMA})
    f.link(sweep, lam, {"material.eta": 0.185})
    bad = f.run({"name": "capillary_tube", "probes": {"tube": {}}, "material": {"eta": 0.04},
                 "substrate": {"direction": "advancing", "speed": 0.15}}, {}, termination="unstable_nan")
    f.link(sweep, bad, {"substrate.speed": 0.15})
    tube = groups[(0.003, "advancing")][0][0]
    f.snapshot(tube, *tube_particles(tube_meniscus(groups[(0.003, "advancing")][0][2])))

    fit_ids = {}
    for (es, d), runs in sorted(groups.items()):
        if (es, d) not in ((0.0, "advancing"), (0.0, "receding"), (0.003, "advancing"), (0.003, "receding")):
            continue
        for form, space in (("plain", "log"), ("normalised", "linear")):
            A = (1 + 100 * es) * 0.5 / (1 + math.cos(math.radians(THETA_S)) if form == "normalised" else 1)
            res = {"eta_star": es, "direction": d, "theta_s": THETA_S, "theta_s_source": "given",
                   "A": A, "B": 0.6, "A_stderr": 0.1 * A, "B_stderr": 0.05, "cov_AB": 0.001, "cor": 0.99,
                   "rms": 0.01, "n": len(runs), "left_out": 0, "ca_lo": min(r[1] for r in runs),
                   "ca_hi": max(r[1] for r in runs), "ca_min": 1e-4, "form": form, "space": space,
                   "huber": None, "termination": "converged", "study": "fake_sweep",
                   "paper_B": 0.531 if es == 0.003 and d == "advancing" else None,
                   "run_ids": [r[0] for r in runs]}
            fit_ids[(es, d, form)] = f.row("fits", sweep, "power_law", res, [r[0] for r in runs])
    prof_e = np.linspace(0, 0.003, 31)
    f.row("fits", sweep, "inversion",
          {"target": "studies/examples/bracke_advancing.csv", "direction": "advancing", "study": "fake_sweep",
           "lab": [{"ca": c, "theta_d": theta_model(c, 0.002, "advancing") + 0.5, "sigma": 0.5}
                   for c in np.logspace(-3.5, -1.5, 8)],
           "curve": {"ca": list(np.logspace(-3.5, -1.5, 40)),
                     "theta_d": [theta_model(c, 0.002, "advancing") for c in np.logspace(-3.5, -1.5, 40)]},
           "profile": {"eta_star": list(prof_e), "misfit": list(1 + 1e6 * (prof_e - 0.002) ** 2)},
           "eta_star": 0.002, "interval": {"eta_star": [0.0015, 0.0025]}, "misfit": 1.0,
           "misfit_units": "chi^2 / n (lab sigmas)", "at_bound": False,
           "refinement": {"steps": [{"eta_star": 0.002, "reason": "uncertain", "predicted_misfit": 1.0,
                                     "simulated_misfit": 1.1, "best_after": 0.002, "misfit_after": 1.0}],
                          "stop_reason": "confirmed"},
           "verification": {"eta_star": 0.002, "misfit": 1.1, "study": "fake_sweep"},
           "surrogate": {"fits": [{"fit_id": fit_ids[(0.0, "advancing", "plain")], "eta_star": 0.0, "A": 0.5,
                                   "B": 0.6, "theta_s": THETA_S, "study": "fake_sweep"}]}},
          [r[0] for r in groups[(0.003, "advancing")]])

    lev = f.study("levers_kernel.cutoff_over_h")
    for cut, wall, gamma in ((2.5, 10.0, 0.2500), (3.0, 20.0, 0.2580), (3.5, 40.0, 0.2588)):
        rid = f.run({"name": "free_droplet", "probes": {"droplet": {}}, "kernel": {"cutoff_over_h": cut}},
                    {"gamma": gamma, "gamma_std": 0.005}, wall_s=wall, threads=1)
        f.link(lev, rid, {"kernel.cutoff_over_h": cut})
    # One study per resolution, with an empty point (the setting is in the scene), as the
    # levers presets do; and a tube lever whose study name carries a prefix.
    for l0, wall, gamma in ((2.5e-5, 5.0, 0.2837), (5e-5, 0.5, 0.31)):
        rid = f.run({"name": "free_droplet_quick", "probes": {"droplet": {}}, "resolution": {"L0": l0}},
                    {"gamma": gamma}, wall_s=wall, threads=1)
        f.link(f.study(f"levers_resolution.L0__{l0 * 1e6:g}um"), rid, {})
    tp = f.study("levers_tube_numerics.pair_precision")
    for prec, wall, th in (("double", 60.0, 72.67), ("float", 55.0, 72.51)):
        rid = f.run({"name": "capillary_tube", "probes": {"tube": {}}, "material": {"eta": 0.04},
                     "substrate": {"direction": "advancing", "speed": 0.13},
                     "numerics": {"pair_precision": prec}},
                    {"theta_d": th, "theta_d_stderr": 0.3, "ca": 0.02, "eta_star": 0.003}, wall_s=wall)
        f.link(tp, rid, {"numerics.pair_precision": prec})
    f.close()


def fill_broken_store(path):
    """One tube run, a power_law fit with NaN/missing keys, an inversion without its profile."""
    f = Faker(path)
    rid = f.run({"name": "capillary_tube", "probes": {"tube": {}}, "material": {"eta": 0.04},
                 "substrate": {"direction": "advancing", "speed": 0.02}},
                {"theta_d": 68.0, "theta_d_stderr": 0.1, "ca": 0.003, "eta_star": 0.0})
    f.samples(rid, [{"stable": 1, "ca": 0.003, "theta_mean": 68.0}, {"stable": 1, "ca": float("nan")}])
    f.row("fits", None, "power_law", '{"eta_star": 0.0, "direction": "advancing", "A": NaN, "theta_s": 67}',
          [rid])
    f.row("fits", None, "power_law", "not json at all", [])
    f.row("fits", None, "inversion", {"lab": [{"ca": 0.001, "theta_d": 70.0}], "eta_star": None}, [rid])
    f.row("calibrations", None, "surface_tension", {"points": [{"alpha1": 1e-4}], "fit": {}}, [])
    f.close()


class ReportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not os.access(DCA, os.X_OK):
            raise unittest.SkipTest(f"no dca binary at {DCA} (pass --dca PATH)")
        cls.tmp = Path(tempfile.mkdtemp(prefix="dca_report_test_"))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def check_status(self, out, expect):
        entries = json.loads((out / "report.json").read_text())
        self.assertEqual([e["name"] for e in entries], FIGURES)
        for e in entries:
            if expect:
                self.assertEqual(e["status"], expect, f"{e['name']}: {e['message']}")
        return {e["name"]: e for e in entries}

    def test_empty_store(self):
        db, out = self.tmp / "empty.db", self.tmp / "out_empty"
        dca("study", TINY, "--db", db, "--plan")
        r = run_report(db, out)
        self.assertEqual(r.returncode, 0, r.stderr)
        page = (out / "index.html").read_text()
        entries = self.check_status(out, "no data")
        for name, e in entries.items():
            self.assertTrue(e["message"], name)
            section = page.split(f"<section id='{name}'>", 1)[1].split("</section>", 1)[0]
            self.assertIn("class='missing'", section, name)
            self.assertNotIn("<img", section, name)
        self.assertIn("unknown", page)  # engine version without --data
        self.assertIn("run `dca calibrate surface-tension", entries["fig3b_gamma_alpha1"]["message"])

    def test_full_store(self):
        db, out = self.tmp / "small.db", self.tmp / "out_full"
        dca("study", TINY, "--db", db, "-q")
        fill_full_store(db)
        before = sha(db)
        data = self.tmp / "data.json"
        ca = list(np.logspace(-5, -1, 9))
        data.write_text(json.dumps({"engine": {"version": "0.1.0", "git_hash": "abc"},
                                    "generated": "2026-12-13T23:59:00Z", "db": str(db),
                                    "correlations": {"theta_s": 69.53, "ca": ca,
                                                     "jiang_x": [0.5 * c ** 0.7 for c in ca],
                                                     "bracke_x": [0.6 * c ** 0.5 for c in ca],
                                                     "seebergh_berg_x": [None] * 4 +
                                                     [0.3 * c ** 0.5 for c in ca[4:]],
                                                     "cox_voinov_x": [2 * c for c in ca]}}))
        r = run_report(db, out, "--data", data)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sha(db), before, "the report wrote to the store")
        entries = self.check_status(out, "ok")
        page = (out / "index.html").read_text()
        from matplotlib import image
        for name in FIGURES:
            png, svg = out / "figures" / f"{name}.png", out / "figures" / f"{name}.svg"
            self.assertTrue(png.is_file() and svg.is_file(), name)
            self.assertEqual(png.read_bytes()[:8], b"\x89PNG\r\n\x1a\n", name)
            img = image.imread(str(png))
            self.assertGreater(img.shape[0] * img.shape[1], 0, name)
            ET.parse(svg)  # raises on malformed XML
            self.assertIn(f"figures/{name}.png", page)
            self.assertGreater(entries[name]["runs"], 0, name)
        self.assertIn("dca 0.1.0", page)
        self.assertIn("skipped for a failure termination", entries["fig6_theta_ca"]["message"])
        self.assertIn("1 tube run(s) with another bulk viscosity left out (shown: Monaghan",
                      entries["fig13_collapse"]["message"])
        self.assertNotIn("no fitted circle", entries["fig5_tube_snapshot"]["message"])
        # Lever runs stay out of the paper's curves and group by lever across studies.
        self.assertIn("2 tube run(s) of levers_* studies only", entries["fig6_theta_ca"]["message"])
        levers = page.split("<section id='speed_error'>", 1)[1].split("</section>", 1)[0]
        for lever in ("kernel.cutoff_over_h", "resolution.L0", "numerics.pair_precision"):
            self.assertIn(f"<td>{lever}</td>", levers)
        self.assertEqual(entries["speed_error"]["runs"], 7)
        # Same store, same report: the SVGs are reproducible.
        out2 = self.tmp / "out_full2"
        self.assertEqual(run_report(db, out2, "--data", data).returncode, 0)
        for name in FIGURES:
            self.assertEqual(sha(out / "figures" / f"{name}.svg"), sha(out2 / "figures" / f"{name}.svg"),
                             name)

    def test_grid_inversion(self):
        """A two-lever, two-direction inversion (dca invert --param zeta,slip_length --direction both)."""
        db, out = self.tmp / "grid.db", self.tmp / "out_grid"
        dca("study", TINY, "--db", db, "-q")
        fill_full_store(db)
        f = Faker(db)
        f.n = 1000  # past fill_full_store's run hashes
        sweep = f.study("fake_grid")
        rid = f.run({"name": "capillary_tube_friction", "probes": {"tube": {}}, "material": {"eta": 0.04},
                     "substrate": {"direction": "advancing", "speed": 0.02}},
                    {"theta_d": 80.0, "theta_d_stderr": 0.3, "ca": 0.003})
        f.link(sweep, rid, {"zeta": 0.6})
        ca = list(np.logspace(-3, -1.7, 6))
        xs = list(np.linspace(0, 1.2, 41))
        f.row("fits", sweep, "inversion",
              {"target": "lab_both.csv", "param": "zeta+slip_length", "params": ["zeta", "slip_length"],
               "units": {"zeta": "Pa s", "slip_length": "m"}, "values": {"zeta": 0.9, "slip_length": 3e-5},
               "interval": {"zeta": [0.85, 0.95], "slip_length": [2e-5, 4e-5]}, "at_bound": False,
               "at_bound_params": {"zeta": False, "slip_length": False}, "misfit": 0.8,
               "misfit_units": "chi^2 / n (lab sigmas)", "directions": ["advancing", "receding"],
               "held": {"eta_star": 0.0}, "lab": [{"ca": c, "theta_d": 75 + 100 * c, "sigma": 0.5,
                                                   "direction": d} for d in ("advancing", "receding") for c in ca],
               "curves": {d: {"ca": ca, "theta_d": [75 + 100 * c for c in ca]} for d in ("advancing", "receding")},
               "profiles": {"zeta": {"x": xs, "misfit": [0.8 + (x - 0.9) ** 2 for x in xs]},
                            "slip_length": {"x": [x * 5e-5 / 1.2 for x in xs], "misfit": [0.8] * 41}},
               "verification": {"misfit": 0.9, "values": {"zeta": 0.9, "slip_length": 3e-5}, "sweeps": []},
               "surrogate": {"fits": [{"fit_id": 1, "direction": "advancing", "zeta": 0.6,
                                       "slip_length": 0.0, "A": 1.0, "B": 0.6, "theta_s": 70.0}]}},
              [rid])
        f.close()
        r = run_report(db, out)
        self.assertEqual(r.returncode, 0, r.stderr)
        entries = self.check_status(out, None)
        self.assertEqual(entries["inversion"]["status"], "ok", entries["inversion"]["message"])
        page = (out / "index.html").read_text()
        section = page.split("<section id='inversion'>", 1)[1].split("</section>", 1)[0]
        self.assertIn("slip_length", section)
        self.assertIn("receding", section)

    def test_bad_inputs(self):
        missing = self.tmp / "does_not_exist.db"
        r = run_report(missing, self.tmp / "out_missing")
        self.assertEqual(r.returncode, 2)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn(str(missing), r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        junk = self.tmp / "junk.db"
        junk.write_bytes(b"this is not a database\x00\x01\x02" * 100)
        before = sha(junk)
        r = run_report(junk, self.tmp / "out_junk")
        self.assertEqual(r.returncode, 2)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn(str(junk), r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        self.assertEqual(sha(junk), before)

    def test_broken_rows(self):
        db, out = self.tmp / "broken.db", self.tmp / "out_broken"
        dca("study", TINY, "--db", db, "-q")
        fill_broken_store(db)
        r = run_report(db, out)
        self.assertEqual(r.returncode, 0, r.stderr)
        e = self.check_status(out, None)
        self.assertEqual(e["fig12_A_B_eta"]["status"], "no data")
        self.assertEqual(e["inversion"]["status"], "no data")
        self.assertIn("could not draw", e["inversion"]["message"])
        self.assertEqual(e["fig3b_gamma_alpha1"]["status"], "no data")
        self.assertEqual(e["fig6_theta_ca"]["status"], "ok")
        self.assertTrue((out / "index.html").is_file())


if __name__ == "__main__":
    ap = argparse.ArgumentParser(add_help=False)
    ap.add_argument("--dca", default=DCA)
    args, rest = ap.parse_known_args()
    DCA = os.path.abspath(args.dca)
    unittest.main(argv=[sys.argv[0]] + rest)
