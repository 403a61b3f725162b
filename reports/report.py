#!/usr/bin/python3
"""Static HTML report of a dca store: the paper's figures and a speed-against-error view.

    /usr/bin/python3 reports/report.py --db FILE --out DIR [--data report_data.json]

Reads the SQLite store read-only (db/SCHEMA.md) and writes DIR/index.html,
DIR/figures/NAME.{png,svg} for every figure that has data, and DIR/report.json.
reports/README_report.md says what each figure shows and where its data comes from.
Only the standard library, numpy and matplotlib (Debian's python3-matplotlib).
The figures live in report_statics.py, report_dynamic.py, report_fits.py and report_levers.py,
the store view in report_store.py, shared helpers in report_common.py.
"""
import argparse
import datetime
import html
import json
import os
import shlex
import sqlite3
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Reproducible SVG ids and no timestamps in the files: two reports of one store
# differ only in index.html's generation time.
matplotlib.rcParams["svg.hashsalt"] = "dca-report"
matplotlib.rcParams["figure.dpi"] = 100
matplotlib.rcParams["font.size"] = 9
np.seterr(all="ignore")  # NaN is the "missing" value throughout; it is filtered explicitly

# The report's own modules, after the backend and rcParams above are set.
from report_common import MAX_ROWS, NoData, dig, fmt  # noqa: E402
from report_store import Store  # noqa: E402
from report_statics import (  # noqa: E402
    fig_gamma_alpha1,
    fig_sessile_snapshot,
    fig_theta_alpha2,
    fig_tube_snapshot,
)
from report_dynamic import fig_density, fig_theta_ca, fig_theta_ca_eta  # noqa: E402
from report_fits import fig_A_B_eta, fig_collapse, fig_inversion, fig_normalised  # noqa: E402
from report_levers import fig_speed_error  # noqa: E402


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
        key = f"{r['engine_version']}, physics {r['physics_version']}"
        v = out.setdefault(key, {"runs": 0, "git": set(), "build": set()})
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
         "<p>Engine and physics versions of the runs (runs.engine_version, runs.physics_version): " +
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
