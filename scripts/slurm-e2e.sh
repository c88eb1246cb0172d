#!/bin/bash
# End-to-end check of scripts/slurm-sweep.sh and scripts/slurm-merge.sh on a real single-node
# Slurm on localhost. Installs slurm-wlm and munge with apt if they are missing (needs root),
# starts munged, slurmctld and slurmd with state, spool and logs in a temporary folder, and:
#   1. runs a 4-task array sweep of 36 short points and the dependent merge, and compares the
#      merged sweep with an unsharded run, every cell but wall_s;
#   2. submits a second array with one task cancelled: the merge is cancelled with it; the task
#      is resubmitted alone, merged again and compared again;
#   3. takes points away from one finished task, as a kill would: its rerun resumes the rest;
#   4. runs a sweep in which some points fail (a rub): the tasks and the merge still complete,
#      with the errors in the table.
# The daemons are stopped by PID at the end, also on failure; the temporary folder is removed
# when the check passes. Needs root (apt, munged) and python3. Not part of `cargo test`.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)

if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
    echo "== installing slurm-wlm and munge"
    DEBIAN_FRONTEND=noninteractive apt-get install -y slurm-wlm munge > /dev/null
fi
echo "== building motordyn"
cargo build --release --quiet
export PATH="$REPO/target/release:$PATH"

T=$(mktemp -d /tmp/motordyn-slurm.XXXXXX)
HOST=$(hostname)
mkdir -p "$T"/{etc,state,spool,log,munge,work}
PIDS=()
cleanup() {
    for pid in "${PIDS[@]}"; do kill "$pid" 2> /dev/null || true; done
    sleep 1
    for pid in "${PIDS[@]}"; do kill -9 "$pid" 2> /dev/null || true; done
    if pgrep -f "$T" > /dev/null; then echo "warning: daemons still running" >&2; fi
    if [[ -n ${PASSED:-} ]]; then
        rm -rf "$T"
        echo "== daemons stopped"
    else
        echo "== daemons stopped; logs in $T/log"
    fi
}
trap cleanup EXIT

echo "== starting munged"
if [[ ! -s /etc/munge/munge.key ]]; then
    mungekey --create --keyfile=/etc/munge/munge.key
fi
chmod 0700 "$T/munge"
munged --force --socket="$T/munge/munge.socket" --pid-file="$T/munge/munged.pid" \
    --log-file="$T/log/munged.log" --seed-file="$T/munge/munged.seed" --key-file=/etc/munge/munge.key
PIDS+=("$(cat "$T/munge/munged.pid")")

export SLURM_CONF="$T/etc/slurm.conf"
cat > "$SLURM_CONF" << CONF
ClusterName=motordyn-e2e
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
SlurmctldPort=46817
SlurmdPort=46818
ReturnToService=2
MinJobAge=600
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$HOST CPUs=2 CoresPerSocket=2 RealMemory=4000 State=UNKNOWN
PartitionName=main Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF

echo "== starting slurmctld and slurmd"
slurmctld -i
slurmd
for _ in $(seq 60); do
    [[ -s $T/slurmctld.pid && -s $T/slurmd.pid ]] && break
    sleep 0.5
done
PIDS+=("$(cat "$T/slurmctld.pid")" "$(cat "$T/slurmd.pid")")
for _ in $(seq 60); do
    sinfo -h -o %T 2> /dev/null | grep -q idle && break
    sleep 1
done
sinfo

# Wait until no job of the given ids is pending or running.
wait_jobs() {
    while [[ -n $(squeue -h -j "$1" 2> /dev/null) ]]; do sleep 1; done
}
job_state() {
    scontrol show job "$1" | grep -o 'JobState=[A-Z_]*' | head -1 | cut -d= -f2
}
# The sweep tables without the wall-clock column.
table_without_wall() {
    python3 - "$1" << 'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
keep = [i for i, c in enumerate(rows[0]) if c != "wall_s"]
for r in rows:
    print(",".join(r[i] for i in keep))
PY
}
compare() {
    if diff <(table_without_wall "$1/sweep.csv") <(table_without_wall "$2/sweep.csv") > /dev/null; then
        echo "   $1 = $2 in every cell but wall_s ($(($(wc -l < "$1/sweep.csv") - 1)) points)"
    else
        echo "FAIL: $1 differs from $2" >&2
        exit 1
    fi
}

SWEEP=(speed --supply-hz 5:40:1 --cases coupled --set solver.samples=2049)
cd "$T/work"
cp "$REPO"/scripts/slurm-*.sh .
echo "== unsharded reference run"
motordyn sweep "${SWEEP[@]}" --out whole 2> /dev/null
export MOTORDYN_SHARDS=4

echo "== 1. a 4-task array and the dependent merge"
mkdir -p one && cd one
J=$(sbatch --parsable --array=0-3 ../slurm-sweep.sh "${SWEEP[@]}")
M=$(sbatch --parsable --dependency=afterok:"$J" ../slurm-merge.sh)
wait_jobs "$J,$M"
echo "   array $J: $(job_state "$J"); merge $M: $(job_state "$M")"
[[ $(job_state "$M") == COMPLETED ]] || { cat motordyn-*.log >&2; exit 1; }
compare sweep ../whole
cd ..

echo "== 2. one task cancelled, resubmitted, merged again"
mkdir -p two && cd two
J=$(sbatch --parsable --hold --array=0-3 ../slurm-sweep.sh "${SWEEP[@]}")
M=$(sbatch --parsable --dependency=afterok:"$J" ../slurm-merge.sh)
scancel "${J}_2"
scontrol release "$J"
wait_jobs "$J,$M"
done=$(scontrol show job "$J" | grep -c 'JobState=COMPLETED' || true)
echo "   array $J: $done of 4 tasks completed, task 2 cancelled; merge $M: $(job_state "$M")"
[[ $done == 3 && ! -e parts/part-2 && $(job_state "$M") == CANCELLED ]] || {
    scontrol show job "$J" >&2 || true
    echo "FAIL: expected 3 tasks done and the merge cancelled with the cancelled task" >&2
    exit 1
}
[[ ! -e sweep ]] || { echo "FAIL: a cancelled merge left sweep/" >&2; exit 1; }
echo "   shard folders: $(cd parts && echo part-*)"
if msg=$(motordyn sweep merge parts/part-*/ --out sweep 2>&1); then
    echo "FAIL: a merge without shard 2 succeeded" >&2
    exit 1
fi
echo "   a merge now is refused: $(echo "$msg" | tail -1)"
[[ $msg == *"9 points of shard 2/4, whose folder was not given"* ]] || { echo "FAIL: $msg" >&2; exit 1; }
J2=$(sbatch --parsable --array=2 ../slurm-sweep.sh "${SWEEP[@]}")
M2=$(sbatch --parsable --dependency=afterok:"$J2" ../slurm-merge.sh)
wait_jobs "$J2,$M2"
echo "   rerun ${J2}_2: $(job_state "$J2"); merge $M2: $(job_state "$M2")"
[[ $(job_state "$M2") == COMPLETED ]] || { cat motordyn-*.log >&2; exit 1; }
compare sweep ../whole
cd ..

echo "== 3. a task that lost points (as a kill leaves it) resumes the rest"
cd one
rm parts/part-1/points/0000[159].json parts/part-1/points/00013.json
J3=$(sbatch --parsable --array=1 ../slurm-sweep.sh "${SWEEP[@]}")
M3=$(sbatch --parsable --dependency=afterok:"$J3" ../slurm-merge.sh)
wait_jobs "$J3,$M3"
grep -h "resumed" motordyn-sweep-"${J3}"_1.log | sed 's/^/   rerun: /'
grep -q "9 points (5 resumed)" motordyn-sweep-"${J3}"_1.log || { echo "FAIL: the rerun did not resume" >&2; exit 1; }
[[ $(job_state "$M3") == COMPLETED ]] || { cat motordyn-*.log >&2; exit 1; }
compare sweep ../whole
cd ..

echo "== 4. failing points are a result: the tasks and the merge complete"
mkdir -p four && cd four
# shellcheck disable=SC2054 # the commas separate one flag's speeds
FAILING=(speed --speeds-rpm 600,1200,1800,2400 --cases coupled --set motor.max_eccentricity_ratio=0.025 --set solver.samples=2049)
J4=$(sbatch --parsable --array=0-3 ../slurm-sweep.sh "${FAILING[@]}")
M4=$(sbatch --parsable --dependency=afterok:"$J4" ../slurm-merge.sh)
wait_jobs "$J4,$M4"
completed=$(scontrol show job "$J4" | grep -c 'JobState=COMPLETED' || true)
failed_rows=$(python3 -c 'import csv,sys; print(sum(1 for r in csv.DictReader(open("sweep/sweep.csv")) if r["error"]))')
echo "   array $J4: $completed of 4 tasks completed; merge $M4: $(job_state "$M4"); $failed_rows of 4 points failed, errors in sweep.csv"
[[ $completed == 4 && $(job_state "$M4") == COMPLETED && $failed_rows -gt 0 ]] || { cat motordyn-*.log >&2; exit 1; }
cd ..
PASSED=1
echo "== slurm-e2e: passed"
