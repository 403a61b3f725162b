#!/bin/bash
# The paper suite from an empty store (docs/results/paper_suite.md).
# dca at a2986c4 with the presets of its following commit (double precision
# in the tube steps), 2-core AMD EPYC, Release, default parallelism.
rm -f paper.db
dca study studies/presets/paper.json --db /tmp/empty.db --plan --json > plan_empty_store.json
/usr/bin/time -v dca study studies/presets/paper.json --db paper.db > study_output.txt
dca study studies/presets/paper.json --db paper.db --plan --json > plan_after_run.json
dca report --db paper.db --out report
dca fit --db paper.db --study fig6_fast > fit_fig6_fast.txt
