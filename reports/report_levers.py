"""The speed-against-error figure: each accuracy lever's runs against its reference run."""
import math

import matplotlib.pyplot as plt

from report_common import FAILED, NoData, dig, fmt, fnum, ok, plain_log, probe_of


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
            "tables": [("Reference and machine per lever",
                        ["lever", "study", "reference rule", "reference setting", "runs made with"],
                        machines),
                       ("Runs (compare wall times at equal threads)",
                        ["lever", "setting", "run", "threads", "wall (s)", "value", "error",
                         "relative (%)", "speed-up vs ref.", ""], rows)],
            "prov": store.provenance(all_ids)}
