#!/bin/bash
# A Slurm job array of tumble realisations: one array task per realisation (seed = the task id).
#   sbatch --array=1-16 scripts/slurm-array.sh profiles/pulse-L420.ini L420 16 225
# arguments: PROFILE DIR REALISATIONS ROTATIONS (defaults below). Resubmit the same command to
# continue the tasks a time limit stopped: each continues from its checkpoint.
#SBATCH --job-name=tumble
#SBATCH --cpus-per-task=2
#SBATCH --time=24:00:00
#SBATCH --signal=B:TERM@300
# --signal=B:TERM@300 sends SIGTERM to the batch shell 5 minutes before the limit. The shell
# exec's tumble below, so tumble IS that process: it passes the signal to its run, which
# finishes its chunk of steps, checkpoints and exits 0 (a shell that ran tumble as a child would
# take the signal itself and the run would be killed at the limit without a checkpoint).
# tumble counts the CPUs the task was given (SLURM_CPUS_PER_TASK, else its affinity mask).
# Build tumble for the cluster's oldest CPU (the README: one binary for every node).
set -eu
PROFILE=${1:-profiles/pulse-L420.ini}
DIR=${2:-L420}
K=${3:-16}
ROT=${4:-225}
TUMBLE=${TUMBLE:-build/tumble}
exec "$TUMBLE" ensemble "$PROFILE" -o "$DIR" --realisations "$K" --rotations "$ROT" \
  --only "${SLURM_ARRAY_TASK_ID:?not a Slurm array task}" \
  --threads-per-run "${SLURM_CPUS_PER_TASK:-1}"
