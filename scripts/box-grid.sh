#!/usr/bin/env bash
# box-grid.sh -- a CF NetCDF z-level grid over a box with a synthetic temperature field, for
# lakes that come as a bathymetry only (no model output yet): pair it with --bathymetry.
#
#   scripts/box-grid.sh OUT.nc EPSG XMIN YMIN XMAX YMAX CELL DEPTH
#
# Cell centres XMIN+CELL/2 .. (projected CRS units, metres), 16 z-levels down to DEPTH m, one
# time step. temp(z, y, x) = 5 + 13 exp(-z/25) (0.75 + 0.25 x') - 1.5 y' z/(z+40), with x', y'
# in 0..1 across the box: a warm surface layer over a cold deep lake, warmer to the east
# and upwelled (cooler) to the north. No depth or mask variable: every column is water, so
# `lakecast render/shell --bathymetry` takes the lake outline from the raster's valid cells.
# Needs ncgen (Debian netcdf-bin).
set -euo pipefail
if [ $# -ne 8 ]; then
    sed -n '4,5p' "$0" >&2
    exit 2
fi
out=$1 epsg=$2 xmin=$3 ymin=$4 xmax=$5 ymax=$6 cell=$7 depth=$8
command -v ncgen >/dev/null || { echo "box-grid.sh: ncgen not found (apt-get install netcdf-bin)" >&2; exit 2; }
tmp=$(mktemp "${TMPDIR:-/tmp}/box-grid.XXXXXX.cdl")
trap 'rm -f "$tmp"' EXIT
awk -v epsg="$epsg" -v xmin="$xmin" -v ymin="$ymin" -v xmax="$xmax" -v ymax="$ymax" \
    -v cell="$cell" -v depth="$depth" 'BEGIN {
    nx = int((xmax - xmin) / cell + 0.5); ny = int((ymax - ymin) / cell + 0.5); nz = 16
    if (nx < 2 || ny < 2 || depth <= 0) { print "box-grid.sh: empty box or depth" > "/dev/stderr"; exit 2 }
    printf "netcdf box {\ndimensions:\n  time = 1 ;\n  z = %d ;\n  y = %d ;\n  x = %d ;\n", nz, ny, nx
    print "variables:"
    print "  double time(time) ;\n    time:units = \"days since 2020-07-01 00:00:00\" ;"
    print "  double z(z) ;\n    z:standard_name = \"depth\" ;\n    z:positive = \"down\" ;\n    z:units = \"m\" ;"
    print "  double y(y) ;\n    y:standard_name = \"projection_y_coordinate\" ;\n    y:units = \"m\" ;"
    print "  double x(x) ;\n    x:standard_name = \"projection_x_coordinate\" ;\n    x:units = \"m\" ;"
    printf "  int crs ;\n    crs:epsg_code = \"EPSG:%s\" ;\n", epsg
    print "  float temp(time, z, y, x) ;\n    temp:standard_name = \"sea_water_temperature\" ;"
    print "    temp:long_name = \"synthetic temperature\" ;\n    temp:units = \"degC\" ;\n    temp:grid_mapping = \"crs\" ;"
    print "data:\n  time = 0 ;"
    # z-levels stretched towards the surface: depth * ((k + 0.5) / nz)^2
    printf "  z ="; for (k = 0; k < nz; k++) { zk[k] = depth * ((k + 0.5) / nz) ^ 2; printf "%s %.3f", (k ? "," : ""), zk[k] } print " ;"
    printf "  y ="; for (j = 0; j < ny; j++) printf "%s %.3f", (j ? "," : ""), ymin + (j + 0.5) * cell; print " ;"
    printf "  x ="; for (i = 0; i < nx; i++) printf "%s %.3f", (i ? "," : ""), xmin + (i + 0.5) * cell; print " ;"
    printf "  temp ="
    n = 0
    for (k = 0; k < nz; k++) for (j = 0; j < ny; j++) for (i = 0; i < nx; i++) {
        xp = (i + 0.5) / nx; yp = (j + 0.5) / ny; zz = zk[k]
        t = 5 + 13 * exp(-zz / 25) * (0.75 + 0.25 * xp) - 1.5 * yp * zz / (zz + 40)
        printf "%s%s%.3f", (n ? "," : ""), (n % 12 ? " " : "\n    "), t; n++
    }
    print " ;\n}"
}' > "$tmp"
ncgen -k nc4 -o "$out" "$tmp"
echo "wrote $out"
