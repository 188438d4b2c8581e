#!/bin/sh
# The test command: installs what is missing, then configures, builds and
# runs every test twice, in a normal build (build/) and in a build with
# AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/).
set -eu
cd "$(dirname "$0")/.."
scripts/deps.sh test
jobs=$(nproc 2>/dev/null || echo 2)
for variant in build build-asan; do
    sanitize=OFF
    [ "$variant" = build-asan ] && sanitize=ON
    echo "== focusline: $variant (sanitizers $sanitize)"
    cmake -S . -B "$variant" -DFOCUSLINE_SANITIZE=$sanitize -DFOCUSLINE_BUILD_TESTS=ON \
        -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
    cmake --build "$variant" -j "$jobs"
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
        ctest --test-dir "$variant" --output-on-failure -j "$jobs"
done
echo "== focusline: all tests passed"
