#!/bin/bash
# One task of a sharded motordyn sweep, as a Slurm array job. From the folder that is to hold
# the results (a shared filesystem, seen by every compute node):
#
#   J=$(sbatch --parsable --array=0-15 scripts/slurm-sweep.sh speed --supply-hz 5:50:0.05 --cases coupled)
#   sbatch --dependency=afterok:$J scripts/slurm-merge.sh
#
# The arguments after the script are those of `motordyn sweep`, without --shard, --out, --resume
# and --threads, which this script sets. Task I writes parts/part-I; its log goes to
# motordyn-sweep-JOB_TASK.log, outside the merge's glob.
#
#SBATCH --job-name=motordyn-sweep
#SBATCH --cpus-per-task=1
#SBATCH --mem=500M
#SBATCH --time=02:00:00
#SBATCH --output=motordyn-sweep-%A_%a.log
#SBATCH --requeue
set -euo pipefail

# N, the number of shards. It is fixed here and not read from SLURM_ARRAY_TASK_COUNT, because a
# rerun of one task (--array=I) has a count of 1. Keep --array=0-(N-1), and N at most the
# cluster's MaxArraySize (1001 by default): a task runs many points, never one point a task.
N=${MOTORDYN_SHARDS:-16}
PARTS=${MOTORDYN_PARTS:-parts}
MOTORDYN=${MOTORDYN:-motordyn}

I=${SLURM_ARRAY_TASK_ID:?submit this script as an array job: sbatch --array=0-$((N - 1)) $0 ...}
if ! command -v "$MOTORDYN" > /dev/null; then
    echo "motordyn (\"$MOTORDYN\") is not found on the compute node (PATH=$PATH); install it there or set MOTORDYN=/path/to/motordyn" >&2
    exit 1
fi
if (( I >= N )); then
    echo "array task $I is outside the $N shards set in this script (MOTORDYN_SHARDS); submit --array=0-$((N - 1))" >&2
    exit 1
fi
# A whole array submitted from 0 with another task count than N is a mistake; a rerun of some
# tasks (--array=2,5) is not.
if [[ ${SLURM_ARRAY_TASK_MIN:-} == 0 && -n ${SLURM_ARRAY_TASK_COUNT:-} ]] \
    && (( SLURM_ARRAY_TASK_COUNT > 1 && SLURM_ARRAY_TASK_MAX == SLURM_ARRAY_TASK_COUNT - 1 \
        && SLURM_ARRAY_TASK_COUNT != N )); then
    echo "warning: the array has $SLURM_ARRAY_TASK_COUNT tasks but the sweep has $N shards (MOTORDYN_SHARDS); the merge needs all $N" >&2
fi

mkdir -p "$PARTS"
# --resume is harmless on a fresh folder and makes a requeued or rerun task continue its points.
status=0
"$MOTORDYN" sweep "$@" \
    --shard "$I/$N" --out "$PARTS/part-$I" --resume --threads "${SLURM_CPUS_PER_TASK:-1}" || status=$?
# Exit 3: the task ran, and some points failed; their errors are in its sweep.csv and the
# merged one. That is a result, not a failed task: the merge must still run.
if (( status == 3 )); then
    echo "some points failed; their errors are in $PARTS/part-$I/sweep.csv" >&2
    status=0
fi
exit "$status"
