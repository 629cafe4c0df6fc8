#!/bin/sh
# table.sh: the allocation-failure outcome table from a ctest log of the alloc tests (tests/alloc/run.sh
# prints one summary line per test or shard): per command, the allocations of its clean run, the runs
# with one failed allocation, and the crash / hang / wrong-success / wrong-status / no-message /
# left-on-disk counts (all must be 0), then how the runs ended (failed cleanly, recovered identical).
# usage: tests/alloc/table.sh [BUILD/Testing/Temporary/LastTest.log]
log=${1:-build-alloc/Testing/Temporary/LastTest.log}
grep -h '^alloc [a-z_]*: [0-9]* allocations' "$log" | awk '
{
    name = $2; sub(/:$/, "", name); cmd = name; sub(/_.*/, "", cmd)
    line = $0; gsub(/[,;:()]/, " ", line); n = split(line, w, " ")
    for (i = 1; i <= n; i++) {
        if (w[i] == "allocations") alloc[name] = w[i - 1]
        if (w[i] == "failed" && w[i + 1] == "one") runs[name] += w[i - 1]
        if (w[i] == "crash") crash[name] += w[i + 1]
        if (w[i] == "hang") hang[name] += w[i + 1]
        if (w[i] == "wrong" && w[i + 1] == "success") wrong[name] += w[i + 2]
        if (w[i] == "wrong" && w[i + 1] == "status") status[name] += w[i + 2]
        if (w[i] == "message") nomsg[name] += w[i + 1]
        if (w[i] == "disk") left[name] += w[i + 1]
        if (w[i] == "cleanly") clean[name] += w[i + 1]
        if (w[i] == "identical") same[name] += w[i + 1]
    }
    if (!(name in seen)) { seen[name] = 1; order[++k] = name }
}
END {
    printf "%-14s %7s %6s %6s %5s %6s %7s %6s %5s %8s %9s\n", "case", "allocs", "runs", "crash", "hang",
           "wrong", "status", "nomsg", "left", "failed", "recovered"
    for (j = 1; j <= k; j++) {
        m = order[j]
        printf "%-14s %7d %6d %6d %5d %6d %7d %6d %5d %8d %9d\n", m, alloc[m], runs[m], crash[m], hang[m],
               wrong[m], status[m], nomsg[m], left[m], clean[m], same[m]
        T[1] += runs[m]; T[2] += crash[m]; T[3] += hang[m]; T[4] += wrong[m]; T[5] += status[m]
        T[6] += nomsg[m]; T[7] += left[m]; T[8] += clean[m]; T[9] += same[m]
    }
    printf "%-14s %7s %6d %6d %5d %6d %7d %6d %5d %8d %9d\n", "total", "", T[1], T[2], T[3], T[4], T[5], T[6],
           T[7], T[8], T[9]
}'
