#!/usr/bin/env bash
#SBATCH --job-name=lakecast-movie
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --output=lakecast-movie-%A_%a.log
#
# A lakecast movie as a Slurm job array: task I of N renders frames I, I+N, I+2N, ... into
# a shared frame folder (lakecast movie --shard I/N --resume), and a job that depends on the
# whole array (afterok) encodes the folder into an MP4 (lakecast movie --encode).
#
# Submit (run the script itself, not through sbatch; it submits both jobs):
#
#   scripts/slurm/movie.sbatch [-n TASKS] [-b LAKECAST] [-p PARTITION] -f FRAMES_DIR \
#       -o MOVIE.mp4 [-- LAKECAST_MOVIE_ARGS...]
#
#   -n TASKS     array size N (default 4): #SBATCH --array=0-(N-1)
#   -b LAKECAST  the lakecast binary (default: build/src/lakecast next to this script)
#   -p PARTITION a Slurm partition (default: the cluster's default)
#   -f DIR       frame folder, on a file system every node sees
#   -o FILE      the MP4 the encode job writes
#   after --      the scene and movie flags, e.g. scene.toml --fps 24 --duration 10
#
# It prints the two job ids. A failed or killed task can simply be resubmitted: --resume
# skips the frames already complete, and every frame is written under a temporary name and
# renamed, so no frame is ever half-written. Frames are bit-identical to an unsharded run.
set -euo pipefail

if [ -n "${SLURM_JOB_ID:-}" ]; then
    # -- inside Slurm: the arguments were resolved at submission --
    lakecast="$1"
    frames="$2"
    movie="$3"
    shift 3
    if [ "${LAKECAST_SLURM_STEP:-render}" = "encode" ]; then
        echo "lakecast-movie: encoding $frames -> $movie (job $SLURM_JOB_ID on $(hostname))"
        exec "$lakecast" movie --encode "$frames" -o "$movie"
    fi
    task="${SLURM_ARRAY_TASK_ID:?lakecast-movie: not an array task (submit with --array)}"
    count="${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX + 1))}"
    echo "lakecast-movie: shard $task/$count of $* -> $frames (job $SLURM_JOB_ID on $(hostname))"
    exec "$lakecast" movie "$@" --shard "$task/$count" --resume -o "$frames"
fi

# -- outside Slurm: submit the array and the dependent encode job --
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
tasks=4
lakecast="$here/../../build/src/lakecast"
partition=()
frames=""
movie=""
usage() {
    sed -n '/^# Submit/,/^# It prints/p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
    exit 2
}
while [ $# -gt 0 ]; do
    case "$1" in
        -n) tasks="$2"; shift 2 ;;
        -b) lakecast="$2"; shift 2 ;;
        -p) partition=(--partition "$2"); shift 2 ;;
        -f) frames="$2"; shift 2 ;;
        -o) movie="$2"; shift 2 ;;
        --) shift; break ;;
        -h|--help) usage ;;
        *) echo "movie.sbatch: unknown option '$1'" >&2; usage ;;
    esac
done
[ -n "$frames" ] && [ -n "$movie" ] || { echo "movie.sbatch: -f FRAMES_DIR and -o MOVIE.mp4 are required" >&2; usage; }
[[ "$tasks" =~ ^[1-9][0-9]*$ ]] || { echo "movie.sbatch: -n expects a positive number, found '$tasks'" >&2; exit 2; }
[ -x "$lakecast" ] || { echo "movie.sbatch: lakecast binary '$lakecast' not found (build it or pass -b)" >&2; exit 2; }
command -v sbatch >/dev/null || { echo "movie.sbatch: sbatch not found (is Slurm installed?)" >&2; exit 2; }
abs() { case "$1" in /*) echo "$1" ;; *) echo "$PWD/$1" ;; esac; }
lakecast="$(abs "$lakecast")"
frames="$(abs "${frames%/}")/"
movie="$(abs "$movie")"
mkdir -p "$frames"

array=$(sbatch --parsable "${partition[@]}" --array="0-$((tasks - 1))" \
    --output="${frames}slurm-%A_%a.log" "${BASH_SOURCE[0]}" "$lakecast" "$frames" "$movie" "$@")
array="${array%%;*}"
encode=$(sbatch --parsable "${partition[@]}" --job-name=lakecast-encode \
    --dependency="afterok:$array" --kill-on-invalid-dep=yes --array=0 \
    --export="ALL,LAKECAST_SLURM_STEP=encode" --output="${frames}slurm-encode-%A.log" \
    "${BASH_SOURCE[0]}" "$lakecast" "$frames" "$movie")
encode="${encode%%;*}"
echo "lakecast-movie: submitted render array $array (${tasks} tasks) and encode job $encode"
echo "$array $encode"
