#!/bin/bash
# A heli campaign over an MPI job on a Slurm cluster (docs/campaigns.md): one process per
# core, rank 0 hands out the runs, gathers the records and writes the results.  Submit
# from the top of a built checkout on a shared file system:
#
#   sbatch scripts/slurm/campaign_mpi.sbatch campaigns/robustness_simulation_1.yaml out/robustness 5000
#
# Re-submitting the same command after a time-out continues (--resume) where it stopped.
#SBATCH --job-name=heli-campaign
#SBATCH --ntasks=64
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=heli-campaign-%j.log
set -euo pipefail
campaign="${1:?campaign file}"
out="${2:?results directory}"
samples="${3:-}"
# Debian's OpenMPI is built with PMIx: srun starts the ranks itself (no mpirun needed).
# With another MPI, or if your site prefers it: mpirun build/bin/heli campaign ...
srun --mpi=pmix build/bin/heli campaign "$campaign" --out "$out" --resume --no-figures \
  ${samples:+--samples "$samples"}
# The figures, once, on the batch node (matplotlib), from the complete results.
/usr/bin/python3 scripts/plot_campaign.py "$out"
