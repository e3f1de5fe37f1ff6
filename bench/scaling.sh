#!/usr/bin/env bash
# scaling.sh -- the scaling tables of bench/README.md, from `lakecast bench` (reference
# scene settings: view reference, exaggeration 100, step 0.5, frequency TF, SIMD marcher):
#   1. time against pixels (480x270 .. 3840x2160, the demo grid)
#   2. time against grid size: the demo grid and 2x2 / 4x4 finer synthetic grids
#      (`lakecast synth --refine N`: 4x and 16x the columns), 1920x1080
#   3. time against threads (1, 2), 1920x1080, plain and --cached
# The pixel table has a --cached row (fixed-camera movie frame) per size too.
# Prints markdown tables (median wall ms/frame and process CPU ms/frame).
#   bench/scaling.sh [FRAMES]        (default 5)
#   LAKECAST_OLD=/path/to/old/lakecast bench/scaling.sh   (every row also for the old binary,
#                                     run just before the new one: old and new interleaved)
set -euo pipefail
cd "$(dirname "$0")/.."
FRAMES=${1:-5}
LAKECAST=${LAKECAST:-build/src/lakecast}
LAKECAST_OLD=${LAKECAST_OLD:-}
export LAKECAST_DATA=${LAKECAST_DATA:-$PWD/data}  # for a lakecast outside the build tree
OUT=$(mktemp -d /tmp/lakecast_scaling.XXXXXX)
trap 'rm -rf "$OUT"' EXIT
export LAKECAST_CACHE_DIR="$OUT/cache"
PY=/usr/bin/python3
scene() {  # scene FILE DATA_DIR(or "") -> a reference-like scene
    {
        echo "[data]"
        if [ -n "$2" ]; then
            echo "file = \"$2/chaohu_chla.nc\""
            echo "shoreline = \"$2/chaohu_shoreline.geojson\""
        fi
        printf '[tf]\nkind = "frequency"\n[camera]\nview = "reference"\n'
        printf '[render]\nwidth = 1920\nheight = 1080\nstep = 0.5\nexaggeration = 100.0\nshading = false\n'
    } >"$1"
}
row() {  # row LABEL JSON
    $PY - "$1" "$2" <<'PYEOF'
import json, sys
r = json.load(open(sys.argv[2]))["results"][0]
print("| %s | %d | %d | %d | %.1f | %.1f | %.1f | %.1f |" % (sys.argv[1], r["rays"], r["rays_in_water"],
      r["samples_per_frame"], r["cpu_ms_per_frame_median"], r["ms_per_frame_median"],
      r["interval_ms"], r["march_ms"]))
PYEOF
}
bench_row() {  # bench_row LABEL BENCH_ARGS... : one row per binary (old first when set)
    local label=$1
    shift
    if [ -n "$LAKECAST_OLD" ]; then
        "$LAKECAST_OLD" bench "$@" -o "$OUT/row.json" 2>/dev/null
        row "$label (old)" "$OUT/row.json"
        "$LAKECAST" bench "$@" -o "$OUT/row.json" 2>/dev/null
        row "$label (new)" "$OUT/row.json"
    else
        "$LAKECAST" bench "$@" -o "$OUT/row.json" 2>/dev/null
        row "$label" "$OUT/row.json"
    fi
}
HEAD="| run | rays traced | rays in water | samples | CPU ms/frame | wall ms/frame | interval ms (sum) | march ms (sum) |
|---|---|---|---|---|---|---|---|"
echo "load_before=$(cut -d' ' -f1-3 /proc/loadavg) cores=$(nproc) frames=$FRAMES"
scene "$OUT/g1.toml" ""
for n in 2 4; do
    mkdir -p "$OUT/g$n"
    "$LAKECAST" synth --refine "$n" -o "$OUT/g$n" >/dev/null
    scene "$OUT/g$n.toml" "$OUT/g$n"
done
echo; echo "### Pixels (demo grid 330 x 66 x 5)"; echo "$HEAD"
for s in 480x270 960x540 1920x1080 3840x2160; do
    bench_row "$s" --scene "$OUT/g1.toml" --marcher simd --frames "$FRAMES" \
        --width "${s%x*}" --height "${s#*x}"
    bench_row "$s, --cached" --scene "$OUT/g1.toml" --marcher simd --frames "$FRAMES" \
        --width "${s%x*}" --height "${s#*x}" --cached
done
echo; echo "### Grid size (1920x1080)"; echo "$HEAD"
for g in 1 2 4; do
    case $g in 1) label="330 x 66 x 5 (demo)";; 2) label="660 x 132 x 5 (4x)";; 4) label="1320 x 264 x 5 (16x)";; esac
    bench_row "$label" --scene "$OUT/g$g.toml" --marcher simd --frames "$FRAMES"
done
echo; echo "### Threads (1920x1080, demo grid)"; echo "$HEAD"
for t in 1 2; do
    bench_row "$t thread(s)" --scene "$OUT/g1.toml" --marcher simd --frames "$FRAMES" --threads "$t"
    bench_row "$t thread(s), --cached" --scene "$OUT/g1.toml" --marcher simd --frames "$FRAMES" \
        --threads "$t" --cached
done
echo "load_after=$(cut -d' ' -f1-3 /proc/loadavg)"
