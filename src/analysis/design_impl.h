/* design_impl.h: what the design's files share (not installed): the search context with each target's
 * scale, the deterministic parallel loop, and the normalised violation of a point.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_DESIGN_IMPL_H
#define DAMPSPEC_DESIGN_IMPL_H

#include <pthread.h>
#include <stdatomic.h>

#include <dampspec/design.h>

/* The run's watch (design.h: progress and cancel): evaluations done, the band's so far, the stop flag. */
typedef struct ds_design_watch {
    pthread_mutex_t lock; /* one progress call at a time */
    size_t done;          /* under lock */
    size_t band;          /* evaluations of the band phase so far (they raise the total); under lock */
    atomic_int stopped;   /* 1 once p->cancel said stop */
} ds_design_watch;

/* Scales that make targets and objectives dimensionless: |value| of each target (or, for a target of
 * 0, the magnitude of its metric at the base design), |objective| at the base. */
typedef struct ds_design_ctx {
    const ds_design_problem *p;
    double target_scale[DS_DESIGN_MAX_TARGETS];
    double objective_scale[2];
    unsigned threads;
    ds_design_watch *watch; /* NULL: nothing watched */
    int in_band;            /* the band phase: its evaluations raise the progress total */
} ds_design_ctx;

/* Before an exact evaluation: 1 when the run is cancelled (asks p->cancel; once it said stop every later
 * call says 1 without asking), else 0. */
int ds_design_watch_stop(const ds_design_ctx *c);
/* After an exact evaluation: count it and report progress. */
void ds_design_watch_done(const ds_design_ctx *c);

/* Run fn(user, i) for i in [0, n) on up to threads threads, on the shared batch runner (batch.h); each i
 * writes only its own slot, so results are the same for any thread count. fn returns 0, or non-zero to
 * record a failure (which does not stop the others). Returns the number of failures. */
size_t ds_design_parallel(size_t n, unsigned threads, int (*fn)(void *user, size_t i), void *user);

/* Fill margins, violation and feasible of pt from its values. */
void ds_design_judge(const ds_design_ctx *c, ds_design_point *pt);

/* Normalised violation of target i at achieved value a (0 when it holds; 1e3 when a is not finite). */
double ds_design_target_violation(const ds_design_ctx *c, size_t i, double a);

/* Relative objective loss of pt against the optimum opt (> 0 worse; Pareto: the larger of the two;
 * NaN without an objective, +inf when pt's objective is not finite). */
double ds_design_objective_loss(const ds_design_ctx *c, const ds_design_point *opt, const ds_design_point *pt);

/* The spec rows, the band and the robust nominal (r->best) around r->optimum (design_band.c); the
 * evaluations in r->band_evaluations. */
ds_status ds_design_band(const ds_design_ctx *c, ds_design_result *r, ds_error *err);
/* The shared memory budget of a problem (budget.h): DS_ETOOBIG when one run of a load case does not fit;
 * else DS_OK with *threads (may be NULL) the number of p->threads whose runs fit at once. */
ds_status ds_design_budget(const ds_design_problem *p, unsigned *threads, ds_error *err);

/* Worker threads for a request (0 = online cores), at most n, at least 1. */
unsigned ds_design_threads(unsigned requested, size_t n);

#endif
