"""Constants, small value helpers and axis helpers shared by the report's modules (reports/report.py)."""
import json
import math

import numpy as np
from matplotlib.ticker import LogFormatter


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


# The parameter a configuration's tube figures are drawn against: the paper's
# interfacial viscosity η* (bao2018), or the contact-line friction ζ (the
# friction configuration: a scene with forces.contact_line_friction).
LEVERS = {"eta_star": ("η*", "the interfacial viscous force"),
          "zeta": ("ζ", "contact-line friction")}


def lever_sym(lever):
    return LEVERS.get(lever, LEVERS["eta_star"])[0]


def lever_label(lever, v):
    sym = lever_sym(lever)
    return f"{sym} = 0 (without)" if v == 0 else f"{sym} = {v:g} Pa s"


def lever_of(pts):
    """The lever of a set of tube points (one configuration after tube_points)."""
    return pts[0]["lever_name"] if pts else "eta_star"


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
