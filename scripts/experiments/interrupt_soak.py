"""Interrupts a study N times at random moments, resuming it each time.

    interrupt_soak.py DCA [N] [SEED]

Half the interruptions are SIGINT (with the default --grace 5: runs in
flight finish), half SIGTERM with --grace 0 (runs in flight are abandoned). Each stopped process must
exit 130 or 143 and print the command that resumes; after the last one the
study is run to its end, and the store must hold every run exactly once,
with the summaries and sample counts of the same study run without
interruption (a reference store). Prints one line per interruption and a
verdict; exit status 1 when anything differs. Recorded in
docs/results/reliability.md.
"""

import json
import os
import random
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time

SCENE = os.path.join(os.path.dirname(__file__), "..", "..", "scenes",
                     "free_droplet_quick.json")


def spec():
    # 60 droplets of 1-2.5 s each at one thread: enough that each of 20
    # interruptions lands mid-study.
    values = [round(0.008 + 0.0002 * k, 4) for k in range(60)]
    return {"name": "interrupt_soak", "scene": os.path.abspath(SCENE),
            "stop": {"steady": None},
            "vary": [{"param": "time.t_max", "values": values}]}


def runs(db):
    con = sqlite3.connect(db)
    rows = con.execute(
        "SELECT r.hash, r.summary_json, count(s.seq) FROM runs r "
        "LEFT JOIN samples s ON s.run_id = r.id GROUP BY r.id").fetchall()
    n = con.execute("SELECT count(*) FROM runs").fetchone()[0]
    orphans = con.execute("SELECT count(*) FROM samples WHERE run_id NOT IN "
                          "(SELECT id FROM runs)").fetchone()[0]
    ok = con.execute("PRAGMA integrity_check").fetchone()[0]
    con.close()
    return {h: (s, c) for h, s, c in rows}, n, orphans, ok


def main(dca, n=20, seed=1):
    rng = random.Random(seed)
    tmp = tempfile.mkdtemp(prefix="dca_soak_")
    spec_file = os.path.join(tmp, "spec.json")
    with open(spec_file, "w") as f:
        json.dump(spec(), f)
    ref_db, db = os.path.join(tmp, "ref.db"), os.path.join(tmp, "test.db")
    base = [dca, "study", spec_file, "--jobs", "2", "--threads", "1", "-q"]
    t0 = time.monotonic()
    subprocess.run(base + ["--db", ref_db], check=True, capture_output=True)
    print(f"reference: {time.monotonic() - t0:.1f} s")
    want, _, _, _ = runs(ref_db)
    bad = 0
    for k in range(n):
        sig = signal.SIGINT if k % 2 == 0 else signal.SIGTERM
        wait = rng.uniform(0.2, 2.5)
        grace = ["--grace", "0"] if sig == signal.SIGTERM else []
        p = subprocess.Popen(base + grace + ["--db", db], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
        time.sleep(wait)
        p.send_signal(sig)
        out, err = p.communicate()
        expect = 128 + sig
        hint = "Resume (stored runs are reused):\n  dca study" in err
        have, count, orphans, ok = runs(db)
        verdict = "ok"
        if p.returncode == 0:
            verdict = "finished before the signal"
        elif p.returncode != expect or not hint:
            verdict = f"BAD: exit {p.returncode}, hint {hint}"
            bad += 1
        if ok != "ok" or orphans or count != len(have) or any(
                want[h] != v for h, v in have.items()):
            verdict += "; BAD store"
            bad += 1
        abandoned = err.split(" abandoned in flight")[0].rsplit(" ", 1)[-1] \
            if " abandoned in flight" in err else "-"
        print(f"{k + 1:2d} {signal.Signals(sig).name:7s} after {wait:4.2f} s:"
              f" exit {p.returncode}, {count:2d} runs stored, {abandoned} "
              f"abandoned, {verdict}")
    subprocess.run(base + ["--db", db], check=True, capture_output=True)
    have, count, orphans, ok = runs(db)
    same = have == want and count == len(want) and not orphans and ok == "ok"
    print(f"resumed to the end: {count} runs, {len(have)} distinct, "
          f"integrity {ok}, identical to the reference: {same}")
    bad += not same
    print("verdict:", "every check passed" if not bad else f"{bad} failures")
    return 1 if bad else 0


if __name__ == "__main__":
    args = sys.argv[1:]
    sys.exit(main(args[0], *(int(a) for a in args[1:3])))
