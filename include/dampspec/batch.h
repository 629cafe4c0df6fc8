/* batch.h: the one parallel runner of independent runs (issue 15), shared by the DoE, the damper comparison,
 * the parameter study and the design search: n jobs, each writing only its own outputs, spread over
 * threads. Jobs are handed out in index order from a shared counter; nothing a job computes depends on
 * which thread runs it, so the results are bit-identical for any thread count.
 * Design engineer: call ds_batch_run with one job per candidate (or per candidate x load case) and have each
 * job write into its own slot of your arrays; the error you get back is that of the lowest failing job.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_BATCH_H
#define DAMPSPEC_BATCH_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_BATCH_MAX_THREADS 256

/* One job: compute job number `job` (0..n_jobs-1) and write its results where only it writes. Return DS_OK,
 * or a failure status with err filled (err is this job's own record, cleared before the call). Runs
 * concurrently with other jobs: touch no shared state but what is read-only for the whole batch. */
typedef ds_status (*ds_batch_fn)(void *user, size_t job, ds_error *err);

/* Called after each finished job with the count done so far, under the runner's lock (one call at a time,
 * done increasing by 1). Keep it short. */
typedef void (*ds_batch_progress_fn)(void *user, size_t done, size_t total);

/* Asked before each job is handed out, from any of the batch's threads (possibly at the same time, never
 * under the runner's lock): non-zero stops the batch, handing out no more jobs (those running finish). The
 * caller's way to cancel from another thread; it reads its own flag with its own synchronisation. */
typedef int (*ds_batch_cancel_fn)(void *user);

typedef struct ds_batch_options {
    unsigned threads;              /* 0: one per online core; else at most this many (capped at n_jobs and
                                      DS_BATCH_MAX_THREADS); the calling thread is one of them */
    int keep_going;                /* 0: after a failure hand out no more jobs (those already handed out
                                      finish); 1: run every job */
    ds_batch_progress_fn progress; /* may be NULL */
    void *progress_user;
    ds_batch_cancel_fn cancel;     /* may be NULL */
    void *cancel_user;
} ds_batch_options;

/* threads 0, keep_going 0, no progress, no cancel. */
DS_API void ds_batch_options_default(ds_batch_options *opt);

/* What a batch did. */
typedef struct ds_batch_report {
    unsigned threads_used; /* threads that ran jobs (the caller included; fewer if pthread_create failed) */
    size_t done;           /* jobs finished */
    size_t failed;         /* jobs that returned a failure */
    size_t first_failed;   /* lowest index of a failed job (n_jobs if none) */
} ds_batch_report;

/* Run jobs 0..n_jobs-1 of fn. Returns DS_OK when every job succeeded, else the status of the lowest-index
 * failing job with *err its record. Because jobs go out in index order, every job below a failing one was
 * handed out and finished, so the reported failure is the same for any thread count. rep may be NULL.
 * DS_EINVAL for a NULL fn with n_jobs > 0; DS_ENOMEM if the per-job records cannot be allocated.
 * DS_ECANCELLED when opt->cancel stopped the batch before every job was handed out (and no job failed).
 * n_jobs == 0 does nothing and returns DS_OK. */
DS_API ds_status ds_batch_run(size_t n_jobs, ds_batch_fn fn, void *user, const ds_batch_options *opt,
                              ds_batch_report *rep, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
