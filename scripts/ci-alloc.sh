#!/bin/sh
# ci-alloc.sh: allocation-failure injection (tests/alloc): builds into build-alloc with the alloc tests
# registered and runs them (ctest label alloc). Every allocation of a small case of simulate, sweep, doe,
# match and run fails once, one process per N; see tests/alloc/run.sh for what each outcome must be.
# Prints the outcome table per case (tests/alloc/table.sh; crash, hang, wrong success must all be 0).
set -eu
cd "$(dirname "$0")/.."
cmake -S . -B build-alloc -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDS_ALLOC_TESTS=ON >/dev/null
cmake --build build-alloc -j "$(nproc)" --target dampspec ds_failalloc >/dev/null
rc=0
ctest --test-dir build-alloc -L alloc --output-on-failure -j "$(nproc)" || rc=$?
tests/alloc/table.sh build-alloc/Testing/Temporary/LastTest.log
exit $rc
