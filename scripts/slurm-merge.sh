#!/bin/bash
# Join the shards of scripts/slurm-sweep.sh into one sweep, as a job that waits for the array:
#
#   sbatch --dependency=afterok:$J scripts/slurm-merge.sh
#
# If a task of the array fails, the dependency can never be met; --kill-on-invalid-dep makes
# Slurm cancel this job then, instead of leaving it pending for good. Rerun the failed task
# (it resumes) and submit the merge again, depending on the rerun.
#
#SBATCH --job-name=motordyn-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=500M
#SBATCH --time=00:30:00
#SBATCH --output=motordyn-merge-%j.log
#SBATCH --kill-on-invalid-dep=yes
set -euo pipefail

PARTS=${MOTORDYN_PARTS:-parts}
OUT=${MOTORDYN_OUT:-sweep}
MOTORDYN=${MOTORDYN:-motordyn}

if ! command -v "$MOTORDYN" > /dev/null; then
    echo "motordyn (\"$MOTORDYN\") is not found on the compute node (PATH=$PATH); install it there or set MOTORDYN=/path/to/motordyn" >&2
    exit 1
fi
shopt -s nullglob
parts=("$PARTS"/part-*/)
if (( ${#parts[@]} == 0 )); then
    echo "no shard folders $PARTS/part-*/ in $(pwd)" >&2
    exit 1
fi
status=0
"$MOTORDYN" sweep merge "${parts[@]%/}" --out "$OUT" || status=$?
# Exit 3: merged, with some failed points (their errors are in the error column).
if (( status == 3 )); then
    echo "some points failed; their errors are in $OUT/sweep.csv" >&2
    status=0
fi
exit "$status"
