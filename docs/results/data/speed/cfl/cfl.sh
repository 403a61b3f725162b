#!/bin/bash
D=/work/exp/bin/dca6; S=/work/main/scenes
export OMP_NUM_THREADS=1
run() { n=$1; shift; $D run "$@" --threads 1 --json > $n.json 2> $n.err; }
run droplet_quick $S/free_droplet_quick.json &
run sessile_quick $S/sessile_droplet_quick.json
wait
run tube_paper $S/capillary_tube.json &
run tube_friction_adv20 $S/capillary_tube_friction.json
wait
run tube_friction_rec40_z1.2 $S/capillary_tube_friction.json --set speed=0.04 --set direction=receding --set zeta=1.2 &
run tube_friction_rec40_z0 $S/capillary_tube_friction.json --set speed=0.04 --set direction=receding --set zeta=0
wait
echo done > cfl.done
