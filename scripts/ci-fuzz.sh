#!/bin/sh
# ci-fuzz.sh: builds the libFuzzer harnesses of tests/fuzz with clang (build-fuzz/, ASan + UBSan) and
# runs each for DS_FUZZ_SECONDS (default 10) from its seed corpus in tests/fuzz/corpus/NAME. New inputs
# go to a scratch folder, never into the repository. Exits non-zero on any crash, leak, sanitizer
# report or timeout, leaving the reproducer in build-fuzz/artifacts/. The seed is fixed (DS_FUZZ_SEED,
# default 1) so CI explores the same inputs every run; bench/fuzz-campaign runs longer with fresh seeds.
# Prints one line per harness: executions and crashes.
set -eu
cd "$(dirname "$0")/.."
seconds=${DS_FUZZ_SECONDS:-10}
CC=clang cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDS_FUZZ=ON -DDS_WERROR=OFF >/dev/null
targets=$(cd tests/fuzz && ls fuzz_*.c | sed 's/\.c$//')
# shellcheck disable=SC2086
cmake --build build-fuzz -j "$(nproc)" --target $targets >/dev/null
mkdir -p build-fuzz/artifacts
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
fail=0
for t in $targets; do
    name=${t#fuzz_}
    scratch=$(mktemp -d)
    log=build-fuzz/artifacts/$t.log
    if build-fuzz/tests/fuzz/$t -max_total_time="$seconds" -seed="${DS_FUZZ_SEED:-1}" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
        -close_fd_mask=3 -print_final_stats=1 -artifact_prefix=build-fuzz/artifacts/$t- \
        "$scratch" "tests/fuzz/corpus/$name" >"$log" 2>&1; then
        crashes=0
    else
        crashes=1
        fail=1
    fi
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    echo "fuzz $name: ${execs:-?} executions in ${seconds} s, $crashes crashes"
    [ "$crashes" -eq 0 ] || tail -40 "$log"
    rm -rf "$scratch"
done
exit $fail
