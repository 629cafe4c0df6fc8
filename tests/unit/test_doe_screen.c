/* test_doe_screen.c: Lenth's pseudo standard error against a computation by hand and the t quantiles of
 * Lenth's published table; factors the runs never exercised (synthetic responses, and a knee that a small
 * step never reaches on the thesis's quarter car).
 * SPDX-License-Identifier: MIT */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dampspec/doe.h>
#include <dampspec/metrics.h>
#include <dampspec/model.h>
#include <dampspec/sim.h>

#include "ds_check.h"

/* Seven effects by hand: |c| sorted 0.1 0.2 0.3 0.4 0.5 8 10, median 0.4, s0 = 0.6; below 2.5 s0 = 1.5 stay
 * 0.1 .. 0.5, median 0.3, PSE = 1.5 * 0.3 = 0.45. */
static void pse_of_seven_effects_equals_the_hand_computation(void **state)
{
    (void)state;
    const double c[7] = {10.0, -8.0, 0.5, 0.3, -0.2, 0.4, 0.1};
    ds_doe_lenth l;
    assert_int_equal(ds_doe_lenth_compute(c, 7, &l, NULL), DS_OK);
    ds_check_rel(l.pse, 0.45, 4 * DBL_EPSILON, "PSE by hand");
    ds_check_rel(l.df, 7.0 / 3.0, 4 * DBL_EPSILON, "df = m / 3");
    ds_check_rel(l.me, l.t_me * 0.45, 4 * DBL_EPSILON, "ME = t PSE");
    ds_check_rel(l.sme, l.t_sme * 0.45, 4 * DBL_EPSILON, "SME = t PSE");
    /* Even count: eight |c| 1 2 3 4 5 6 7 100 -> median 4.5, s0 6.75, keep < 16.875: 1..7, median 4, PSE 6. */
    const double d[8] = {-1, 2, -3, 4, 5, -6, 7, 100};
    assert_int_equal(ds_doe_lenth_compute(d, 8, &l, NULL), DS_OK);
    ds_check_rel(l.pse, 6.0, 4 * DBL_EPSILON, "PSE by hand, even count");
}

/* Lenth (1989), Table 1: the t quantiles of ME and SME for m = 7, 15, 31, 63 to the printed 3 digits. */
static void t_quantiles_match_lenths_table(void **state)
{
    (void)state;
    static const struct {
        size_t m;
        double me, sme;
    } table[] = {{7, 3.76, 9.01}, {15, 2.57, 5.22}, {31, 2.22, 4.22}, {63, 2.08, 3.91}};
    double c[63];
    for (size_t j = 0; j < 63; j++) {
        c[j] = 1.0 + (double)j;
    }
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        ds_doe_lenth l;
        assert_int_equal(ds_doe_lenth_compute(c, table[i].m, &l, NULL), DS_OK);
        ds_check_abs(l.t_me, table[i].me, 0.005 + 1e-12, "t for ME");
        ds_check_abs(l.t_sme, table[i].sme, 0.005 + 1e-12, "t for SME");
    }
}

static void zeros_and_bad_input(void **state)
{
    (void)state;
    ds_doe_lenth l = {0};
    const double z[7] = {0, 0, 0, 0, 3, 0, 0};
    assert_int_equal(ds_doe_lenth_compute(z, 7, &l, NULL), DS_OK);
    assert_true(l.pse == 0.0 && l.me == 0.0);
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_doe_lenth_compute(z, 2, &l, &err), DS_EINVAL);
    assert_string_equal(err.param, "m");
    const double bad[3] = {1, NAN, 2};
    assert_int_equal(ds_doe_lenth_compute(bad, 3, &l, &err), DS_EINVAL);
    assert_string_equal(err.param, "effects");
}

/* y depends on factors 0 and 1 only, or on factor 2 by a hair (1e-7 relative, far above rounding). */
static int response(void *user, size_t run, const double x[], const double coded[], size_t k, double y[], size_t n,
                    ds_error *err)
{
    (void)run;
    (void)x;
    (void)k;
    (void)n;
    (void)err;
    const double hair = *(const double *)user;
    y[0] = 10.0 + 2.0 * coded[0] - coded[1] + 0.5 * coded[0] * coded[1] + hair * 10.0 * coded[2];
    y[1] = 3.0 + coded[1];
    return 0;
}

static int inert_response(void *user, size_t run, const double x[], const double coded[], size_t k, double y[],
                          size_t n, ds_error *err)
{
    (void)user;
    (void)run;
    (void)x;
    (void)coded;
    (void)k;
    (void)n;
    (void)err;
    y[0] = 0.05;
    return 0;
}

static void a_factor_no_run_responds_to_is_unexercised(void **state)
{
    (void)state;
    ds_doe_factor f[3];
    assert_int_equal(ds_doe_factor_parse("ms=400:480", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("ks=20000:25000", DS_MODEL_QUARTER2, &f[1], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("kt=180000:220000", DS_MODEL_QUARTER2, &f[2], NULL), DS_OK);
    const double hairs[2] = {0.0, 1e-7};
    for (int h = 0; h < 2; h++) {
        ds_doe_result *r = NULL;
        assert_int_equal(ds_doe_run(f, 3, 2, response, (void *)&hairs[h], NULL, &r, NULL), DS_OK);
        assert_int_equal(ds_doe_factor_unexercised(r, 0), 0);
        assert_int_equal(ds_doe_factor_unexercised(r, 1), 0);
        assert_int_equal(ds_doe_factor_unexercised(r, 2), h == 0);
        assert_int_equal(ds_doe_factor_unexercised(r, 3), 0); /* no such factor */
        ds_doe_result_free(r);
    }
    /* A response no factor moves says nothing about any factor. */
    ds_doe_result *r = NULL;
    assert_int_equal(ds_doe_run(f, 3, 1, inert_response, NULL, NULL, &r, NULL), DS_OK);
    for (size_t i = 0; i < 3; i++) {
        assert_int_equal(ds_doe_factor_unexercised(r, i), 0);
    }
    ds_doe_result_free(r);
}

/* A 5 mm step moves the damper well below 0.5 m/s: knees at 1 and 2 m/s are never reached, so the knee and
 * the slope above it change nothing, while the low-speed slope does. */
static void a_knee_the_damper_never_reaches_is_unexercised(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    ds_damper base;
    ds_damper_side side = {2113.62, 1000.0, 1.5};
    assert_int_equal(ds_damper_knee(&base, &side, &side, NULL), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_step(&road, 0.005, 0.0, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 3.0;
    ds_metric m[2];
    assert_int_equal(ds_metric_parse("body.overshoot_pct", &model, &road, &m[0], NULL), DS_OK);
    assert_int_equal(ds_metric_parse("body.peak_acceleration", &model, &road, &m[1], NULL), DS_OK);
    ds_doe_factor f[3];
    assert_int_equal(ds_doe_factor_parse("hs=500:2000", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("ls=1500:4000", DS_MODEL_QUARTER2, &f[1], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("knee=1:2", DS_MODEL_QUARTER2, &f[2], NULL), DS_OK);
    ds_doe_result *r = NULL;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_doe_simulate(f, 3, &v, &base, &road, &opt, m, 2, NULL, &r, &err), DS_OK);
    assert_int_equal(ds_doe_factor_unexercised(r, 0), 1); /* hs */
    assert_int_equal(ds_doe_factor_unexercised(r, 1), 0); /* ls */
    assert_int_equal(ds_doe_factor_unexercised(r, 2), 1); /* knee */
    ds_doe_result_free(r);
    /* Knees at 0.01 / 0.02 m/s are crossed by the same step: every factor matters. */
    assert_int_equal(ds_doe_factor_parse("knee=0.01:0.02", DS_MODEL_QUARTER2, &f[2], NULL), DS_OK);
    assert_int_equal(ds_doe_simulate(f, 3, &v, &base, &road, &opt, m, 2, NULL, &r, &err), DS_OK);
    for (size_t i = 0; i < 3; i++) {
        assert_int_equal(ds_doe_factor_unexercised(r, i), 0);
    }
    ds_doe_result_free(r);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pse_of_seven_effects_equals_the_hand_computation),
        cmocka_unit_test(t_quantiles_match_lenths_table),
        cmocka_unit_test(zeros_and_bad_input),
        cmocka_unit_test(a_factor_no_run_responds_to_is_unexercised),
        cmocka_unit_test(a_knee_the_damper_never_reaches_is_unexercised),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
