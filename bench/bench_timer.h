/* bench_timer.h: the wall clock and the median every benchmark reports (benchmarks only; tests never
 * read the clock).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_BENCH_TIMER_H
#define DAMPSPEC_BENCH_TIMER_H

#include <stdlib.h>
#include <time.h>

/* Monotonic time [s]. */
static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline int bench_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of v[0..n) (sorts v). */
static inline double bench_median(double v[], size_t n)
{
    qsort(v, n, sizeof v[0], bench_cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

#endif
