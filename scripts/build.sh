#!/usr/bin/env bash
# Configures (Release, Ninja) and builds lakecast into build/. Quick when nothing changed.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -f build/build.ninja ] || cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
