#!/usr/bin/env bash
# ctest lazy_libs: `lakecast --version` maps none of the libraries loaded on first use
# (netCDF, GDAL, Cairo: src/lazy/), and `lakecast info` on the demo loads netCDF through its
# stubs and prints the same as a binary linking it would (the dataset's dimensions); its CRS
# facts come from the cache after the first run (no GDAL then), the same text each time,
# and a corrupt cache entry is recomputed and replaced.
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
cache=$(mktemp -d "${TMPDIR:-/tmp}/lazy_libs.XXXXXX")
trap 'rm -rf "$cache"' EXIT
first=$(LAKECAST_CACHE_DIR=$cache LAKECAST_TRACE_LAZY=1 "$exe" info "$demo" 2>&1)
grep -q 'loaded libgdal.so' <<<"$first" || { echo "FAIL: an empty cache did not load GDAL"; exit 1; }
entry=$(ls "$cache"/crs-*.txt)
second=$(LAKECAST_CACHE_DIR=$cache LAKECAST_TRACE_LAZY=1 "$exe" info "$demo" 2>&1)
if grep -q 'loaded libgdal.so' <<<"$second"; then echo "FAIL: the cached CRS still loaded GDAL"; exit 1; fi
[ "$(grep -v '^lakecast: loaded' <<<"$first")" = "$(grep -v '^lakecast: loaded' <<<"$second")" ] ||
    { echo "FAIL: info differs with the CRS from the cache"; exit 1; }
grep -q 'CRS: WGS 84 / UTM zone 50N (EPSG:32650)' <<<"$second" || { echo "FAIL: CRS name"; exit 1; }
good=$(cat "$entry")
for bad in "garbage" "$(head -c 100 "$entry")" "$(sed '3s/.*/1 0 99 498/' "$entry")"; do
    printf '%s' "$bad" >"$entry"
    third=$(LAKECAST_CACHE_DIR=$cache LAKECAST_TRACE_LAZY=1 "$exe" info "$demo" 2>&1)
    grep -q 'loaded libgdal.so' <<<"$third" || { echo "FAIL: a corrupt entry was used"; exit 1; }
    [ "$(grep -v '^lakecast: loaded' <<<"$first")" = "$(grep -v '^lakecast: loaded' <<<"$third")" ] ||
        { echo "FAIL: info differs after a corrupt entry"; exit 1; }
    [ "$(cat "$entry")" = "$good" ] || { echo "FAIL: the corrupt entry was not replaced"; exit 1; }
done
echo "ok"
