#!/usr/bin/env bash
# libFuzzer targets for lakecast's parsers, in their own build folder (build-fuzz/, clang,
# ASan + UBSan; not part of build/ or ctest).
#
#   scripts/fuzz.sh build                  configure + build the four targets
#   scripts/fuzz.sh run TARGET SECONDS     fuzz one target (scene, palette, shoreline,
#                                          netcdf) from fuzz/corpus/TARGET, new inputs go
#                                          to build-fuzz/corpus/TARGET; crashes to
#                                          build-fuzz/findings/
#   scripts/fuzz.sh merge TARGET           minimise the new inputs into fuzz/corpus/TARGET
#   scripts/fuzz.sh check                  run every target once over its kept corpus
#
# Needs clang-14, libfuzzer-14-dev and libclang-rt-14-dev (installed here if missing).
set -euo pipefail
cd "$(dirname "$0")/.."
B=build-fuzz
need=(clang-14 libfuzzer-14-dev libclang-rt-14-dev)
missing=()
for p in "${need[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq "${missing[@]}"
fi

max_len() {
  case "$1" in
    scene) echo 4096 ;; palette) echo 2048 ;; shoreline) echo 8192 ;; netcdf) echo 16384 ;;
    *) echo "unknown target '$1' (scene, palette, shoreline, netcdf)" >&2; exit 2 ;;
  esac
}

build() {
  if [ ! -f "$B/build.ninja" ]; then
    CC=clang-14 CXX=clang++-14 cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_C_FLAGS="-O1 -g -fsanitize=fuzzer-no-link,address,undefined" \
      -DCMAKE_CXX_FLAGS="-O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fsanitize=float-cast-overflow" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
      -DLAKECAST_BUILD_TESTS=OFF -DLAKECAST_BUILD_BENCH=OFF -DLAKECAST_BUILD_FUZZ=ON
  fi
  cmake --build "$B" -j "$(nproc)" --target fuzz_scene fuzz_palette fuzz_shoreline fuzz_netcdf
}

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:halt_on_error=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"

case "${1:-build}" in
  build) build ;;
  run)
    t="${2:?target}"; secs="${3:-600}"
    build >/dev/null
    mkdir -p "$B/corpus/$t" "$B/findings" "$B/tmp"
    TMPDIR="$PWD/$B/tmp" "$B/fuzz/fuzz_$t" -max_total_time="$secs" -max_len="$(max_len "$t")" \
      -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$B/findings/${t}-" "$B/corpus/$t" "fuzz/corpus/$t"
    ;;
  merge)
    t="${2:?target}"
    mkdir -p "$B/tmp"
    TMPDIR="$PWD/$B/tmp" "$B/fuzz/fuzz_$t" -merge=1 -max_len="$(max_len "$t")" \
      "fuzz/corpus/$t" "$B/corpus/$t"
    ;;
  check)
    build >/dev/null
    mkdir -p "$B/tmp"
    for t in scene palette shoreline netcdf; do
      TMPDIR="$PWD/$B/tmp" "$B/fuzz/fuzz_$t" -runs=0 "fuzz/corpus/$t"
    done
    ;;
  *) sed -n '2,13p' "$0"; exit 2 ;;
esac
