/* test_batch.c: the shared batch runner. Each job's output depends only on its index, so any thread count
 * gives the same arrays; the failure reported is the lowest failing job whatever the schedule; keep_going
 * runs every job; progress counts up by one to n; a cancel stops handing out jobs (DS_ECANCELLED, the jobs
 * done are those finished before it); errors name their parameter.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/batch.h>

#include "ds_check.h"

#define N_JOBS 257

typedef struct jobs {
    double out[N_JOBS];
    int ran[N_JOBS];
    size_t fail_from; /* jobs >= this with odd index fail */
    size_t progress_calls, last_done;
    int progress_monotone;
} jobs;

/* A little real work per job, so threads overlap. */
static ds_status job(void *user, size_t i, ds_error *err)
{
    jobs *j = user;
    double x = 0.0;
    for (size_t k = 1; k <= 2000 + 37 * (i % 11); k++) {
        x += sin(0.4391 * (double)(i + 1) * (double)k) / (double)k;
    }
    j->out[i] = x;
    j->ran[i] = 1;
    if (i >= j->fail_from && i % 2 == 1) {
        return ds_error_set(err, DS_ENUMERIC, "job", (double)i, "job %zu fails on purpose", i);
    }
    return DS_OK;
}

static void progress(void *user, size_t done, size_t total)
{
    jobs *j = user;
    j->progress_monotone &= done == j->last_done + 1 && total == N_JOBS;
    j->last_done = done;
    j->progress_calls++;
}

static void results_do_not_depend_on_the_thread_count(void **state)
{
    (void)state;
    static jobs ref, got;
    memset(&ref, 0, sizeof ref);
    ref.fail_from = N_JOBS;
    ds_batch_options o;
    ds_batch_options_default(&o);
    o.threads = 1;
    ds_batch_report rep;
    assert_int_equal(ds_batch_run(N_JOBS, job, &ref, &o, &rep, NULL), DS_OK);
    assert_int_equal(rep.threads_used, 1);
    assert_int_equal(rep.done, N_JOBS);
    const unsigned threads[] = {2, 3, 8, 0};
    for (size_t t = 0; t < 4; t++) {
        memset(&got, 0, sizeof got);
        got.fail_from = N_JOBS;
        got.progress_monotone = 1;
        o.threads = threads[t];
        o.progress = progress;
        o.progress_user = &got;
        assert_int_equal(ds_batch_run(N_JOBS, job, &got, &o, &rep, NULL), DS_OK);
        assert_int_equal(rep.failed, 0);
        assert_int_equal(rep.first_failed, N_JOBS);
        assert_int_equal(got.progress_calls, N_JOBS);
        assert_true(got.progress_monotone);
        for (size_t i = 0; i < N_JOBS; i++) {
            ds_check_rel(got.out[i], ref.out[i], 0.0, "job %zu at %u threads", i, threads[t]);
        }
    }
}

static void the_lowest_failing_job_is_reported(void **state)
{
    (void)state;
    static jobs j;
    const unsigned threads[] = {1, 2, 5};
    for (size_t t = 0; t < 3; t++) {
        for (int keep = 0; keep < 2; keep++) {
            memset(&j, 0, sizeof j);
            j.fail_from = 100; /* 101, 103, ... fail */
            ds_batch_options o;
            ds_batch_options_default(&o);
            o.threads = threads[t];
            o.keep_going = keep;
            ds_batch_report rep;
            ds_error err;
            assert_int_equal(ds_batch_run(N_JOBS, job, &j, &o, &rep, &err), DS_ENUMERIC);
            assert_int_equal(rep.first_failed, 101);
            ds_check_rel(err.value, 101.0, 0.0, "failed job in the error record");
            /* Every job below the failure ran. */
            for (size_t i = 0; i <= 101; i++) {
                assert_true(j.ran[i]);
            }
            if (keep) {
                assert_int_equal(rep.done, N_JOBS);
                assert_int_equal(rep.failed, (N_JOBS - 101 + 1) / 2);
            } else {
                /* At most one job per thread is still handed out after the first failure. */
                assert_true(rep.done <= 102 + 2 * threads[t]);
            }
        }
    }
}

/* Cancelled once `after` jobs have finished (counted by the progress callback, read from every thread). */
typedef struct canceller {
    jobs j;
    atomic_size_t finished;
    size_t after;
} canceller;

static void count_finished(void *user, size_t done, size_t total)
{
    (void)total;
    atomic_store(&((canceller *)user)->finished, done);
}

static int cancel_after(void *user)
{
    canceller *c = user;
    return atomic_load(&c->finished) >= c->after;
}

static void a_cancel_stops_handing_out_jobs(void **state)
{
    (void)state;
    const unsigned threads[] = {1, 3};
    for (size_t t = 0; t < 2; t++) {
        static canceller c;
        memset(&c.j, 0, sizeof c.j);
        c.j.fail_from = N_JOBS;
        atomic_init(&c.finished, 0);
        c.after = 50;
        ds_batch_options o;
        ds_batch_options_default(&o);
        o.threads = threads[t];
        o.progress = count_finished;
        o.progress_user = &c;
        o.cancel = cancel_after;
        o.cancel_user = &c;
        ds_batch_report rep;
        ds_error err;
        assert_int_equal(ds_batch_run(N_JOBS, job, &c.j, &o, &rep, &err), DS_ECANCELLED);
        assert_string_equal(err.param, "jobs");
        size_t ran = 0;
        for (size_t i = 0; i < N_JOBS; i++) {
            ran += (size_t)c.j.ran[i];
        }
        /* Serial: exactly the 50 before the cancel; threaded: at most one more per other thread, which had
           asked before the 50th finished. */
        assert_int_equal(ran, rep.done);
        assert_true(rep.done >= 50 && rep.done <= 50 + threads[t] - 1);
        assert_int_equal(rep.failed, 0);
    }
    /* A cancel that comes after every job was handed out changes nothing. */
    static canceller late;
    memset(&late.j, 0, sizeof late.j);
    late.j.fail_from = N_JOBS;
    atomic_init(&late.finished, 0);
    late.after = N_JOBS;
    ds_batch_options o;
    ds_batch_options_default(&o);
    o.threads = 2;
    o.progress = count_finished;
    o.progress_user = &late;
    o.cancel = cancel_after;
    o.cancel_user = &late;
    assert_int_equal(ds_batch_run(N_JOBS, job, &late.j, &o, NULL, NULL), DS_OK);
}

static void bad_batches_name_their_parameter(void **state)
{
    (void)state;
    ds_error err;
    assert_int_equal(ds_batch_run(3, NULL, NULL, NULL, NULL, &err), DS_EINVAL);
    assert_string_equal(err.param, "fn");
    ds_batch_report rep;
    assert_int_equal(ds_batch_run(0, NULL, NULL, NULL, &rep, &err), DS_OK);
    assert_int_equal(rep.done, 0);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(results_do_not_depend_on_the_thread_count),
        cmocka_unit_test(the_lowest_failing_job_is_reported),
        cmocka_unit_test(a_cancel_stops_handing_out_jobs),
        cmocka_unit_test(bad_batches_name_their_parameter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
