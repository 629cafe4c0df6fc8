/* batch.c: the parallel runner of independent jobs (batch.h) on POSIX threads: a shared counter hands out
 * job indices in order, each job writes only its own outputs and its own error record, so the results and
 * the reported failure do not depend on the thread count.
 * SPDX-License-Identifier: MIT */
#include <dampspec/batch.h>

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>

typedef struct pool {
    size_t n_jobs;
    ds_batch_fn fn;
    void *user;
    const ds_batch_options *opt;
    ds_error *errs;    /* one per job */
    ds_status *status; /* one per job */
    pthread_mutex_t lock;
    size_t next;       /* next job to hand out */
    size_t done;
    int stop;          /* a job failed and keep_going is 0 */
    int cancelled;     /* opt->cancel said stop */
} pool;

static void *worker(void *arg)
{
    pool *p = arg;
    for (;;) {
        const int cancel = p->opt->cancel != NULL && p->opt->cancel(p->opt->cancel_user) != 0;
        pthread_mutex_lock(&p->lock);
        if (cancel) {
            p->cancelled = 1;
        }
        const size_t job = (p->next < p->n_jobs && !p->stop && !p->cancelled) ? p->next++ : p->n_jobs;
        pthread_mutex_unlock(&p->lock);
        if (job >= p->n_jobs) {
            return NULL;
        }
        ds_error_clear(&p->errs[job]);
        ds_status st = p->fn(p->user, job, &p->errs[job]);
        if (st != DS_OK && p->errs[job].code == DS_OK) {
            ds_error_set(&p->errs[job], st, "job", (double)job, "job %zu failed: %s", job, ds_status_str(st));
        }
        p->status[job] = st;
        pthread_mutex_lock(&p->lock);
        p->done++;
        if (st != DS_OK && !p->opt->keep_going) {
            p->stop = 1;
        }
        if (p->opt->progress != NULL) {
            p->opt->progress(p->opt->progress_user, p->done, p->n_jobs);
        }
        pthread_mutex_unlock(&p->lock);
    }
}

void ds_batch_options_default(ds_batch_options *opt)
{
    opt->threads = 0;
    opt->keep_going = 0;
    opt->progress = NULL;
    opt->progress_user = NULL;
    opt->cancel = NULL;
    opt->cancel_user = NULL;
}

ds_status ds_batch_run(size_t n_jobs, ds_batch_fn fn, void *user, const ds_batch_options *opt, ds_batch_report *rep,
                       ds_error *err)
{
    ds_batch_options o;
    ds_batch_options_default(&o);
    if (opt != NULL) {
        o = *opt;
    }
    if (rep != NULL) {
        rep->threads_used = 0;
        rep->done = 0;
        rep->failed = 0;
        rep->first_failed = n_jobs;
    }
    if (n_jobs == 0) {
        return DS_OK;
    }
    if (fn == NULL) {
        return ds_error_set(err, DS_EINVAL, "fn", NAN, "batch of %zu jobs without a job function", n_jobs);
    }
    pool p = {.n_jobs = n_jobs, .fn = fn, .user = user, .opt = &o};
    p.errs = calloc(n_jobs, sizeof *p.errs);
    p.status = calloc(n_jobs, sizeof *p.status);
    if (p.errs == NULL || p.status == NULL) {
        free(p.errs);
        free(p.status);
        return ds_error_set(err, DS_ENOMEM, "jobs", (double)n_jobs, "out of memory for a batch of %zu jobs", n_jobs);
    }
    unsigned nt = o.threads;
    if (nt == 0) {
        const long cores = sysconf(_SC_NPROCESSORS_ONLN);
        nt = cores > 0 ? (unsigned)cores : 1u;
    }
    if ((size_t)nt > n_jobs) {
        nt = (unsigned)n_jobs;
    }
    if (nt > DS_BATCH_MAX_THREADS) {
        nt = DS_BATCH_MAX_THREADS;
    }
    pthread_mutex_init(&p.lock, NULL);
    pthread_t tid[DS_BATCH_MAX_THREADS];
    unsigned started = 0;
    for (unsigned t = 0; t + 1 < nt; t++) {
        if (pthread_create(&tid[t], NULL, worker, &p) != 0) {
            break; /* fewer threads: those running (and this one) take the rest */
        }
        started++;
    }
    worker(&p); /* the calling thread works too, and does everything when serial */
    for (unsigned t = 0; t < started; t++) {
        pthread_join(tid[t], NULL);
    }
    pthread_mutex_destroy(&p.lock);
    ds_status st = DS_OK;
    size_t failed = 0, first = n_jobs;
    for (size_t j = 0; j < n_jobs; j++) {
        if (j < p.next && p.status[j] != DS_OK) {
            failed++;
            if (first == n_jobs) {
                first = j;
                st = p.status[j];
                if (err != NULL) {
                    *err = p.errs[j];
                }
            }
        }
    }
    if (st == DS_OK && p.next < n_jobs) {
        st = ds_error_set(err, DS_ECANCELLED, "jobs", (double)p.done, "cancelled after %zu of %zu jobs", p.done,
                          n_jobs);
    }
    if (rep != NULL) {
        rep->threads_used = started + 1;
        rep->done = p.done;
        rep->failed = failed;
        rep->first_failed = first;
    }
    free(p.errs);
    free(p.status);
    return st;
}
