#!/usr/bin/env bash
# compare_vtk.sh -- the reference scene (the demo lake, 1920x1080, step = half the smallest
# exaggerated spacing, exaggeration 100) rendered by lakecast and by VTK's CPU ray caster
# (vtkFixedPointVolumeRayCastMapper, bench/vtk_lake.py on the same NetCDF grid, value range,
# image size, world step and opacity scale), interleaved in one run: ROUNDS rounds of
#   lakecast bench (SIMD)  |  lakecast bench --cached (fixed-camera movie)  |  VTK
# then the medians of the rounds and the ratios, of wall time per frame and of CPU time per
# frame (lakecast: process CPU during the frames; VTK: its process's CPU share during the
# frames times the wall time per frame). On a loaded machine the CPU ratio is the steadier
# one. Needs python3-vtk9, xvfb and xauth
# (apt-get install -y python3-vtk9 xvfb xauth) and a built lakecast.
#
#   bench/compare_vtk.sh [ROUNDS] [FRAMES]        (defaults 3 and 20)
#   WIDTH=960 HEIGHT=540 bench/compare_vtk.sh     (another image size)
#
# The machine may be shared: the numbers of one run are comparable with each other only.
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS=${1:-3}
FRAMES=${2:-20}
WIDTH=${WIDTH:-1920}
HEIGHT=${HEIGHT:-1080}
LAKECAST=${LAKECAST:-build/src/lakecast}
DATA=data/demo/chaohu_chla.nc
PY=/usr/bin/python3
export LAKECAST_DATA=${LAKECAST_DATA:-$PWD/data}  # for a lakecast outside the build tree
OUT=$(mktemp -d /tmp/compare_vtk.XXXXXX)
trap 'rm -rf "$OUT"' EXIT

[ -x "$LAKECAST" ] || { echo "compare_vtk.sh: $LAKECAST not built (scripts/build.sh)" >&2; exit 2; }
$PY -c "import vtk" 2>/dev/null || { echo "compare_vtk.sh: python3-vtk9 missing" >&2; exit 2; }
command -v xvfb-run >/dev/null || { echo "compare_vtk.sh: xvfb-run missing (xvfb)" >&2; exit 2; }

# The TF range lakecast uses (tf.scope = series: min/max over all time steps)
"$LAKECAST" tf "$DATA" --json "$OUT/tf.json" -o "$OUT/band.png" >/dev/null 2>&1
read -r LO HI < <($PY -c "import json,sys; r=json.load(open('$OUT/tf.json'))['range']; print(r[0], r[1])")
echo "data=$DATA range=[$LO, $HI] size=${WIDTH}x${HEIGHT} frames=$FRAMES rounds=$ROUNDS"
echo "load_before=$(cut -d' ' -f1-3 /proc/loadavg) cores=$(nproc)"

field() {  # field FILE KEY -> the first numeric value of "KEY": in a lakecast bench JSON
    $PY -c "import json,sys; print(json.load(open('$1'))['results'][0]['$2'])"
}

for r in $(seq 1 "$ROUNDS"); do
    "$LAKECAST" bench --frames "$FRAMES" --marcher simd --width "$WIDTH" --height "$HEIGHT" \
        -o "$OUT/lc_$r.json" 2>/dev/null
    "$LAKECAST" bench --frames "$FRAMES" --marcher simd --width "$WIDTH" --height "$HEIGHT" \
        --cached -o "$OUT/lcc_$r.json" 2>/dev/null
    xvfb-run -a -s "-screen 0 ${WIDTH}x${HEIGHT}x24" $PY bench/vtk_lake.py --data "$DATA" \
        --range "$LO" "$HI" --width "$WIDTH" --height "$HEIGHT" --frames "$FRAMES" \
        --repeats 1 --wait-idle 0 --mappers fixedpoint --png-prefix "$OUT/vtk" \
        >"$OUT/vtk_$r.txt" 2>&1 || { cat "$OUT/vtk_$r.txt" >&2; exit 1; }
    lc=$(field "$OUT/lc_$r.json" ms_per_frame_median)
    lcc=$(field "$OUT/lcc_$r.json" ms_per_frame_median)
    lcCpu=$(field "$OUT/lc_$r.json" cpu_ms_per_frame_median)
    lccCpu=$(field "$OUT/lcc_$r.json" cpu_ms_per_frame_median)
    vtk=$(sed -n 's/^vtk_fixedpoint_ms_per_frame=//p' "$OUT/vtk_$r.txt")
    vtkBusy=$(sed -n 's/^vtk_fixedpoint_own_cpu_cores_busy=//p' "$OUT/vtk_$r.txt")
    vtkCpu=$($PY -c "print('%.2f' % ($vtk * $vtkBusy))")
    echo "round $r: wall: lakecast ${lc} ms, lakecast cached ${lcc} ms, vtk ${vtk} ms;" \
        "cpu: lakecast ${lcCpu} ms, cached ${lccCpu} ms, vtk ${vtkCpu} ms" \
        "(load $(cut -d' ' -f1 /proc/loadavg))"
    echo "$lc $lcc $vtk $lcCpu $lccCpu $vtkCpu" >>"$OUT/rounds.txt"
done
echo "load_after=$(cut -d' ' -f1-3 /proc/loadavg)"
$PY - "$OUT/rounds.txt" <<'PYEOF'
import statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
lc, lcc, vtk, lcCpu, lccCpu, vtkCpu = (statistics.median(c) for c in zip(*rows))
print("median_lakecast_ms=%.2f" % lc)
print("median_lakecast_cached_ms=%.2f" % lcc)
print("median_vtk_fixedpoint_ms=%.2f" % vtk)
print("ratio_vtk_over_lakecast=%.2f" % (vtk / lc))
print("ratio_vtk_over_lakecast_cached=%.2f" % (vtk / lcc))
print("median_lakecast_cpu_ms=%.2f" % lcCpu)
print("median_lakecast_cached_cpu_ms=%.2f" % lccCpu)
print("median_vtk_fixedpoint_cpu_ms=%.2f" % vtkCpu)
print("cpu_ratio_vtk_over_lakecast=%.2f" % (vtkCpu / lcCpu))
print("cpu_ratio_vtk_over_lakecast_cached=%.2f" % (vtkCpu / lccCpu))
PYEOF
