#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the embedded demo lake:
# 'lakecast demo' writes the paper's figure set and index.html into demo_out/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
./build/src/lakecast demo -o demo_out "$@"
echo "open demo_out/index.html"
