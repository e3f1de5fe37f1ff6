#!/usr/bin/env bash
# ctest lazy_libs: `lakecast --version` maps none of the libraries loaded on first use
# (netCDF, GDAL, Cairo, Highway: src/lazy/), and `lakecast info` on the demo loads netCDF through its
# stubs and prints the same as a binary linking it would (the dataset's dimensions); its CRS
# facts come from the cache after the first run (no GDAL then), the same text each time,
# and a corrupt cache entry is recomputed and replaced. A repeated `lakecast render` of the
# demo maps no libgdal (its shoreline rings come from the cache, src/io/shoreline_cache.cpp)
# and writes the same image; a damaged ring entry is read anew and replaced. A library that
# cannot be loaded is one message naming it and what to install, exit status 2.
#   lazy_libs.sh LAKECAST DEMO.nc
set -euo pipefail
exe=$1 demo=$2
log=$(LD_DEBUG=files "$exe" --version 2>&1 >/dev/null)
if grep -E 'file=lib(gdal|netcdf|cairo|hwy)\.so' <<<"$log" >/dev/null; then
    echo "FAIL: lakecast --version loads a library meant for first use:"
    grep -E 'file=lib(gdal|netcdf|cairo|hwy)\.so' <<<"$log" | head -3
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

# Render: the first run reads the shoreline with GDAL, the next ones take the cached rings.
# Images compared from their first IDAT chunk on (the text chunks before it hold timings).
pixels() { tail -c +"$(LC_ALL=C grep -obUa IDAT "$1" | head -1 | cut -d: -f1)" "$1"; }
samepixels() { cmp -s <(pixels "$1") <(pixels "$2"); }
render() { LAKECAST_CACHE_DIR=$cache LAKECAST_TRACE_LAZY=1 "$exe" render "$demo" --width 96 --height 54 -o "$1" 2>&1; }
cold=$(render "$cache/cold.png")
grep -q 'loaded libgdal.so' <<<"$cold" || { echo "FAIL: a render with an empty ring cache did not load GDAL"; exit 1; }
rings=$(ls "$cache"/rings-*.bin) || { echo "FAIL: no shoreline ring entry stored"; exit 1; }
warm=$(render "$cache/warm.png")
if grep -q 'loaded libgdal.so' <<<"$warm"; then echo "FAIL: a warm render loaded GDAL"; exit 1; fi
samepixels "$cache/cold.png" "$cache/warm.png" || { echo "FAIL: the warm render's image differs"; exit 1; }
log=$(LAKECAST_CACHE_DIR=$cache LD_DEBUG=files "$exe" render "$demo" --width 96 --height 54 -o "$cache/warm2.png" 2>&1 >/dev/null)
if grep -E 'file=libgdal\.so' <<<"$log" >/dev/null; then echo "FAIL: a warm render maps libgdal"; exit 1; fi
good=$(od -An -tx1 "$rings" | tr -d ' \n')
head -c 40 "$rings" >"$rings.tmp" && mv "$rings.tmp" "$rings"
again=$(render "$cache/again.png")
grep -q 'loaded libgdal.so' <<<"$again" || { echo "FAIL: a damaged ring entry was used"; exit 1; }
grep -q 'shoreline cache: .*reading .* again' <<<"$again" || { echo "FAIL: the damaged ring entry was not reported"; exit 1; }
samepixels "$cache/cold.png" "$cache/again.png" || { echo "FAIL: the image differs after a damaged ring entry"; exit 1; }
[ "$(od -An -tx1 "$rings" | tr -d ' \n')" = "$good" ] || { echo "FAIL: the damaged ring entry was not replaced"; exit 1; }

# A library that cannot be loaded (here a non-ELF file of its SONAME first on the path)
soname=$(sed -n 's/^lakecast: loaded \(libnetcdf\.so[^ ]*\) .*/\1/p' <<<"$out")
[ -n "$soname" ] || { echo "FAIL: no netCDF SONAME in the trace"; exit 1; }
mkdir "$cache/badlib"
echo "not a library" >"$cache/badlib/$soname"
set +e
bad=$(LD_LIBRARY_PATH=$cache/badlib "$exe" info "$demo" 2>&1 >/dev/null)
status=$?
set -e
[ "$status" = 2 ] || { echo "FAIL: a library that cannot be loaded: exit status $status, expected 2"; exit 1; }
[ "$(wc -l <<<"$bad")" -le 2 ] || { echo "FAIL: more than one message: $bad"; exit 1; }
grep -q "cannot load the shared library $soname" <<<"$bad" && grep -q 'Install ' <<<"$bad" &&
    ! grep -q 'internal error' <<<"$bad" || { echo "FAIL: unclear message: $bad"; exit 1; }
echo "ok"
