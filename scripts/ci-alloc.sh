#!/bin/sh
# ci-alloc.sh [BUILD]: allocation-failure injection (tests/alloc): registers the alloc tests in BUILD
# (default build-alloc; scripts/check passes its own build, so only the shim is compiled) and runs them
# (ctest label alloc). Every allocation of a small case of simulate, sweep, doe, match and run fails
# once, one process per N; see tests/alloc/run.sh for what each outcome must be. Prints the outcome
# table per case (tests/alloc/table.sh; crash, hang, wrong success must all be 0).
set -eu
cd "$(dirname "$0")/.."
b=${1:-build-alloc}
cmake -S . -B "$b" -DDS_ALLOC_TESTS=ON >/dev/null
cmake --build "$b" -j "$(nproc)" --target dampspec ds_failalloc >/dev/null
rc=0
ctest --test-dir "$b" -L alloc --output-on-failure -j "$(nproc)" || rc=$?
tests/alloc/table.sh "$b/Testing/Temporary/LastTest.log"
exit $rc
