#!/usr/bin/env bash
# ThreadSanitizer run of the render / thread tests (tests/reliability/test_render_threads.cpp:
# renderFrame from several threads at once; tests/render/test_render_frame.cpp: the tiled,
# multi-threaded frame loop). Builds only the lakecast_thread_tests target (render and
# geometry libraries) with gcc -fsanitize=thread into build-tsan/ and runs it with
# halt_on_error=1. Not part of ctest or .ci/run (a second sanitizer build would not fit in
# CI's time limit next to the ASan one); run it by hand after touching the renderer's
# threading. Embree and TBB are not instrumented: races inside them are not seen, and their
# own synchronisation is invisible to TSan (see README "Limits" for the result).
set -euo pipefail
cd "$(dirname "$0")/.."
B=build-tsan
if [ ! -f "$B/build.ninja" ]; then
  cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" -DCMAKE_C_FLAGS="-fsanitize=thread" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DLAKECAST_BUILD_BENCH=OFF
fi
cmake --build "$B" -j "$(nproc)" --target lakecast_thread_tests
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}"
"$B/tests/lakecast_thread_tests" "${@}"
