#!/bin/sh
# The commands behind docs/results/contact_line_friction.md, 2026-12-19 sections
# (2-core AMD EPYC, Release; each study shared the cores with another).
set -e
dca study studies/presets/tube_pinning.json --db pin.db --threads 1
dca study studies/presets/tube_friction_fig6.json --db fig6.db --threads 1 --jobs 1
S=scenes/capillary_tube_friction.json
for z in 1.2 0; do
  dca run $S --set speed=0.13 --set direction=receding --set zeta=$z \
    --set forces.contact_line_friction.foot_extent_over_L0=3 --threads 1 --json > rec_z${z}_f3.json
done
dca run $S --set speed=0.00866 --set direction=receding --set zeta=0 \
  --set forces.contact_line_pinning.theta_r=65 --set forces.contact_line_pinning.theta_a=75 \
  --set forces.contact_line_pinning.gamma=0.259 \
  --set forces.contact_line_friction.foot_extent_over_L0=3 --threads 1 --json > pin_rec_f3.json
# The zeta surrogate, its fits and the inversions of the shipped lab curves.
dca study studies/presets/tube_friction_sweep.json --db sweep.db
dca study studies/presets/tube_friction_selftest.json --db self.db --jobs 1 --threads 1
# The friction's gain: zeta = 2.4 Pa s at the pinning runs' 8.66 mm/s (force 0.021 N/m, as f_pin).
dca run $S --set speed=0.00866 --set zeta=2.4 --threads 1 --json > adv_z2.4_8.66.json
dca fit --db sweep.db --study tube_friction_sweep --theta-s-adv 69.53
for c in jiang bracke; do
  dca invert --target studies/examples/${c}_advancing.csv --db sweep.db --study tube_friction_sweep --param zeta
done
# Self-test: the zeta = 0.45 runs as a lab curve, inverted against the 0 / 0.3 / 0.6 / 1.2 surrogate.
python3 scripts/experiments/runs_to_lab.py self.db tube_friction_selftest selftest_lab.csv
dca invert --target selftest_lab.csv --db sweep.db --study tube_friction_sweep --param zeta
dca fit --db self.db --study tube_friction_selftest --theta-s-adv 69.53 --json > tube_friction_selftest_fit.json
dca invert --target studies/examples/jiang_advancing.csv --db sweep.db --study tube_friction_sweep --param zeta -q
dca report --db sweep.db --out report   # report/figures/inversion.png = inversion_zeta.png
# With one SPH refinement and the verification (on a copy of sweep.db; 12 runs, 867 s on 2 threads, idle machine).
cp sweep.db sweep_refine.db
dca invert --target studies/examples/jiang_advancing.csv --db sweep_refine.db --study tube_friction_sweep \
  --param zeta --verify studies/presets/tube_friction_sweep.json --refine 1
