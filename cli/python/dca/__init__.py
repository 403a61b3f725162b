"""dca from Python: run scenes, run studies into a store, fit and invert.

The functions call the same library code as the ``dca`` verbs and return what
their ``--json`` output holds, as Python dicts (numbers to the same digits),
with samples and particles as numpy arrays and store tables as pandas
DataFrames.

    import dca
    r = dca.run("scenes/free_droplet_quick.json", threads=2)
    r["gamma"], r.samples["gamma"]
    dca.study("studies/presets/quick_sweep.json", db="quick.db")
    dca.Store("quick.db").runs()

Errors are exceptions carrying the CLI's messages: ``dca.SceneError`` and
``dca.SpecError`` (both ValueError) name the JSON path and the allowed range.
"""

import json
import os

from . import _dca
from ._dca import LabCurveError, SceneError, SpecError, StoreError
from .store import Store

__all__ = [
    "LabCurveError", "SceneError", "SpecError", "StoreError", "Store",
    "RunResult", "version", "load_scene", "run", "plan", "study", "fit",
    "fit_power_law", "correlations", "invert",
]

_info = _dca.version_info()
__version__ = _info["version"]

try:
    import numpy  # noqa: F401  (samples and particles are numpy arrays)
except ImportError:
    import sys
    raise ImportError(
        f"dca needs numpy, which {sys.executable} does not have: this dca "
        f"was built for {_info['python']} (Debian's python3-numpy and "
        f"python3-pandas); run that interpreter, or rebuild with "
        f"-DDCA_PYTHON_EXECUTABLE=...") from None


def version():
    """The engine's identity: version, physics_version, git_hash,
    build_type, the store's schema_version and the Python it was built
    for."""
    return dict(_info)


def _source(obj, what):
    """(text, is_json) for a path or a dict."""
    if isinstance(obj, dict):
        return json.dumps(obj, allow_nan=False), True
    if isinstance(obj, (str, os.PathLike)):
        return os.fspath(obj), False
    raise TypeError(f"{what}: a file path or a dict, not {type(obj).__name__}")


def _overrides(overrides):
    """--set assignments from {"key.path": value} or ["key.path=value"]."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        out = []
        for k, v in overrides.items():
            text = v if isinstance(v, str) else json.dumps(v)
            out.append(f"{k}={text}")
        return out
    if isinstance(overrides, str):
        return [overrides]
    return [str(o) for o in overrides]


def load_scene(scene, overrides=None):
    """The fully resolved scene (every default filled in) as a dict.

    scene: a scene JSON file or a dict; overrides: {"time.t_max": 0.01} or
    ["time.t_max=0.01"], as ``dca run --set``.
    """
    text, is_json = _source(scene, "scene")
    return json.loads(_dca.resolve_scene(text, is_json, _overrides(overrides)))


class RunResult(dict):
    """What ``dca run --json`` prints (termination, steps, the probe's
    values, ...), with ``samples`` (every probe sample: name -> numpy array,
    "t" and "step" included) and ``particles`` (the final state in particle
    id order: id, x, y, vx, vy, rho, p, m, phase with 0 liquid / 1 solid;
    None unless asked for)."""

    def __init__(self, summary, samples, particles):
        super().__init__(summary)
        self.samples = samples
        self.particles = particles

    def samples_frame(self):
        import pandas as pd
        return pd.DataFrame(self.samples)

    @property
    def failed(self):
        return self["termination"] in (
            "unstable_nan", "escaped_domain", "penetration", "density_error",
            "dt_collapsed", "refused")


def run(scene, overrides=None, threads=0, progress=None, particles=False):
    """Runs one scene, as ``dca run``; returns a RunResult.

    threads: OpenMP threads (0: the scene's, else all). progress: called
    about twice a second with {"steps", "t", "t_max", "wall_s",
    "steps_per_s"}. The GIL is released while the engine runs; Ctrl-C ends
    the run with KeyboardInterrupt. A run that goes unstable is returned
    (see ``failed``), not raised.
    """
    text, is_json = _source(scene, "scene")
    summary, samples, parts = _dca.run_scene(
        text, is_json, _overrides(overrides), int(threads), progress,
        bool(particles))
    return RunResult(json.loads(summary), samples, parts)


def _study(spec, db, plan_only, jobs, threads, progress):
    text, is_json = _source(spec, "spec")
    out = _dca.run_study(text, is_json, os.getcwd(), os.fspath(db),
                         plan_only, int(jobs), int(threads), progress)
    return json.loads(out)


def plan(spec, db):
    """``dca study --plan``: the planned runs, which the store holds and
    their predicted cost; runs nothing (the store is created and migrated)."""
    return _study(spec, db, True, 0, 0, None)


def study(spec, db, jobs=0, threads=0, progress=None):
    """Plans and runs a study spec into the store at db, as ``dca study``:
    stored runs are reused by hash (also those the CLI stored), the rest run,
    each stored as it ends. Returns what ``dca study --json`` prints.

    spec: a spec file or a dict (its scene path then relative to the working
    directory). progress: called with {"total", "done", "reused", "ran",
    "failed", "running", "wall_s", "eta_s"}; an error it raises is raised
    after the study has stored its runs.
    """
    return _study(spec, db, False, jobs, threads, progress)


def fit(db, study=None, eta_star=None, theta_s_adv=None, theta_s_rec=None,
        form="plain", space="linear", ca_min=1e-4, huber=0.0,
        sigma_floor=0.8):
    """``dca fit``: |cos theta_d - cos theta_s| = A Ca^B per group of the
    stored tube runs (each fit stored in the fits table); a list of dicts."""
    return json.loads(_dca.fit_store(
        os.fspath(db), study, eta_star, theta_s_adv, theta_s_rec, form, space,
        float(ca_min), float(huber), float(sigma_floor)))


def fit_power_law(ca, theta_d, theta_s, theta_std=None, form="plain",
                  space="linear", ca_min=1e-4, huber=0.0, sigma_floor=0.0):
    """The power law fitted to points (Ca, theta_d [deg], its standard error
    [deg]) at the quasi-static angle theta_s; stores nothing."""
    import numpy as np
    ca = np.asarray(ca, dtype=float).ravel()
    th = np.asarray(theta_d, dtype=float).ravel()
    sd = [] if theta_std is None else np.asarray(
        theta_std, dtype=float).ravel()
    return _dca.fit_power_law(list(ca), list(th), list(sd), float(theta_s),
                              form, space, float(ca_min), float(huber),
                              float(sigma_floor))


def correlations(theta_s, ca, cox_ln=10.0):
    """theta_d [deg] of the Jiang, Bracke, Seebergh-Berg and Cox-Voinov
    correlations for an advancing line at theta_s over the Ca values, as a
    DataFrame (NaN where a correlation gives no angle)."""
    import numpy as np
    import pandas as pd
    if not 0 < theta_s < 180:
        raise ValueError(f"theta_s: {theta_s}; allowed (0, 180) degrees")
    ca = np.atleast_1d(np.asarray(ca, dtype=float))
    if not np.all(ca > 0):
        raise ValueError("ca: every value must be > 0")
    rows = {
        "ca": ca,
        "jiang": [_dca.jiang_1979(c, theta_s) for c in ca],
        "bracke": [_dca.bracke_1989(c, theta_s) for c in ca],
        "seebergh_berg": [_dca.seebergh_berg_1992(c, theta_s) for c in ca],
        "cox_voinov": [_dca.cox_voinov(c, theta_s, cox_ln) for c in ca],
    }
    return pd.DataFrame(rows)


def invert(target, db, param="eta_star", direction="advancing", study="",
           eta=None, gamma=None, verify="", refine=0, value_max=None,
           threads=0):
    """``dca invert``: the lever value(s) whose predicted theta_d(Ca) best
    matches a lab curve (CSV: ca or speed, theta_d, [direction], [sigma]),
    from the store's fits; with verify (a sweep spec) and refine, simulated.
    param: one lever or several (a list or "zeta,theta_a"). Returns what
    ``dca invert --json`` prints."""
    params = param.split(",") if isinstance(param, str) else list(param)
    return json.loads(_dca.invert(
        os.fspath(db), os.fspath(target), params, direction, study, eta,
        gamma, os.fspath(verify), int(refine), value_max, int(threads)))
