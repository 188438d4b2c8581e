#!/bin/sh
# Installs the build tree into a scratch prefix, then builds a project that
# finds libfocusline with find_package(focusline) and one that uses
# pkg-config, and runs both: each must print the warped point (50, 46).
# Usage: install_consumer.sh <build dir> <source dir> <scratch dir>
set -eu
build=$1 src=$2 scratch=$3
rm -rf "$scratch"
mkdir -p "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
cmake -S "$src/tests/consumer" -B "$scratch/cmake" \
    -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/cmake" >/dev/null
want="0.1.0 50.000000 46.000000"
got=$(LD_LIBRARY_PATH="$scratch/prefix/lib:$scratch/prefix/lib64:${LD_LIBRARY_PATH:-}" \
    "$scratch/cmake/consumer")
[ "$got" = "$want" ] || { echo "find_package consumer printed '$got', want '$want'"; exit 1; }
pcdir=$(dirname "$(find "$scratch/prefix" -name focusline.pc | head -n 1)")
flags=$(PKG_CONFIG_PATH="$pcdir" pkg-config --cflags --libs focusline)
# shellcheck disable=SC2086
cc -std=c11 -o "$scratch/pc_consumer" "$src/tests/consumer/main.c" $flags
got=$(LD_LIBRARY_PATH="$scratch/prefix/lib:$scratch/prefix/lib64:${LD_LIBRARY_PATH:-}" \
    "$scratch/pc_consumer")
[ "$got" = "$want" ] || { echo "pkg-config consumer printed '$got', want '$want'"; exit 1; }
echo "installed headers, library, CMake package and pkg-config file all work"
