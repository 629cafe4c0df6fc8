#!/bin/bash
# run.sh: allocation-failure injection for one dampspec command line (the "alloc" ctest label).
# Runs the command once cleanly (its stdout and the files it writes are the reference, and the shim
# counts its allocations), then once for every N = 1..count with the N-th allocation failing
# (tests/alloc/failalloc.c). Each run must end in one of two ways:
#   - a failure: exit 1 with a "dampspec: error: ... memory ..." line, nothing left in its folder;
#   - a success identical to the clean run (stdout and every file byte for byte): the failure was
#     recovered from, and no result changed.
# Anything else counts: crash (killed by a signal), hang (no end within the timeout), wrong success
# (exit 0, different output), wrong status (exit 2 as if the input were bad, or another code), no memory
# message, left on disk (files in the folder after a failure).
# DS_ALLOC_SHARD=I/K runs only the N with (N - 1) mod K = I (0 <= I < K), so a slow command (`run`, whose
# report starts the font stack) is split over K ctest tests that run side by side and together fail
# every N. DS_ALLOC_STRIDE=K runs only N = 1, 1 + K, ... and the last (a quick look by hand);
# DS_ALLOC_ALL=1 overrides the stride.
# usage: run.sh SHIM DAMPSPEC NAME -- ARGS...
set -u
shim=$1 exe=$2 name=$3
shift 4
timeout_s=${DS_ALLOC_TIMEOUT:-60}
work=$(mktemp -d -p "${TMPDIR:-/tmp}") # a fresh scratch folder for this case
trap 'rm -rf "$work"' EXIT

snapshot() { # folder -> sorted list of "hash path" for every file below it
    (cd "$1" && find . -type f -print0 | sort -z | xargs -0 -r sha256sum)
}

mkdir "$work/clean"
(cd "$work/clean" && DS_FAILALLOC_COUNT="$work/count" LD_PRELOAD="$shim" "$exe" "$@" >"$work/clean.out" 2>"$work/clean.err")
rc=$?
if [ $rc -ne 0 ]; then
    echo "alloc $name: the clean run failed (exit $rc):"
    cat "$work/clean.err"
    exit 1
fi
snapshot "$work/clean" >"$work/clean.files"
count=$(cat "$work/count")
crash=0 hang=0 wrong=0 status=0 nomsg=0 left=0 failed=0 same=0
stride=${DS_ALLOC_STRIDE:-1}
[ "${DS_ALLOC_ALL:-0}" = 1 ] && stride=1
shard=${DS_ALLOC_SHARD:-0/1}
shard_i=${shard%/*} shard_k=${shard#*/}
tried=0
for n in $( (seq 1 "$stride" "$count"; [ "$stride" -eq 1 ] || echo "$count") | sort -un | awk -v i="$shard_i" -v k="$shard_k" '($1 - 1) % k == i'); do
    tried=$((tried + 1))
    d="$work/n"
    rm -rf "$d"
    mkdir "$d"
    (cd "$d" && DS_FAILALLOC_AT=$n LD_PRELOAD="$shim" timeout -s KILL "$timeout_s" "$exe" "$@" >"$work/out" 2>"$work/err")
    rc=$?
    what=""
    if [ $rc -eq 137 ]; then
        # timeout -s KILL exits 137; a crash by SIGKILL is not expected otherwise
        hang=$((hang + 1)); what="hang"
    elif [ $rc -gt 128 ]; then
        crash=$((crash + 1)); what="crash (signal $((rc - 128)))"
    elif [ $rc -eq 0 ]; then
        if cmp -s "$work/out" "$work/clean.out" && [ "$(snapshot "$d")" = "$(cat "$work/clean.files")" ]; then
            same=$((same + 1))
        else
            wrong=$((wrong + 1)); what="wrong success"
        fi
    else
        failed=$((failed + 1))
        if [ $rc -ne 1 ]; then
            status=$((status + 1)); what="exit $rc"
        elif ! grep -qi "memory" "$work/err"; then
            nomsg=$((nomsg + 1)); what="no memory message"
        fi
        if [ -n "$(find "$d" -mindepth 1 -print -quit)" ]; then
            left=$((left + 1)); what="$what left on disk: $(cd "$d" && find . -mindepth 1 | head -3 | tr '\n' ' ')"
        fi
    fi
    if [ -n "$what" ]; then
        echo "alloc $name: N=$n: $what: $(head -c 200 "$work/err" | head -2 | tr '\n' ' ')"
    fi
done
bad=$((crash + hang + wrong + status + nomsg + left))
echo "alloc $name: $count allocations, $tried failed one at a time (shard $shard): crash $crash, hang $hang, wrong success $wrong, wrong status $status," \
     "no memory message $nomsg, left on disk $left; failed cleanly $failed, recovered identical $same"
[ $bad -eq 0 ]
