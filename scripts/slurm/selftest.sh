#!/usr/bin/env bash
# Brings up a one-node Slurm cluster on this machine (munged, slurmctld and slurmd from
# Debian's slurm-wlm and munge, with a generated slurm.conf in a temporary folder), submits
# the demo movie as a 4-task job array plus the dependent encode job (movie.sbatch), waits,
# and checks that the sharded frames equal an unsharded run's byte for byte (cmp) and that
# the MP4 holds every frame. Everything it starts is stopped again on exit (trap).
#
#   scripts/slurm/selftest.sh [LAKECAST]       (default build/src/lakecast)
#
# Exit 0 when the check passes, or with "skipped: ..." when Slurm cannot run here; 1 when
# the check fails. Not part of ctest. Packages: scripts/install-deps.sh --slurm.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
lakecast="${1:-$here/../../build/src/lakecast}"
TASKS=4
MOVIE_ARGS=(--frames 12 --fps 12 --size 320x180)

skip() { echo "skipped: $*"; exit 0; }
for p in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol; do
    command -v "$p" >/dev/null 2>&1 || skip "'$p' not found (install slurm-wlm and munge: scripts/install-deps.sh --slurm)"
done
[ -x "$lakecast" ] || { echo "selftest: lakecast binary '$lakecast' not found (run scripts/build.sh)"; exit 1; }
lakecast="$(cd "$(dirname "$lakecast")" && pwd)/$(basename "$lakecast")"

tmp="$(mktemp -d /tmp/lakecast-slurm.XXXXXX)"
chmod 700 "$tmp"
pids=()
cleanup() {
    local status=$?
    # Stop what this script started, by process id, and wait for it to go
    for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
    for pid in "${pids[@]}"; do
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2>/dev/null
    done
    if [ "$status" -ne 0 ] && [ -z "${SKIPPED:-}" ]; then
        for log in "$tmp"/*.log "$tmp"/frames/*.log; do
            [ -f "$log" ] && { echo "---- $log (tail)"; tail -n 15 "$log"; }
        done
    fi
    rm -rf "$tmp"
    exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
startSkip() { SKIPPED=1; echo "skipped: $*"; exit 0; }

host="$(hostname -s)"
cpus="$(nproc)"
base=$((20000 + RANDOM % 20000))
export SLURM_CONF="$tmp/slurm.conf"

# -- munge: a fresh key and a private socket --
mungekey --create --keyfile="$tmp/munge.key" >/dev/null 2>&1 ||
    dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge.key"
munged --force --key-file="$tmp/munge.key" --socket="$tmp/munge.socket" \
    --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munged.seed" \
    >"$tmp/munged.out" 2>&1 || startSkip "munged cannot start: $(tail -n 1 "$tmp/munged.out")"
for _ in $(seq 50); do [ -s "$tmp/munged.pid" ] && break; sleep 0.1; done
[ -s "$tmp/munged.pid" ] || startSkip "munged did not write its pid file"
pids+=("$(cat "$tmp/munged.pid")")

# -- slurm.conf for one node, no cgroups, no accounting --
mkdir -p "$tmp/state" "$tmp/spool"
cat >"$SLURM_CONF" <<EOF
ClusterName=lakecast-selftest
SlurmctldHost=$host
SlurmUser=$(id -un)
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge.socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
SlurmctldTimeout=30
SlurmdTimeout=30
MinJobAge=600
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=selftest Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -i -f "$SLURM_CONF" >"$tmp/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N "$host" -f "$SLURM_CONF" >"$tmp/slurmd.out" 2>&1 &
pids+=($!)
ready=""
for _ in $(seq 60); do
    state="$(sinfo -h -n "$host" -o %t 2>/dev/null | head -n 1)"
    case "$state" in idle*|mix*|alloc*) ready=1; break ;; esac
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null || startSkip "a Slurm daemon exited at start-up: $(tail -n 2 "$tmp"/slurm*.out "$tmp"/slurm*.log 2>/dev/null | tail -n 2)"; done
    sleep 1
done
[ -n "$ready" ] || startSkip "the node did not become idle within 60 s (state '${state:-none}')"
echo "selftest: one-node Slurm up on $host ($cpus CPUs, ports $base/$((base + 1)))"

# -- the reference: the same movie without shards --
"$lakecast" movie -q "${MOVIE_ARGS[@]}" -o "$tmp/reference/" || { echo "selftest: unsharded movie failed"; exit 1; }

# -- the job array and the encode job --
cd "$tmp"
out="$("$here/movie.sbatch" -n "$TASKS" -b "$lakecast" -f "$tmp/frames" -o "$tmp/movie.mp4" -- "${MOVIE_ARGS[@]}")" ||
    { echo "selftest: submission failed: $out"; exit 1; }
echo "$out" | head -n 1
read -r array encode <<<"$(echo "$out" | tail -n 1)"
for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$array,$encode" 2>/dev/null)" ] && break
    sleep 1
done
[ -z "$(squeue -h -j "$array,$encode" 2>/dev/null)" ] || { echo "selftest: jobs still queued after 600 s"; squeue; exit 1; }
states="$(scontrol -o show job "$array" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr -s ' ')"
estate="$(scontrol -o show job "$encode" | grep -o 'JobState=[A-Z_]*' | head -n 1)"
echo "selftest: array $array:$states; encode $encode: $estate"

# -- the check: every frame equal to the unsharded run's, the MP4 complete --
fail=0
n=0
for f in "$tmp"/reference/frame_*.png; do
    n=$((n + 1))
    cmp -s "$f" "$tmp/frames/$(basename "$f")" || { echo "selftest: $(basename "$f") differs or is missing"; fail=1; }
done
[ "$n" -eq 12 ] || { echo "selftest: expected 12 reference frames, found $n"; fail=1; }
[ "$(ls "$tmp"/frames/frame_*.png 2>/dev/null | wc -l)" -eq 12 ] || { echo "selftest: the shards wrote $(ls "$tmp"/frames/frame_*.png 2>/dev/null | wc -l) frames, expected 12"; fail=1; }
if [ -f "$tmp/movie.mp4" ]; then
    if command -v ffprobe >/dev/null; then
        frames="$(ffprobe -v error -select_streams v:0 -count_frames -show_entries stream=nb_read_frames -of csv=p=0 "$tmp/movie.mp4")"
        [ "$frames" = "12" ] || { echo "selftest: movie.mp4 has $frames frames, expected 12"; fail=1; }
    fi
else
    echo "selftest: the encode job wrote no movie.mp4"
    fail=1
fi
if [ "$fail" -ne 0 ]; then
    echo "selftest: FAILED"
    exit 1
fi
echo "selftest: passed: $TASKS shards x 3 frames equal the unsharded frames (cmp), movie.mp4 has 12 frames"
