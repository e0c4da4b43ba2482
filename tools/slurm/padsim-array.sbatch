#!/bin/bash
# A padsim batch on a Slurm cluster: one shard per array task, then one merge job.
#
#   jid=$(sbatch --parsable --array=0-3 tools/slurm/padsim-array.sbatch scenarios/sweep-mit-gain.toml)
#   sbatch --dependency=afterany:"$jid" tools/slurm/padsim-array.sbatch
#
# As an array task (SLURM_ARRAY_TASK_ID set) it runs `padsim batch FILES|DIRS...` into
# $PADSIM_OUT/shard-<task id>: padsim takes its shard, K of N, from SLURM_ARRAY_TASK_ID,
# SLURM_ARRAY_TASK_COUNT and SLURM_ARRAY_TASK_MIN/STEP, so any --array range works. Submitted
# without --array it merges every shard into $PADSIM_OUT/all (`padsim merge`): the folder the
# whole batch would have written on one machine. `afterany` lets the merge run, and report,
# when a shard had failed runs. A task killed on its time limit can be resubmitted as it is:
# its finished runs are kept.
#
# Environment: PADSIM, the padsim binary (default: padsim on PATH); PADSIM_OUT, the output
# folder on a file system every node sees (default: padsim-out).
#SBATCH --job-name=padsim-batch
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=padsim-batch-%A_%a.log

set -euo pipefail
padsim="${PADSIM:-padsim}"
out="${PADSIM_OUT:-padsim-out}"

if [[ -z "${SLURM_ARRAY_TASK_ID:-}" ]]; then
    exec "$padsim" merge "$out"/shard-* -o "$out/all"
fi
exec "$padsim" batch "$@" -o "$out/shard-$SLURM_ARRAY_TASK_ID" -j "${SLURM_CPUS_PER_TASK:-1}" --quiet
