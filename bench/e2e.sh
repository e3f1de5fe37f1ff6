#!/usr/bin/env bash
# e2e.sh -- process start to exit, interleaved, for one or more lakecast binaries:
#   lakecast --version | lakecast info (demo) | lakecast render (demo, WxH) -o file
# ROUNDS rounds (default 10); prints the median wall and CPU (user + sys) ms per command
# and binary. The shell cache of the binaries that have one is warmed first (one render),
# so `render` is the repeated, cached case; NOCACHE=1 measures the uncached one.
#   bench/e2e.sh [ROUNDS] [LAKECAST [OTHER_LAKECAST...]]
#   WIDTH=1280 HEIGHT=720 (defaults)
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS=${1:-10}
WIDTH=${WIDTH:-1280}
HEIGHT=${HEIGHT:-720}
OUT=$(mktemp -d /tmp/lakecast_e2e.XXXXXX)
trap 'rm -rf "$OUT"' EXIT
export LAKECAST_CACHE_DIR="$OUT/cache"
[ "${NOCACHE:-0}" = 1 ] && export LAKECAST_NO_CACHE=1
BINS=("${@:2}")
[ ${#BINS[@]} -gt 0 ] || BINS=(build/src/lakecast)
DATA=data/demo/chaohu_chla.nc
echo "rounds=$ROUNDS size=${WIDTH}x${HEIGHT} load_before=$(cut -d' ' -f1-3 /proc/loadavg) cores=$(nproc)"
for b in "${BINS[@]}"; do "$b" render --width "$WIDTH" --height "$HEIGHT" -o "$OUT/warm.png" >/dev/null 2>&1; done

run() {  # run LABEL BIN ARGS... -> appends "label wall_ms cpu_ms" to $OUT/times
    # (wait4's rusage: microseconds, not the 10 ms steps of /usr/bin/time)
    local label=$1; shift
    echo "$label $(/usr/bin/python3 -c '
import os, subprocess, sys, time
t0 = time.perf_counter()
p = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
_, status, ru = os.wait4(p.pid, 0)
wall = time.perf_counter() - t0
if status != 0: sys.exit("command failed: " + " ".join(sys.argv[1:]))
print("%.1f %.1f" % (wall * 1e3, (ru.ru_utime + ru.ru_stime) * 1e3))' "$@")" >>"$OUT/times"
}
for r in $(seq 1 "$ROUNDS"); do
    for i in "${!BINS[@]}"; do
        b=${BINS[$i]}
        run "bin$i:--version" "$b" --version
        run "bin$i:info" "$b" info "$DATA"
        run "bin$i:render" "$b" render --width "$WIDTH" --height "$HEIGHT" -o "$OUT/r$i.png"
    done
done
echo "load_after=$(cut -d' ' -f1-3 /proc/loadavg)"
for i in "${!BINS[@]}"; do echo "bin$i = ${BINS[$i]}"; done
/usr/bin/python3 - "$OUT/times" <<'PYEOF'
import statistics, sys, collections
rows = collections.OrderedDict()
for line in open(sys.argv[1]):
    label, wall, cpu = line.split()
    rows.setdefault(label, []).append((float(wall), float(cpu)))
print("%-18s %14s %14s" % ("command", "median wall ms", "median CPU ms"))
for label, v in rows.items():
    print("%-18s %14.1f %14.1f" % (label, statistics.median(w for w, _ in v),
                                  statistics.median(c for _, c in v)))
PYEOF
