#!/usr/bin/env bash
# scaling.sh -- the scaling tables of bench/README.md, from `lakecast bench` (reference
# scene settings: view reference, exaggeration 100, step 0.5, frequency TF, SIMD marcher):
#   1. time against pixels (480x270 .. 3840x2160, the demo grid)
#   2. time against grid size: the demo grid and 2x2 / 4x4 finer synthetic grids
#      (`lakecast synth --refine N`: 4x and 16x the columns), 1920x1080
#   3. time against threads (1, 2), 1920x1080, plain and --cached
# Prints markdown tables (median wall ms/frame and process CPU ms/frame).
#   bench/scaling.sh [FRAMES]        (default 5)
set -euo pipefail
cd "$(dirname "$0")/.."
FRAMES=${1:-5}
LAKECAST=${LAKECAST:-build/src/lakecast}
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
    "$LAKECAST" bench --scene "$OUT/g1.toml" --marcher simd --frames "$FRAMES" \
        --width "${s%x*}" --height "${s#*x}" -o "$OUT/p.json" 2>/dev/null
    row "$s" "$OUT/p.json"
done
echo; echo "### Grid size (1920x1080)"; echo "$HEAD"
for g in 1 2 4; do
    "$LAKECAST" bench --scene "$OUT/g$g.toml" --marcher simd --frames "$FRAMES" -o "$OUT/g.json" 2>/dev/null
    case $g in 1) label="330 x 66 x 5 (demo)";; 2) label="660 x 132 x 5 (4x)";; 4) label="1320 x 264 x 5 (16x)";; esac
    row "$label" "$OUT/g.json"
done
echo; echo "### Threads (1920x1080, demo grid)"; echo "$HEAD"
for t in 1 2; do
    "$LAKECAST" bench --scene "$OUT/g1.toml" --marcher simd --frames "$FRAMES" --threads "$t" -o "$OUT/t.json" 2>/dev/null
    row "$t thread(s)" "$OUT/t.json"
    "$LAKECAST" bench --scene "$OUT/g1.toml" --marcher simd --frames "$FRAMES" --threads "$t" --cached -o "$OUT/t.json" 2>/dev/null
    row "$t thread(s), --cached" "$OUT/t.json"
done
echo "load_after=$(cut -d' ' -f1-3 /proc/loadavg)"
