#!/bin/bash
# A heli campaign as a Slurm job array without MPI (docs/campaigns.md): task K of N flies
# the samples with index % N == K on every core of its node into its own directory; a
# job that depends on the array merges them into what one process would have written.
#
#   jid=$(sbatch --parsable --array=0-15 scripts/slurm/campaign_array.sbatch \
#           campaigns/robustness_simulation_1.yaml out/robustness 5000)
#   sbatch --dependency=afterok:$jid scripts/slurm/campaign_array.sbatch --merge \
#           campaigns/robustness_simulation_1.yaml out/robustness 5000 16
#
# A task that timed out is re-run with the same array index: --resume continues it.
#SBATCH --job-name=heli-campaign
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --output=heli-campaign-%A_%a.log
set -euo pipefail
if [ "${1:-}" = "--merge" ]; then
  campaign="${2:?campaign file}"; out="${3:?results directory}"; samples="${4:?samples}"; tasks="${5:?task count}"
  shards=()
  for ((k = 0; k < tasks; ++k)); do shards+=("$out.shard_$k"); done
  exec build/bin/heli campaign-merge "$campaign" --samples "$samples" --out "$out" "${shards[@]}"
fi
campaign="${1:?campaign file}"; out="${2:?results directory}"; samples="${3:?samples}"
k="${SLURM_ARRAY_TASK_ID:?run as a job array}"
n="${SLURM_ARRAY_TASK_COUNT:?run as a job array}"
build/bin/heli campaign "$campaign" --samples "$samples" --shard "$k/$n" --jobs "${SLURM_CPUS_PER_TASK:-0}" \
  --out "$out.shard_$k" --resume
