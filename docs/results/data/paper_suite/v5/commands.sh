#!/bin/bash
# The paper suite at physics version 5 from an empty store (docs/results/paper_suite.md,
# "Physics version 5"). dca at fe6808a (its runs record 45a3d49e1626-dirty: built from
# the working tree just before that commit), 2-core AMD EPYC, Release, default parallelism.
rm -f paper.db
/usr/bin/time -v dca study studies/presets/paper.json --db paper.db > study_output.txt 2> err.txt
dca study studies/presets/paper.json --db /tmp/empty.db --plan --json > plan_empty_store.json
dca study studies/presets/paper.json --db paper.db --plan --json > plan_after_run.json
dca study studies/presets/paper.json --db paper.db --plan > plan_after_run.txt
dca report --db paper.db --out report
dca fit --db paper.db --study fig6_fast > fit_fig6_fast.txt
python3 docs/results/data/speed/plan_steady/compare_plan.py plan_after_run.json plan_after_run.json
