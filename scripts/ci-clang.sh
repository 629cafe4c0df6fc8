#!/bin/sh
# ci-clang.sh: builds every target with clang and -Wall -Wextra -Werror (plus the project's warning set,
# CMakeLists.txt DS_WARNINGS) into build-clang/: a second compiler's warnings, nothing is run.
set -eu
cd "$(dirname "$0")/.."
CC=clang cmake -S . -B build-clang -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDS_WERROR=ON \
    -DCMAKE_C_FLAGS="-Wall -Wextra -Werror" >/dev/null
cmake --build build-clang -j "$(nproc)"
echo "ci-clang: every target built with clang -Wall -Wextra -Werror"
