#!/bin/sh
# ci-asan.sh: the whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer: a Debug build
# with DS_SANITIZE=ON in build-asan/, every ctest test (Chromium, which the report and page tests start,
# is not instrumented; dampspec and the test programs are). Leaks inside the font stack PLplot's
# cairo driver reaches (fontconfig, freetype, pango, cairo caches kept for the process's life) are
# suppressed by tests/lsan.supp; anything else fails the job.
set -eu
cd "$(dirname "$0")/.."
# -O1 in the Debug build, as the sanitizers' own documentation advises: the suite runs about twice as fast
# as at -O0 and every report keeps its line numbers.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG="-g -O1" -DDS_SANITIZE=ON >/dev/null
cmake --build build-asan -j "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$(pwd)/tests/lsan.supp:print_suppressions=0"
# The bindings tests load libdampspec into python3 and octave, which would need the ASan runtime preloaded
# into an uninstrumented interpreter: they run in the main job only.
ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -LE bindings
