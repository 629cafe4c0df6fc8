/* test_budget.c: the one memory budget (budget.h): the estimates against their definitions, the check's
 * boundary and message, and that the simulator and the spectral workspace refuse work beyond it at once
 * (DS_ETOOBIG, no allocation), also when the caller passes no error record.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <string.h>

#include <dampspec/dampspec.h>

#include "ds_check.h"

static void estimates_follow_their_definitions(void **state)
{
    (void)state;
    /* 2.5 s at 1000 Hz: samples 0..2500 (floor(duration rate) + 1, as ds_sim_run records). */
    ds_check_rel(ds_budget_samples(2.5, 1000.0), 2501.0, 0.0, "samples");
    ds_check_rel(ds_budget_run_bytes(2.5, 1000.0, 15), 2501.0 * 15.0 * 8.0, 0.0, "run bytes");
    /* The FFT workspace holds at least the padded input (>= n doubles) and two half spectra. */
    double n = 1234567.0;
    assert_true(ds_budget_spectral_bytes(n) >= n * 8.0 + 2.0 * (n / 2.0 + 1.0) * 16.0);
    assert_true(ds_budget_spectral_bytes(n) <= 1.2 * (n * 8.0 + 2.0 * (n / 2.0 + 1.0) * 16.0) + 1e3);
    ds_check_rel(ds_budget_bytes(0.0), DS_BUDGET_DEFAULT_BYTES, 0.0, "default budget");
    ds_check_rel(ds_budget_bytes(4.39e6), 4.39e6, 0.0, "given budget");
}

static void check_refuses_above_the_budget_only(void **state)
{
    (void)state;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_budget_check(4.39e6, 4.39e6, "duration", "the run", &err), DS_OK);
    assert_int_equal(ds_budget_check(4.39e6 + 1.0, 4.39e6, "duration", "the run", &err), DS_ETOOBIG);
    assert_string_equal(err.param, "duration");
    assert_non_null(strstr(err.msg, "the run needs"));
    assert_non_null(strstr(err.msg, "GB allowed"));
    assert_int_equal(ds_budget_check(NAN, 0.0, "duration", NULL, NULL), DS_ETOOBIG);
    assert_int_equal(ds_budget_check(INFINITY, 0.0, "duration", NULL, NULL), DS_ETOOBIG);
}

static void simulator_and_spectral_refuse_at_once(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model m;
    assert_int_equal(ds_model_build(&m, &v, NULL), DS_OK);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 2113.62, NULL), DS_OK);
    ds_road r;
    assert_int_equal(ds_road_step(&r, 0.05, 0.0, NULL), DS_OK);
    ds_sim_options o;
    ds_sim_options_default(&o);
    o.duration = 2.0;
    o.max_bytes = 1000.0; /* 2001 samples of every channel do not fit 1000 bytes */
    ds_channels *ch = NULL;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_simulate(&m, &d, 1, &r, &o, &ch, &err), DS_ETOOBIG);
    assert_null(ch);
    assert_string_equal(err.param, "duration");
    /* Without an error record the status still says why (it said DS_EINVAL before). */
    assert_int_equal(ds_simulate(&m, &d, 1, &r, &o, &ch, NULL), DS_ETOOBIG);
    o.max_bytes = 0.0;
    assert_int_equal(ds_simulate(&m, &d, 1, &r, &o, &ch, NULL), DS_OK);
    ds_channels_free(ch);

    /* 1e12 samples (a 1e7 s sweep at 1e5 Hz): refused before the padded length is searched for. */
    ds_spectral_options so;
    ds_spectral_options_default(&so);
    so.rate = 1e5;
    ds_error_clear(&err);
    assert_null(ds_spectral_alloc((size_t)1e12, &so, &err));
    assert_int_equal(err.code, DS_ETOOBIG);
    so.max_bytes = 1e3;
    assert_null(ds_spectral_alloc(4096, &so, &err));
    assert_int_equal(err.code, DS_ETOOBIG);
    so.max_bytes = 0.0;
    ds_spectral *sp = ds_spectral_alloc(4096, &so, &err);
    assert_non_null(sp);
    ds_spectral_free(sp);
}

/* The shared estimate of a command's runs: one run is its recorded channels (the simulator's own count)
 * plus, for a sweep, the spectral buffers; threads are lowered to floor(budget / run) and a run that alone
 * does not fit is refused naming the duration. */
static void runs_lower_threads_and_refuse_one_too_big(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    ds_damper d;
    ds_damper_linear(&d, 1500.0, NULL);
    ds_road road;
    ds_road_step(&road, 0.05, 0.0, NULL);
    ds_sim_options o;
    ds_sim_options_default(&o);
    o.duration = 2.0;
    o.rate = 1000.0;
    ds_sim *sim = ds_sim_alloc(&model, &d, 1, &road, &o, NULL);
    assert_non_null(sim);
    const size_t n_ch = ds_sim_channel_count(sim);
    ds_sim_free(sim);
    assert_int_equal(ds_sim_model_channels(DS_MODEL_QUARTER2), n_ch);
    const double one = 2001.0 * (double)n_ch * 8.0;
    ds_check_rel(ds_budget_model_run_bytes(DS_MODEL_QUARTER2, &o, 0), one, 0.0, "run bytes");
    ds_check_rel(ds_budget_model_run_bytes(DS_MODEL_QUARTER2, &o, 1), one + ds_budget_spectral_bytes(2001.0), 0.0,
                 "run and spectral bytes");
    unsigned fit = 0;
    o.max_bytes = 3.5 * one; /* three runs fit, four do not */
    assert_int_equal(ds_budget_runs(DS_MODEL_QUARTER2, &o, 0, 8, "test", &fit, NULL), DS_OK);
    assert_int_equal(fit, 3);
    assert_int_equal(ds_budget_runs(DS_MODEL_QUARTER2, &o, 0, 2, "test", &fit, NULL), DS_OK);
    assert_int_equal(fit, 2);
    o.max_bytes = one; /* exactly one */
    assert_int_equal(ds_budget_runs(DS_MODEL_QUARTER2, &o, 0, 8, "test", &fit, NULL), DS_OK);
    assert_int_equal(fit, 1);
    o.max_bytes = one * (1.0 - 1e-12);
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_budget_runs(DS_MODEL_QUARTER2, &o, 0, 8, "test", &fit, &err), DS_ETOOBIG);
    assert_string_equal(err.param, "duration");
    assert_non_null(strstr(err.msg, "test: duration 2 s at rate 1000 Hz"));
    assert_non_null(strstr(err.msg, "--max-memory"));
    o.duration = NAN; /* not yet checked: refused, not waved through */
    assert_int_equal(ds_budget_runs(DS_MODEL_QUARTER2, &o, 0, 1, "test", NULL, NULL), DS_ETOOBIG);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(estimates_follow_their_definitions),
        cmocka_unit_test(check_refuses_above_the_budget_only),
        cmocka_unit_test(simulator_and_spectral_refuse_at_once),
        cmocka_unit_test(runs_lower_threads_and_refuse_one_too_big),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
