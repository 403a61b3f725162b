#!/usr/bin/env python3
"""Markdown table of `dca bench --out` files (docs/results/data/bench/*.json).

    reports/bench_table.py FILE [FILE ...]

One row per scene, N, threads and precision: particle-steps/s, pair
evaluations/s, bytes per particle and the phase split (ms per step). Standard
library only.
"""
import json
import sys


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for path in sys.argv[1:]:
        doc = json.load(open(path))
        print("| scene | precision | N | threads | neighbours | particle-steps/s | pair evals/s | "
              "bytes/particle | ms/step: neighbours / density / forces / integration (probes) |")
        print("|---|---|---|---|---|---|---|---|---|")
        for r in doc["results"]:
            ph = r["phase_s"]
            ms = " / ".join(f"{1e3 * ph[k]:.3g}" for k in ("neighbours", "density", "forces",
                                                           "integration"))
            print(f"| {r['scene']} | {r['precision']} | {r['particles']:.0f} | {r['threads']} | "
                  f"{r['neighbours_mean']:.0f} | {r['particle_steps_per_s']:.3g} | "
                  f"{r['pair_evals_per_s']:.3g} | {r['bytes_per_particle']:.0f} | "
                  f"{ms} ({1e3 * ph['probes']:.2g}) |")
        print(f"\n{path}: {doc['machine']}, dca {doc['dca_version']} {doc['git']} "
              f"({doc['build_type']})\n")


if __name__ == "__main__":
    main()
