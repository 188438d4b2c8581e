#!/bin/sh
# Installs the Debian 12 packages focusline needs that are missing.
# Usage: scripts/deps.sh [build|demo|test]
#   demo also installs what the demo's picture needs, test what tests need
set -eu
want="build-essential cmake pkg-config libgdal-dev gdal-bin libproj-dev proj-bin libgeos-dev"
if [ "${1:-build}" = demo ]; then
    want="$want python3 python3-gdal python3-matplotlib"
fi
if [ "${1:-build}" = test ]; then
    want="$want libcmocka-dev python3 python3-gdal python3-pytest python3-sphinx qgis python3-qgis qgis-providers libxml2-utils"
fi
missing=""
for p in $want; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
        missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "focusline: installing Debian packages:$missing"
if [ "$(id -u)" = 0 ]; then sudo=""; else sudo="sudo"; fi
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends $missing
