#!/bin/bash
# Medians of 3: wall time and gamma of the quick droplet against the probe cadence.
D=${D:-dca}; S=${S:-scenes}
export OMP_NUM_THREADS=1
for r in 1 2 3; do for n in 5 10 20 40 80; do
  $D run $S/free_droplet_quick.json --set probes.droplet.every=$n --threads 1 --json > drop_every${n}_r$r.json 2>/dev/null
done; done
