"""The Python module against the CLI: same numbers, same hashes, same errors.

Run by ctest (tests/CMakeLists.txt) with PYTHONPATH at build/python, DCA_EXE
the dca executable and DCA_SOURCE_DIR the repository.
"""

import json
import math
import os
import shutil
import sqlite3
import subprocess

import numpy as np
import pandas as pd
import pytest

import dca

SRC = os.environ.get("DCA_SOURCE_DIR",
                     os.path.join(os.path.dirname(__file__), "..", ".."))
EXE = os.environ.get("DCA_EXE", shutil.which("dca") or "dca")
DROP = os.path.join(SRC, "scenes", "free_droplet_quick.json")
TUBE = os.path.join(SRC, "scenes", "capillary_tube.json")
TINY = os.path.join(SRC, "tests", "data", "tiny_study.json")
SMALL_DROP = {"time.t_max": 0.002,
              "geometry.blocks": [{"phase": "liquid", "cells": [12, 12]}]}


def cli(*args):
    out = subprocess.run([EXE, *args], capture_output=True, text=True,
                         check=False)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def test_version_names_the_engine():
    v = dca.version()
    assert v["version"] == dca.__version__
    assert v["physics_version"] >= 1
    assert v["git_hash"] and v["build_type"]


def test_run_gives_the_cli_gamma_to_the_last_digit():
    seen = []
    r = dca.run(DROP, threads=2, progress=seen.append)
    c = cli("run", DROP, "--threads", "2", "--json", "-q")
    assert r["termination"] == c["termination"] == "steady"
    assert r["gamma"] == c["gamma"]  # exact: the same machine code
    assert r["steps"] == c["steps"]
    assert set(r) == set(c)
    assert seen and seen[-1]["steps"] == r["steps"]
    g = r.samples["gamma"]
    assert isinstance(g, np.ndarray) and len(g) == len(r.samples["t"]) > 10
    assert np.all(np.diff(r.samples["step"]) > 0)


def test_particles_come_back_in_id_order():
    r = dca.run(DROP, overrides=SMALL_DROP, particles=True)
    p = r.particles
    n = r["particles"]
    assert len(p["x"]) == n and np.array_equal(p["id"], np.arange(n))
    assert set(np.unique(p["phase"])) <= {0, 1}
    assert np.all(np.isfinite(p["rho"])) and np.all(p["m"] > 0)
    assert dca.run(DROP, overrides=SMALL_DROP).particles is None


def test_overrides_as_dict_and_as_assignments_agree():
    a = dca.run(DROP, overrides={"time.t_max": 0.002,
                                 "geometry.blocks": SMALL_DROP[
                                     "geometry.blocks"]})
    b = dca.run(DROP, overrides=[
        "time.t_max=0.002",
        'geometry.blocks=[{"phase": "liquid", "cells": [12, 12]}]'])
    assert a["termination"] == b["termination"] == "time_limit"
    assert a["t"] == pytest.approx(0.002, rel=0.01)
    assert a["steps"] == b["steps"] and a["gamma"] == b["gamma"]
    scene = dca.load_scene(DROP, {"time.t_max": 0.002})
    assert scene["time"]["t_max"] == 0.002
    # A dict scene is the same scene as its file.
    c = dca.run(scene, overrides={"geometry.blocks": SMALL_DROP[
        "geometry.blocks"]})
    assert c["gamma"] == a["gamma"]


def test_a_bad_scene_raises_with_the_field_and_the_range():
    with pytest.raises(dca.SceneError) as e:
        dca.run(DROP, overrides={"time.t_max": -1})
    assert "/time/t_max" in str(e.value)
    with pytest.raises(dca.SceneError) as e:
        dca.load_scene(DROP, {"time.t_mx": 1})
    assert "t_mx" in str(e.value) and "t_max" in str(e.value)
    with pytest.raises(ValueError):  # SceneError is a ValueError
        dca.load_scene({"name": "x", "geometry": 3})
    with pytest.raises(ValueError):
        dca.run(DROP, overrides={"time.t_max": float("nan")})
    with pytest.raises(TypeError):
        dca.run(42)


def test_a_study_from_python_and_from_the_cli_share_run_hashes(tmp_path):
    py_db, cli_db = tmp_path / "py.db", tmp_path / "cli.db"
    seen = []
    out = dca.study(TINY, py_db, progress=seen.append)
    assert out["planned"] == 2 and out["ran"] == 2 and out["failed"] == 0
    assert seen and seen[-1]["done"] == 2
    cli("study", TINY, "--db", str(cli_db), "--json", "-q")
    hashes = [set(dca.Store(db).runs()["hash"]) for db in (py_db, cli_db)]
    assert hashes[0] == hashes[1] and len(hashes[0]) == 2
    # The CLI reuses what Python stored, and Python what the CLI stored.
    again = cli("study", TINY, "--db", str(py_db), "--json", "-q")
    assert again["reused"] == 2 and again["ran"] == 0
    assert dca.study(TINY, cli_db)["reused"] == 2
    plan = dca.plan(TINY, cli_db)
    assert plan["planned"] == 2
    with pytest.raises(dca.SpecError) as e:
        dca.study({"name": "x", "scene": DROP, "vary": [
            {"param": "alpha1", "values": [1]}], "bogus": 1}, tmp_path / "x.db")
    assert "bogus" in str(e.value)


def test_store_tables_are_dataframes(tmp_path):
    db = tmp_path / "s.db"
    dca.study(os.path.join(SRC, "tests", "data", "tiny_calibration.json"), db)
    with dca.Store(db) as s:
        runs = s.runs()
        assert isinstance(runs, pd.DataFrame) and len(runs) == 3
        assert {"id", "hash", "termination", "gamma",
                "physics_version"} <= set(runs.columns)
        mine = s.runs(study="tiny_calibration")
        assert len(mine) == 3 and "forces.pair_force.alpha1" in mine.columns
        samples = s.samples(int(runs["id"].iloc[0]))
        assert len(samples) > 0 and "gamma" in samples.columns
        assert len(s.samples()) > len(samples)
        cal = s.calibrations()
        assert len(cal) == 1 and isinstance(cal["result"].iloc[0], dict)
        assert len(s.fits()) == 0
        snaps = s.snapshots()
        assert len(snaps) == 3
        snap = s.snapshot(int(snaps["run_id"].iloc[0]))
        assert snap["x"].dtype == np.float32 and len(snap["x"]) == snaps[
            "n"].iloc[0]
        assert len(s.studies()) == 1
        with pytest.raises(ValueError) as e:
            s.runs(study="nope")
        assert "tiny_calibration" in str(e.value)
    with pytest.raises(FileNotFoundError):
        dca.Store(tmp_path / "absent.db")
    bad = tmp_path / "bad.db"
    bad.write_text("not a database")
    with pytest.raises(dca.StoreError):
        dca.Store(bad)


def test_power_law_fit_recovers_a_known_law():
    ca = np.geomspace(1e-3, 3e-2, 6)
    theta_s, A, B = 65.0, 2.1, 0.55
    y = A * ca ** B
    theta_d = np.degrees(np.arccos(np.cos(np.radians(theta_s)) - y))
    f = dca.fit_power_law(ca, theta_d, theta_s, theta_std=np.full(6, 0.5))
    assert f["A"] == pytest.approx(A, rel=1e-6)
    assert f["B"] == pytest.approx(B, rel=1e-6)
    assert f["n"] == 6
    with pytest.raises(ValueError):
        dca.fit_power_law(ca[:2], theta_d[:2], theta_s)
    with pytest.raises(ValueError) as e:
        dca.fit_power_law(ca, theta_d, theta_s, form="cubic")
    assert "plain, normalised" in str(e.value)


def test_correlations_match_the_cli():
    ca = np.geomspace(1e-5, 1e-1, 9)
    df = dca.correlations(65.0, ca)
    c = cli("correlations", "--theta-s", "65", "--json")
    assert set(df.columns) == set(c[0].keys())
    for row, ref in zip(df.itertuples(index=False), c):
        for k, v in ref.items():
            got = getattr(row, k)
            assert (v is None and math.isnan(got)) or got == pytest.approx(
                v, rel=1e-12)
    with pytest.raises(ValueError):
        dca.correlations(200, ca)


def test_fit_and_inversion_of_a_short_tube_sweep(tmp_path):
    """Six short advancing runs (2 eta* x 3 speeds, ~2000 steps each),
    fitted from the store, then a lab curve inverted on the two fits."""
    spec = {
        "name": "py_tube",
        "scene": TUBE,
        "set": {"numerics.pair_precision": "float",
                "substrate.settle": 0.002, "substrate.ramp": 0.001,
                "substrate.travel": 0.0006,
                "probes.tube.skip_travel": 0.0002},
        "vary": [{"param": "eta_star", "values": [0, 0.003]},
                 {"param": "speed", "values": [0.04, 0.08, 0.12]}],
    }
    db = tmp_path / "tube.db"
    # One thread per run: two at a time beside another test, not four.
    out = dca.study(spec, db, threads=1)
    assert out["ran"] == 6 and out["failed"] == 0
    runs = dca.Store(db).runs(study="py_tube")
    assert runs["theta_d"].notna().all()
    assert sorted(set(runs["substrate.speed"])) == [0.04, 0.08, 0.12]
    with pytest.raises(ValueError) as e:
        dca.invert(os.path.join(SRC, "studies", "examples",
                                "jiang_advancing.csv"), db, study="py_tube")
    assert "power-law fit" in str(e.value)  # none fitted yet
    fits = dca.fit(db, study="py_tube", theta_s_adv=67.0, ca_min=1e-4)
    assert [f["eta_star"] for f in fits] == [0, 0.003]
    for f in fits:
        assert f["direction"] == "advancing" and f["n"] == 3
        assert math.isfinite(f["A"]) and math.isfinite(f["B"])
    assert len(dca.Store(db).fits()) == 2
    inv = dca.invert(os.path.join(SRC, "studies", "examples",
                                  "jiang_advancing.csv"), db, study="py_tube")
    cli_inv = cli("invert", "--target", os.path.join(
        SRC, "studies", "examples", "jiang_advancing.csv"), "--db", str(db),
        "--study", "py_tube", "--json", "-q")
    assert inv["eta_star"] == cli_inv["eta_star"]
    assert inv["misfit"] == cli_inv["misfit"] and math.isfinite(inv["misfit"])
    with pytest.raises(dca.LabCurveError) as e:
        dca.invert(os.path.join(SRC, "tests", "data", "bad_lab.csv"), db,
                   study="py_tube")
    assert "bad_lab.csv:3: column theta_d" in str(e.value)
    with pytest.raises(ValueError) as e:
        dca.fit(db, study="absent")
    assert "absent" in str(e.value)
    # Runs of another physics version are fitted apart, never together.
    con = sqlite3.connect(db)
    con.execute("UPDATE runs SET physics_version = physics_version - 1 "
                "WHERE json_extract(summary_json, '$.eta_star') = 0")
    con.commit()
    con.close()
    mixed = dca.fit(db, study="py_tube", theta_s_adv=67.0)
    older = dca.version()["physics_version"] - 1
    assert [(f["eta_star"], f.get("physics_version")) for f in mixed] == [
        (0, older), (0.003, None)]
    assert all(f["n"] == 3 for f in mixed)


def interrupt_after(call, seconds):
    """Runs `call` (Python text) in a child, sends SIGINT after `seconds`:
    whether it raised KeyboardInterrupt, and how long the child took after
    the signal."""
    import signal
    import sys
    import time
    code = ("import dca, sys\n"
            "print('started', flush=True)\n"
            "try:\n"
            f"    {call}\n"
            "except KeyboardInterrupt:\n"
            "    print('interrupted', flush=True)\n"
            "    sys.exit(7)\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                         text=True, env=os.environ)
    assert p.stdout.readline().strip() == "started"
    time.sleep(seconds)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    return p.returncode == 7 and "interrupted" in out, time.monotonic() - t0


def test_ctrl_c_ends_a_run_with_keyboard_interrupt():
    interrupted, after = interrupt_after(f"dca.run({TUBE!r}, threads=1)", 1.5)
    assert interrupted and after < 5


def test_ctrl_c_stops_a_study_and_the_same_call_resumes(tmp_path):
    spec = {"name": "py_stop", "scene": DROP, "stop": {"steady": None},
            "set": {"time.t_max": 0.01},
            "vary": [{"param": "alpha1",
                      "values": [1e-4, 2e-4, 3e-4, 4e-4, 5e-4, 6e-4]}]}
    spec_file = tmp_path / "spec.json"
    spec_file.write_text(json.dumps(spec))
    db = tmp_path / "stop.db"
    interrupted, _ = interrupt_after(
        f"dca.study({str(spec_file)!r}, {str(db)!r}, jobs=1, threads=1)", 1.0)
    assert interrupted
    stored = len(dca.Store(db).runs())
    assert stored < 6
    again = dca.study(spec_file, db, jobs=1, threads=1)
    assert again["reused"] == stored and again["ran"] == 6 - stored
