#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer + UndefinedBehaviorSanitizer (gcc, -O1, with
# float-cast-overflow; every UB report is fatal) into build-asan/ and runs it through ctest
# with halt_on_error=1. The tests run the sanitized lakecast binary too.
#
# Run by .ci/run after ./scripts/run-tests.sh, so it must fit in CI's 90 minutes next to
# the normal build and tests. Left out (ctest -E, by name; override with
# LAKECAST_ASAN_EXCLUDE, "" runs everything):
#   debian_package       checks that every library the binary links is in the .deb's
#                        Depends; a sanitized binary links libasan (a correct failure here)
#   install_relocatable  installs and moves the tree: packaging, no code of ours runs that
#                        the other tests do not run
#   movie: ... / demo: ...  the longest tests (ffmpeg encodes, 85-frame movies and the whole
#                        demo, 10-30 s each unsanitized, 3-5x that under ASan); the movie
#                        code they drive is also run by the movie unit tests, and the
#                        renderer, reader and writers by everything else
# Everything else runs: the unit tests, the bad-input corpus and the header/fuzz findings
# through the sanitized binary, the render/thread tests, the pipeline tests.
set -euo pipefail
cd "$(dirname "$0")/.."
B=build-asan
SAN="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all"
if [ ! -f "$B/build.ninja" ]; then
  cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_CXX_FLAGS="$SAN -fno-omit-frame-pointer" -DCMAKE_C_FLAGS="$SAN" \
    -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DLAKECAST_BUILD_BENCH=OFF -DLAKECAST_LAZY_LIBS=OFF
fi
cmake --build "$B" -j "$(nproc)"
# Leak checking stays off: the third-party libraries (GDAL/PROJ, OIIO, fontconfig, TBB)
# keep process-lifetime allocations that LeakSanitizer reports; memory errors and UB are
# what this run is for.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=0:strict_string_checks=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
LAKECAST_ASAN_EXCLUDE="${LAKECAST_ASAN_EXCLUDE-^(debian_package|install_relocatable|movie: .*|demo: .*)$}"
args=(--test-dir "$B" --output-on-failure -j "$(nproc)" --timeout 1500)
[ -n "$LAKECAST_ASAN_EXCLUDE" ] && args+=(-E "$LAKECAST_ASAN_EXCLUDE")
ctest "${args[@]}"
