#!/bin/bash
# A SLURM job for a distributed dca study (docs/usage.md, "Distributed studies (MPI)"):
#   sbatch studies/examples/slurm.sh studies/presets/fig6.json fig6.db
# One rank per node would waste a core on rank 0, so: rank 0 (dispatcher and
# store, nearly idle) shares the first node with that node's workers; every
# worker rank runs one run at a time with the cores given to it
# (--cpus-per-task, which dca reads through OpenMP). Resubmitting the same job
# resumes the study: stored runs are reused, only missing ones run.
#
# Not run here (no cluster); adapt partition, time and modules to your site.
#SBATCH --job-name=dca-study
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=8
#SBATCH --cpus-per-task=4
#SBATCH --time=24:00:00
#SBATCH --output=dca-study-%j.log
set -euo pipefail

spec=${1:?usage: sbatch slurm.sh SPEC.json STORE.db}
store=${2:?usage: sbatch slurm.sh SPEC.json STORE.db}

# The store must be on a file system rank 0's node can lock (SQLite WAL):
# a local or parallel file system, not NFS without locking.
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_PROC_BIND=close OMP_PLACES=cores

# dca built on the cluster against its MPI (cmake prints "dca: distributed
# studies on MPI"). --threads follows --cpus-per-task; the heartbeat timeout
# only acts where the MPI keeps a job alive after a rank dies.
srun --mpi=pmix --cpu-bind=cores \
  ./build/cli/dca study "$spec" --db "$store" --threads "$OMP_NUM_THREADS" --worker-timeout 1800
