#!/bin/sh
# The main job on the project's own demo data: installs what is missing,
# builds focusline and runs it.
set -eu
cd "$(dirname "$0")/.."
scripts/deps.sh build
cmake -S . -B build -DFOCUSLINE_BUILD_TESTS=OFF >/dev/null
cmake --build build -j "$(nproc 2>/dev/null || echo 2)" >/dev/null
./build/examples/focusline_demo
