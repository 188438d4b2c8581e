#!/bin/sh
# The main job on the project's own demo data: installs what is missing,
# builds focusline, warps the demo town along its route with ogrfocusline
# and draws a before/after picture of it.
set -eu
cd "$(dirname "$0")/.."
scripts/deps.sh demo
cmake -S . -B build -DFOCUSLINE_BUILD_TESTS=OFF -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
cmake --build build -j "$(nproc 2>/dev/null || echo 2)" --target ogrfocusline >/dev/null
mkdir -p build/demo
out=build/demo/town_warped.gpkg
./build/apps/ogrfocusline -overwrite -route_layer route -width 8m 40m -grid 50 \
    "$out" testdata/town.gpkg
/usr/bin/python3 docs/scripts/before_after.py testdata/town.gpkg "$out" \
    build/demo/town_before_after.png "demo town: route widened from 8 m to 40 m"
echo "focusline demo: the warped town is $out (open it in QGIS, or ogrinfo -so $out);"
echo "  a before/after picture is build/demo/town_before_after.png"
