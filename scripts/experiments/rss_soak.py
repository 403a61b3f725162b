"""A study of many tiny runs with the dca process's memory sampled.

    rss_soak.py DCA [RUNS]

Runs `dca study` on RUNS (default 500) 12 x 12 free droplets of 4 ms into a
fresh store, samples the process's resident set (VmRSS, every 0.1 s) and the number
of stored runs (every 1 s; the last RSS sample counts for the end), and prints the RSS when 50, 100, 200, ... runs were
stored and the ratio of the last to the one at 50 runs. Recorded in
docs/results/reliability.md.
"""

import json
import os
import sqlite3
import subprocess
import sys
import tempfile
import time

SCENE = os.path.join(os.path.dirname(__file__), "..", "..", "scenes",
                     "free_droplet_quick.json")


def rss_kib(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def stored(db):
    if not os.path.exists(db):
        return 0
    try:
        con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=1)
        n = con.execute("SELECT count(*) FROM runs").fetchone()[0]
        con.close()
        return n
    except sqlite3.Error:
        return 0


def main(dca, n=500):
    tmp = tempfile.mkdtemp(prefix="dca_rss_")
    spec_file, db = os.path.join(tmp, "spec.json"), os.path.join(tmp, "s.db")
    values = [round(1e-4 + 4e-4 * k / (n - 1), 9) for k in range(n)]
    with open(spec_file, "w") as f:
        json.dump({"name": "rss_soak", "scene": os.path.abspath(SCENE),
                   "set": {"time.t_max": 0.004, "geometry.blocks": [
                       {"phase": "liquid", "cells": [12, 12]}]},
                   "vary": [{"param": "alpha1", "values": values}]}, f)
    t0 = time.monotonic()
    p = subprocess.Popen([dca, "study", spec_file, "--db", db, "--jobs", "2",
                          "--threads", "1", "-q"], stdout=subprocess.DEVNULL)
    trace = []  # (runs stored, RSS KiB)
    # The store is counted once a second: a reader every 0.1 s kept SQLite
    # from checkpointing its WAL often enough, and the writer's WAL index
    # (mapped, so counted in its RSS) grew with it.
    count, last = 0, 0.0
    while p.poll() is None:
        if time.monotonic() - last >= 1.0:
            count, last = stored(db), time.monotonic()
        r = rss_kib(p.pid)
        if r is not None:
            trace.append((count, r))
        time.sleep(0.1)
    wall = time.monotonic() - t0
    if trace:
        trace.append((stored(db), trace[-1][1]))
    if p.returncode != 0:
        print(f"dca study failed ({p.returncode})")
        return 1
    print(f"{n} runs in {wall:.1f} s, {len(trace)} samples, "
          f"{stored(db)} runs stored")
    marks = [m for m in (50, 100, 200, 300, 400, 500, 1000, 2000) if m <= n]
    at = {}
    for m in marks:
        after = [r for s, r in trace if s >= m]
        if after:
            at[m] = after[0]
            print(f"RSS when {m:4d} runs were stored: {at[m] / 1024:.1f} MiB")
    peak = max(r for _, r in trace)
    print(f"peak RSS {peak / 1024:.1f} MiB")
    if 50 in at and marks[-1] in at:
        ratio = at[marks[-1]] / at[50]
        print(f"RSS at {marks[-1]} / RSS at 50: {ratio:.3f}")
        return 0 if ratio <= 1.10 else 1
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], *(int(a) for a in sys.argv[2:3])))
