#!/usr/bin/env bash
# ctest lazy_libs: `lakecast --version` maps none of the libraries loaded on first use
# (netCDF, GDAL, Cairo: src/lazy/), and `lakecast info` on the demo loads netCDF through its
# stubs and prints the same as a binary linking it would (the dataset's dimensions).
#   lazy_libs.sh LAKECAST DEMO.nc
set -euo pipefail
exe=$1 demo=$2
log=$(LD_DEBUG=files "$exe" --version 2>&1 >/dev/null)
if grep -E 'file=lib(gdal|netcdf|cairo)\.so' <<<"$log" >/dev/null; then
    echo "FAIL: lakecast --version loads a library meant for first use:"
    grep -E 'file=lib(gdal|netcdf|cairo)\.so' <<<"$log" | head -3
    exit 1
fi
out=$(LAKECAST_TRACE_LAZY=1 "$exe" info "$demo" 2>&1)
grep -q 'loaded libnetcdf.so' <<<"$out" || { echo "FAIL: info did not load netCDF lazily"; exit 1; }
grep -q 'x = 330' <<<"$out" || { echo "FAIL: info output lacks the demo's dimensions"; exit 1; }
echo "ok"
