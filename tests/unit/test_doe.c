/* test_doe.c: the two-level full factorial: design matrix against the thesis's Fig. 3.10, effects of
 * synthetic responses with known coefficients (k = 1..6), effects against an independent direct
 * recomputation and against the thesis's Fig. 4.16 table, Pareto ranks, centre point, thread
 * independence, factor parsing and application, and the physics of the thesis's quarter car.
 * SPDX-License-Identifier: MIT */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/doe.h>
#include <dampspec/modes.h>
#include <dampspec/sim.h>

#include "ds_check.h"

/* Effects of a response built from exactly representable terms go through k passes of sums and
 * differences: each pass can round once per term, so 64 ulps of the largest term bounds k <= 6. */
#define EXACT_TOL (64.0 * DBL_EPSILON)
/* The thesis's Fig. 4.16 prints responses with 4-5 digits and effects with 4 significant digits:
 * our effects from its responses agree to the printed precision (half a unit in the 5th decimal). */
#define THESIS_PRINT_ATOL 5e-6

static ds_doe_factor make_factor(const char *name, const char *label, double low, double high)
{
    ds_doe_factor f;
    memset(&f, 0, sizeof f);
    snprintf(f.name, sizeof f.name, "%s", name);
    snprintf(f.label, sizeof f.label, "%s", label);
    f.target = DS_DOE_VEHICLE;
    f.low = low;
    f.high = high;
    return f;
}

/* ---------------------------------------------------------------- design matrix */

static void design_matrix_matches_thesis_fig_3_10(void **state)
{
    (void)state;
    /* Fig. 3.10: columns HS LS HS*LS KP HS*KP LS*KP HS*LS*KP, eight runs. */
    static const int table[8][7] = {
        {-1, -1, 1, -1, 1, 1, -1}, {1, -1, -1, -1, -1, 1, 1}, {-1, 1, -1, -1, 1, -1, 1},
        {1, 1, 1, -1, -1, -1, -1}, {-1, -1, 1, 1, -1, -1, 1}, {1, -1, -1, 1, 1, -1, -1},
        {-1, 1, -1, 1, -1, 1, -1}, {1, 1, 1, 1, 1, 1, 1},
    };
    static const char *const names[7] = {"HS", "LS", "HS*LS", "KP", "HS*KP", "LS*KP", "HS*LS*KP"};
    ds_doe_factor f[3] = {make_factor("hs", "HS", 500, 2000), make_factor("ls", "LS", 1500, 4000),
                          make_factor("knee", "KP", 0.05, 0.15)};
    assert_int_equal(ds_doe_n_runs(3), 8);
    assert_int_equal(ds_doe_n_columns(3), 7);
    for (size_t r = 0; r < 8; r++) {
        for (size_t c = 0; c < 7; c++) {
            assert_int_equal(ds_doe_sign(r, c), table[r][c]);
        }
        assert_int_equal(ds_doe_coded(r, 0), table[r][0]);
        assert_int_equal(ds_doe_coded(r, 1), table[r][1]);
        assert_int_equal(ds_doe_coded(r, 2), table[r][3]);
    }
    char buf[64];
    for (size_t c = 0; c < 7; c++) {
        size_t need = ds_doe_column_name(f, 3, c, buf, sizeof buf);
        assert_string_equal(buf, names[c]);
        assert_int_equal(need, strlen(names[c]));
    }
    /* Truncation follows the snprintf rule. */
    assert_int_equal(ds_doe_column_name(f, 3, 6, buf, 4), strlen("HS*LS*KP"));
    assert_string_equal(buf, "HS*");
}

static void every_column_is_the_product_of_its_factors(void **state)
{
    (void)state;
    for (size_t k = 1; k <= DS_DOE_MAX_FACTORS; k++) {
        size_t n = ds_doe_n_runs(k);
        for (size_t c = 0; c < ds_doe_n_columns(k); c++) {
            int sum = 0;
            for (size_t r = 0; r < n; r++) {
                int prod = 1;
                for (size_t i = 0; i < k; i++) {
                    if (((c + 1) >> i) & 1u) {
                        prod *= ds_doe_coded(r, i);
                    }
                }
                assert_int_equal(ds_doe_sign(r, c), prod);
                sum += prod;
            }
            assert_int_equal(sum, 0); /* balanced: as many +1 as -1 */
        }
    }
    assert_int_equal(ds_doe_n_runs(11), 0);
}

/* ---------------------------------------------------------------- synthetic responses */

/* y = b[0] + sum over non-empty factor sets S of b[S] prod_{i in S} x_i (coded). The effect of the
 * column of S is then exactly 2 b[S]. */
typedef struct synthetic {
    size_t k;
    double b[64];
} synthetic;

static int synthetic_response(void *user, size_t run, const double x[], const double coded[], size_t k, double y[],
                              size_t n_responses, ds_error *err)
{
    (void)run;
    (void)x;
    (void)err;
    const synthetic *s = user;
    double sum = s->b[0];
    for (size_t mask = 1; mask < ((size_t)1 << k); mask++) {
        double prod = s->b[mask];
        for (size_t i = 0; i < k; i++) {
            if ((mask >> i) & 1u) {
                prod *= coded[i];
            }
        }
        sum += prod;
    }
    y[0] = sum;
    if (n_responses > 1) {
        y[1] = -3.25 * sum + 0.5; /* a second response: effects scale by -3.25 */
    }
    return 0;
}

static void effects_of_known_coefficients_are_recovered_for_k_1_to_6(void **state)
{
    (void)state;
    for (size_t k = 1; k <= 6; k++) {
        synthetic s;
        s.k = k;
        for (size_t m = 0; m < 64; m++) {
            /* High-entropy coefficients with both signs, distinct magnitudes. */
            s.b[m] = (m == 0) ? 439.38 : 0.0137 * (double)((m * 37) % 61 + 1) * ((m % 3) ? 1.0 : -1.0);
        }
        ds_doe_factor f[6];
        const char *names[6] = {"ms", "mu", "ks", "kt", "ct", "ls"};
        for (size_t i = 0; i < k; i++) {
            f[i] = make_factor(names[i], names[i], 1.0 + (double)i, 2.5 + (double)i);
        }
        ds_doe_result *r = NULL;
        ds_error err;
        ds_error_clear(&err);
        assert_int_equal(ds_doe_run(f, k, 2, synthetic_response, &s, NULL, &r, &err), DS_OK);
        assert_non_null(r);
        assert_int_equal(r->n_runs, (size_t)1 << k);
        assert_int_equal(r->n_columns, ((size_t)1 << k) - 1);
        const double scale = 439.38 + 64.0;
        for (size_t c = 0; c < r->n_columns; c++) {
            ds_check_abs(r->effects[c].effect, 2.0 * s.b[c + 1], EXACT_TOL * scale, "k=%zu column %zu", k, c);
            ds_check_abs(r->effects[r->n_columns + c].effect, -3.25 * 2.0 * s.b[c + 1], 4.0 * EXACT_TOL * scale,
                         "k=%zu column %zu second response", k, c);
        }
        /* Settings are the physical levels in Yates order. */
        for (size_t run = 0; run < r->n_runs; run++) {
            for (size_t i = 0; i < k; i++) {
                double expect = ds_doe_coded(run, i) > 0 ? f[i].high : f[i].low;
                ds_check_rel(r->settings[run * k + i], expect, 0.0, "setting run %zu factor %zu", run, i);
            }
        }
        ds_doe_result_free(r);
    }
}

/* An independent effect routine: split the runs by the column's sign and subtract the two means. */
static double direct_effect(size_t k, const double y[], size_t column)
{
    double plus = 0.0, minus = 0.0;
    size_t np = 0, nm = 0;
    for (size_t r = 0; r < ((size_t)1 << k); r++) {
        int s = 1;
        for (size_t i = 0; i < k; i++) {
            if (((column + 1) >> i) & 1u) {
                s *= ((r >> i) & 1u) ? 1 : -1;
            }
        }
        if (s > 0) {
            plus += y[r];
            np++;
        } else {
            minus += y[r];
            nm++;
        }
    }
    return plus / (double)np - minus / (double)nm;
}

static void effects_equal_an_independent_split_mean_recomputation(void **state)
{
    (void)state;
    const size_t k = 7;
    const size_t n = (size_t)1 << k;
    double *y = malloc(n * sizeof *y);
    ds_doe_effect *e = malloc((n - 1) * sizeof *e);
    assert_non_null(y);
    assert_non_null(e);
    for (size_t r = 0; r < n; r++) {
        y[r] = 1.0 + sin(2.385 * (double)r + 0.58) * exp(0.01 * (double)r);
    }
    ds_error err;
    assert_int_equal(ds_doe_effects(k, y, n, e, n - 1, &err), DS_OK);
    for (size_t c = 0; c < n - 1; c++) {
        ds_check_abs(e[c].effect, direct_effect(k, y, c), 64.0 * DBL_EPSILON * 4.0, "column %zu", c);
        ds_check_abs(e[c].magnitude, fabs(e[c].effect), 0.0, "magnitude %zu", c);
    }
    free(y);
    free(e);
}

static void effects_of_thesis_fig_4_16_table_are_reproduced_with_pareto_ranks(void **state)
{
    (void)state;
    /* Fig. 4.16, RMS displacement column, runs in Fig. 3.10 order (HS fastest, then LS, then KP). */
    static const double y[8] = {1.1039, 1.0655, 1.0915, 1.0583, 1.089, 1.0699, 1.0565, 1.0558};
    static const double effect[7] = {-0.02285, -0.01655, 0.0059, -0.012, 0.01295, -0.00675, 0.0033};
    static const size_t rank[7] = {1, 2, 6, 4, 3, 5, 7};
    ds_doe_effect e[7];
    ds_error err;
    assert_int_equal(ds_doe_effects(3, y, 8, e, 7, &err), DS_OK);
    for (size_t c = 0; c < 7; c++) {
        ds_check_abs(e[c].effect, effect[c], THESIS_PRINT_ATOL, "column %zu", c);
        assert_int_equal(e[c].rank, rank[c]);
        ds_check_rel(e[c].normalised, e[c].magnitude / e[0].magnitude, 4.0 * DBL_EPSILON, "normalised %zu", c);
    }
    ds_check_rel(e[0].normalised, 1.0, 0.0, "largest is 1");
}

static void ties_keep_column_order_and_all_zero_effects_normalise_to_zero(void **state)
{
    (void)state;
    const double flat[4] = {2.5, 2.5, 2.5, 2.5};
    ds_doe_effect e[3];
    assert_int_equal(ds_doe_effects(2, flat, 4, e, 3, NULL), DS_OK);
    for (size_t c = 0; c < 3; c++) {
        ds_check_abs(e[c].effect, 0.0, 0.0, "effect %zu", c);
        ds_check_abs(e[c].normalised, 0.0, 0.0, "normalised %zu", c);
        assert_int_equal(e[c].rank, c + 1);
    }
    /* y = x1 + x2: two equal effects; the first column ranks first. */
    const double twin[4] = {-2.0, 0.0, 0.0, 2.0};
    assert_int_equal(ds_doe_effects(2, twin, 4, e, 3, NULL), DS_OK);
    assert_int_equal(e[0].rank, 1);
    assert_int_equal(e[1].rank, 2);
    assert_int_equal(e[2].rank, 3);
}

static void effects_reject_bad_sizes_naming_them(void **state)
{
    (void)state;
    double y[8] = {0};
    ds_doe_effect e[7];
    ds_error err;
    assert_int_equal(ds_doe_effects(0, y, 1, e, 0, &err), DS_EINVAL);
    assert_string_equal(err.param, "k");
    assert_int_equal(ds_doe_effects(11, y, 8, e, 7, &err), DS_EINVAL);
    assert_int_equal(ds_doe_effects(3, y, 7, e, 7, &err), DS_EBADLEN);
    assert_string_equal(err.param, "n_runs");
    assert_int_equal(ds_doe_effects(3, y, 8, e, 6, &err), DS_EBADLEN);
    assert_string_equal(err.param, "n_columns");
}

/* Response quadratic in factor 0: y = 2 + 3 x + 5 x^2 (coded x). At the centre y = 2, the factorial
 * mean is 2 + 5 = 7: curvature -5. */
static int quadratic_response(void *user, size_t run, const double x[], const double coded[], size_t k, double y[],
                              size_t n_responses, ds_error *err)
{
    (void)user;
    (void)run;
    (void)x;
    (void)k;
    (void)n_responses;
    (void)err;
    y[0] = 2.0 + 3.0 * coded[0] + 5.0 * coded[0] * coded[0] + 0.75 * coded[1];
    return 0;
}

static void centre_point_measures_curvature(void **state)
{
    (void)state;
    ds_doe_factor f[2] = {make_factor("ms", "MS", 400.0, 480.0), make_factor("ks", "KS", 20000.0, 25000.0)};
    ds_doe_options opt;
    ds_doe_options_default(&opt);
    opt.center = 1;
    ds_doe_result *r = NULL;
    assert_int_equal(ds_doe_run(f, 2, 1, quadratic_response, NULL, &opt, &r, NULL), DS_OK);
    assert_true(r->has_center);
    ds_check_rel(r->center_settings[0], 440.0, 0.0, "centre of ms");
    ds_check_rel(r->center_settings[1], 22500.0, 0.0, "centre of ks");
    ds_check_rel(r->center_values[0], 2.0, 0.0, "centre response");
    ds_check_abs(r->curvature[0], -5.0, 8.0 * DBL_EPSILON, "curvature");
    ds_check_abs(r->effects[0].effect, 6.0, 8.0 * DBL_EPSILON, "main effect of ms");
    ds_check_abs(r->effects[1].effect, 1.5, 8.0 * DBL_EPSILON, "main effect of ks");
    ds_doe_result_free(r);
    /* A response linear in the factors and their products has no curvature. */
    synthetic s = {2, {1.5, 0.25, -0.75, 0.125}};
    assert_int_equal(ds_doe_run(f, 2, 1, synthetic_response, &s, &opt, &r, NULL), DS_OK);
    ds_check_abs(r->curvature[0], 0.0, 8.0 * DBL_EPSILON, "no curvature");
    ds_doe_result_free(r);
}

/* A response whose floating-point value depends on the run's settings through many operations. */
static int busy_response(void *user, size_t run, const double x[], const double coded[], size_t k, double y[],
                         size_t n_responses, ds_error *err)
{
    (void)user;
    (void)run;
    (void)coded;
    (void)err;
    for (size_t j = 0; j < n_responses; j++) {
        double acc = 0.0;
        for (int it = 0; it < 2000; it++) {
            for (size_t i = 0; i < k; i++) {
                acc += sin(x[i] * (double)(it + 1) * 1e-3 + (double)j);
            }
        }
        y[j] = acc;
    }
    return 0;
}

static void results_are_bit_identical_for_one_and_four_threads(void **state)
{
    (void)state;
    ds_doe_factor f[5];
    const char *names[5] = {"ms", "mu", "ks", "kt", "ct"};
    for (size_t i = 0; i < 5; i++) {
        f[i] = make_factor(names[i], names[i], 1.0 + 0.37 * (double)i, 2.0 + 0.61 * (double)i);
    }
    ds_doe_options opt;
    ds_doe_options_default(&opt);
    opt.center = 1;
    ds_doe_result *r[2] = {NULL, NULL};
    const unsigned threads[2] = {1, 4};
    for (size_t t = 0; t < 2; t++) {
        opt.threads = threads[t];
        assert_int_equal(ds_doe_run(f, 5, 3, busy_response, NULL, &opt, &r[t], NULL), DS_OK);
    }
    assert_memory_equal(r[0]->values, r[1]->values, r[0]->n_runs * 3 * sizeof(double));
    assert_memory_equal(r[0]->effects, r[1]->effects, r[0]->n_columns * 3 * sizeof(ds_doe_effect));
    assert_memory_equal(r[0]->center_values, r[1]->center_values, 3 * sizeof(double));
    assert_memory_equal(r[0]->curvature, r[1]->curvature, 3 * sizeof(double));
    ds_doe_result_free(r[0]);
    ds_doe_result_free(r[1]);
}

typedef struct progress_log {
    size_t calls;
    size_t last_done;
    size_t total;
    int monotone;
} progress_log;

static void count_progress(void *user, size_t done, size_t total)
{
    progress_log *p = user;
    p->monotone &= done == p->last_done + 1;
    p->last_done = done;
    p->total = total;
    p->calls++;
}

static void progress_reports_every_run_in_order(void **state)
{
    (void)state;
    ds_doe_factor f[3] = {make_factor("ms", "MS", 1, 2), make_factor("mu", "MU", 1, 2), make_factor("ks", "KS", 1, 2)};
    progress_log log = {0, 0, 0, 1};
    ds_doe_options opt;
    ds_doe_options_default(&opt);
    opt.center = 1;
    opt.threads = 3;
    opt.progress = count_progress;
    opt.progress_user = &log;
    ds_doe_result *r = NULL;
    assert_int_equal(ds_doe_run(f, 3, 1, busy_response, NULL, &opt, &r, NULL), DS_OK);
    assert_int_equal(log.calls, 9);
    assert_int_equal(log.total, 9);
    assert_true(log.monotone);
    ds_doe_result_free(r);
}

static int failing_response(void *user, size_t run, const double x[], const double coded[], size_t k, double y[],
                            size_t n_responses, ds_error *err)
{
    if (user) {
        (*(size_t *)user)++; /* only used serially */
    }
    (void)x;
    (void)coded;
    (void)k;
    (void)n_responses;
    y[0] = 1.0;
    if (run == 5 || run == 2) {
        ds_error_set(err, DS_ENUMERIC, "run", (double)run, "run %zu blew up", run);
        return 1;
    }
    return 0;
}

static void a_failing_run_stops_the_design_and_the_lowest_is_reported(void **state)
{
    (void)state;
    ds_doe_factor f[3] = {make_factor("ms", "MS", 1, 2), make_factor("mu", "MU", 1, 2), make_factor("ks", "KS", 1, 2)};
    ds_doe_options opt;
    ds_doe_options_default(&opt);
    opt.threads = 4;
    ds_doe_result *r = (ds_doe_result *)&opt; /* must be reset to NULL */
    ds_error err;
    assert_int_equal(ds_doe_run(f, 3, 1, failing_response, NULL, &opt, &r, &err), DS_ENUMERIC);
    assert_null(r);
    assert_string_equal(err.msg, "run 2 blew up");
    /* Serially, nothing runs after the failure. */
    size_t calls = 0;
    opt.threads = 1;
    assert_int_equal(ds_doe_run(f, 3, 1, failing_response, &calls, &opt, &r, &err), DS_ENUMERIC);
    assert_int_equal(calls, 3);
}

/* ---------------------------------------------------------------- factors */

static void factor_text_parses_with_units_and_thesis_labels(void **state)
{
    (void)state;
    ds_doe_factor f;
    ds_error err;
    assert_int_equal(ds_doe_factor_parse("hs=500:2000", DS_MODEL_QUARTER2, &f, &err), DS_OK);
    assert_string_equal(f.name, "hs");
    assert_string_equal(f.label, "HS");
    assert_string_equal(f.unit, "N s/m");
    assert_int_equal(f.target, DS_DOE_HS);
    ds_check_rel(f.low, 500.0, 0.0, "low");
    ds_check_rel(f.high, 2000.0, 0.0, "high");
    assert_int_equal(ds_doe_factor_parse("knee=0.05:0.15", DS_MODEL_QUARTER2, &f, &err), DS_OK);
    assert_string_equal(f.label, "KP");
    assert_string_equal(f.unit, "m/s");
    assert_int_equal(ds_doe_factor_parse("knee_rebound=0.05:0.15", DS_MODEL_QUARTER2, &f, &err), DS_OK);
    assert_string_equal(f.label, "KP_REBOUND");
    assert_int_equal(ds_doe_factor_parse("ms=400:480", DS_MODEL_QUARTER2, &f, &err), DS_OK);
    assert_int_equal(f.target, DS_DOE_VEHICLE);
    assert_string_equal(f.label, "MS");
    assert_int_equal(ds_doe_factor_parse("ix=700:900", DS_MODEL_HALF_ROLL, &f, &err), DS_OK);
}

static void bad_factor_text_is_refused_naming_the_factor(void **state)
{
    (void)state;
    ds_doe_factor f;
    memset(&f, 0x5a, sizeof f);
    ds_doe_factor before = f;
    ds_error err;
    assert_int_equal(ds_doe_factor_parse("stiffness=1:2", DS_MODEL_QUARTER2, &f, &err), DS_EINVAL);
    assert_string_equal(err.param, "stiffness");
    assert_non_null(strstr(err.msg, "accepted"));
    assert_non_null(strstr(err.msg, "ls_rebound"));
    assert_int_equal(ds_doe_factor_parse("ix=700:900", DS_MODEL_QUARTER2, &f, &err), DS_EINVAL);
    assert_string_equal(err.param, "ix");
    assert_non_null(strstr(err.msg, "quarter2"));
    assert_int_equal(ds_doe_factor_parse("hs=2000:500", DS_MODEL_QUARTER2, &f, &err), DS_EINVAL);
    assert_string_equal(err.param, "hs");
    assert_non_null(strstr(err.msg, "below"));
    assert_int_equal(ds_doe_factor_parse("hs=700:700", DS_MODEL_QUARTER2, &f, &err), DS_EINVAL);
    assert_int_equal(ds_doe_factor_parse("ls=-10:700", DS_MODEL_QUARTER2, &f, &err), DS_EINVAL);
    assert_string_equal(err.param, "ls");
    ds_check_rel(err.value, -10.0, 0.0, "offending value");
    assert_int_equal(ds_doe_factor_parse("knee=0:0.1", DS_MODEL_QUARTER2, &f, &err), DS_EINVAL);
    assert_string_equal(err.param, "knee");
    assert_int_equal(ds_doe_factor_parse("ms=-5:480", DS_MODEL_QUARTER2, &f, &err), DS_EINVAL);
    assert_string_equal(err.param, "ms");
    assert_int_equal(ds_doe_factor_parse("hs", DS_MODEL_QUARTER2, &f, &err), DS_EPARSE);
    assert_int_equal(ds_doe_factor_parse("hs=500", DS_MODEL_QUARTER2, &f, &err), DS_EPARSE);
    assert_string_equal(err.param, "hs");
    assert_int_equal(ds_doe_factor_parse("hs=5x0:900", DS_MODEL_QUARTER2, &f, &err), DS_EPARSE);
    assert_int_equal(ds_doe_factor_parse("hs=nan:900", DS_MODEL_QUARTER2, &f, &err), DS_EPARSE);
    assert_memory_equal(&f, &before, sizeof f);
}

static void factor_sets_refuse_duplicates_conflicts_and_more_than_ten(void **state)
{
    (void)state;
    ds_doe_factor f[11];
    ds_error err;
    assert_int_equal(ds_doe_factor_parse("ls=1500:4000", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("ls=1000:2000", DS_MODEL_QUARTER2, &f[1], NULL), DS_OK);
    assert_int_equal(ds_doe_factors_check(f, 2, &err), DS_EINVAL);
    assert_string_equal(err.param, "ls");
    assert_non_null(strstr(err.msg, "twice"));
    assert_int_equal(ds_doe_factor_parse("ls_rebound=1000:2000", DS_MODEL_QUARTER2, &f[1], NULL), DS_OK);
    assert_int_equal(ds_doe_factors_check(f, 2, &err), DS_EINVAL);
    assert_string_equal(err.param, "ls_rebound");
    assert_int_equal(ds_doe_factor_parse("ratio=0.4:0.6", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("hs_compression=400:600", DS_MODEL_QUARTER2, &f[1], NULL), DS_OK);
    assert_int_equal(ds_doe_factors_check(f, 2, &err), DS_EINVAL);
    assert_int_equal(ds_doe_factors_check(f, 0, &err), DS_EINVAL);
    assert_string_equal(err.param, "factors");
    for (size_t i = 0; i < 11; i++) {
        f[i] = make_factor("x", "X", 1, 2);
        snprintf(f[i].name, sizeof f[i].name, "p%zu", i);
    }
    assert_int_equal(ds_doe_factors_check(f, 10, &err), DS_OK);
    assert_int_equal(ds_doe_factors_check(f, 11, &err), DS_EINVAL);
    assert_string_equal(err.param, "factors");
    ds_check_rel(err.value, 11.0, 0.0, "count named");
}

static void both_direction_factors_keep_the_base_ratio(void **state)
{
    (void)state;
    ds_vehicle base_v;
    ds_vehicle_default(&base_v, DS_MODEL_QUARTER2);
    ds_damper base;
    ds_damper_side reb = {3000.0, 1200.0, 0.1}, comp = {1500.0, 600.0, 0.08};
    assert_int_equal(ds_damper_knee(&base, &reb, &comp, NULL), DS_OK);
    ds_doe_factor f[3];
    assert_int_equal(ds_doe_factor_parse("ls=1500:4000", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("knee=0.05:0.15", DS_MODEL_QUARTER2, &f[1], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("ms=400:480", DS_MODEL_QUARTER2, &f[2], NULL), DS_OK);
    const double x[3] = {2200.0, 0.125, 455.5};
    ds_vehicle v;
    ds_damper d;
    assert_int_equal(ds_doe_apply(f, 3, x, &base_v, &base, &v, &d, NULL), DS_OK);
    assert_int_equal(d.kind, DS_DAMPER_KNEE);
    ds_check_rel(d.rebound.ls, 2200.0, 0.0, "rebound ls");
    ds_check_rel(d.compression.ls, 1100.0, 1e-15, "compression ls keeps ratio 0.5");
    ds_check_rel(d.rebound.hs, 1200.0, 0.0, "rebound hs untouched");
    ds_check_rel(d.rebound.knee, 0.125, 0.0, "rebound knee");
    ds_check_rel(d.compression.knee, 0.1, 1e-15, "compression knee keeps ratio 0.8");
    ds_check_rel(v.m_s, 455.5, 0.0, "sprung mass");
    ds_check_rel(v.k_s, base_v.k_s, 0.0, "spring untouched");
    /* ratio then per-direction: compression slopes from the rebound ones, then overridden. */
    ds_doe_factor g[2];
    assert_int_equal(ds_doe_factor_parse("ratio=0.3:0.7", DS_MODEL_QUARTER2, &g[0], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("hs_rebound=800:1600", DS_MODEL_QUARTER2, &g[1], NULL), DS_OK);
    const double y[2] = {0.4, 1000.0};
    assert_int_equal(ds_doe_apply(g, 2, y, &base_v, &base, &v, &d, NULL), DS_OK);
    ds_check_rel(d.compression.ls, 1200.0, 1e-15, "0.4 x 3000");
    ds_check_rel(d.compression.hs, 480.0, 1e-15, "0.4 x 1200 (ratio before per-direction)");
    ds_check_rel(d.rebound.hs, 1000.0, 0.0, "per-direction hs");
}

static void straight_bases_stay_straight_and_need_a_knee_for_hs(void **state)
{
    (void)state;
    ds_vehicle base_v;
    ds_vehicle_default(&base_v, DS_MODEL_QUARTER2);
    ds_damper lin, d;
    ds_vehicle v;
    assert_int_equal(ds_damper_linear(&lin, 2113.62, NULL), DS_OK);
    ds_doe_factor f[2];
    assert_int_equal(ds_doe_factor_parse("ls=1500:4000", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    double x[2] = {1700.0, 0.0};
    assert_int_equal(ds_doe_apply(f, 1, x, &base_v, &lin, &v, &d, NULL), DS_OK);
    assert_int_equal(d.kind, DS_DAMPER_LINEAR);
    ds_check_rel(ds_damper_force(&d, -0.2), -340.0, 1e-15, "linear 1700 N s/m");
    assert_int_equal(ds_doe_factor_parse("ls_compression=500:900", DS_MODEL_QUARTER2, &f[1], NULL), DS_OK);
    x[1] = 600.0;
    assert_int_equal(ds_doe_apply(f, 2, x, &base_v, &lin, &v, &d, NULL), DS_OK);
    assert_int_equal(d.kind, DS_DAMPER_ASYMMETRIC);
    ds_check_rel(ds_damper_force(&d, -0.2), -120.0, 1e-15, "compression 600 N s/m");
    ds_error err;
    assert_int_equal(ds_doe_factor_parse("hs=500:2000", DS_MODEL_QUARTER2, &f[1], NULL), DS_OK);
    assert_int_equal(ds_doe_apply(f, 2, x, &base_v, &lin, &v, &d, &err), DS_EINVAL);
    assert_string_equal(err.param, "hs");
    assert_non_null(strstr(err.msg, "knee"));
    /* With a knee factor a straight base becomes a knee curve. */
    assert_int_equal(ds_doe_factor_parse("knee=0.05:0.15", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    const double y[2] = {0.1, 800.0};
    assert_int_equal(ds_doe_apply(f, 2, y, &base_v, &lin, &v, &d, NULL), DS_OK);
    assert_int_equal(d.kind, DS_DAMPER_KNEE);
    ds_check_rel(ds_damper_force(&d, 0.3), 2113.62 * 0.1 + 800.0 * 0.2, 1e-14, "knee curve force");
    /* A table base takes no damper factor. */
    const double tv[3] = {-1.0, 0.0, 1.0}, tf[3] = {-900.0, 0.0, 1500.0};
    ds_damper table;
    assert_int_equal(ds_damper_table(&table, tv, tf, 3, NULL), DS_OK);
    assert_int_equal(ds_doe_apply(f, 1, y, &base_v, &table, &v, &d, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "table"));
}

static void sign_text_reads_the_effect_in_words(void **state)
{
    (void)state;
    ds_doe_factor f[2] = {make_factor("hs", "HS", 500, 2000), make_factor("knee", "KP", 0.05, 0.15)};
    synthetic s = {2, {1.0, -0.5, 0.0, 0.25}};
    ds_doe_result *r = NULL;
    assert_int_equal(ds_doe_run(f, 2, 1, synthetic_response, &s, NULL, &r, NULL), DS_OK);
    char buf[200];
    ds_doe_sign_text(r, 0, 0, buf, sizeof buf);
    assert_string_equal(buf, "raising HS lowers response 0");
    ds_doe_sign_text(r, 0, 1, buf, sizeof buf);
    assert_string_equal(buf, "KP has no effect on response 0");
    ds_doe_sign_text(r, 0, 2, buf, sizeof buf);
    assert_string_equal(buf, "the HS*KP interaction raises response 0");
    size_t order[3];
    assert_int_equal(ds_doe_pareto_order(r, 0, order, 3, NULL), DS_OK);
    assert_int_equal(order[0], 0);
    assert_int_equal(order[1], 2);
    assert_int_equal(order[2], 1);
    assert_int_equal(ds_doe_pareto_order(r, 0, order, 2, NULL), DS_EBADLEN);
    /* With a metric the response is named in words. */
    ds_metric m;
    memset(&m, 0, sizeof m);
    snprintf(m.channel, sizeof m.channel, "wheel_displacement");
    snprintf(m.key, sizeof m.key, "time_rms");
    m.has_band = 1;
    m.lo_hz = 8.0;
    m.hi_hz = 15.0;
    r->responses = malloc(sizeof m);
    assert_non_null(r->responses);
    r->responses[0] = m;
    ds_doe_sign_text(r, 0, 0, buf, sizeof buf);
    assert_string_equal(buf, "raising HS lowers wheel displacement time RMS in 8-15 Hz");
    ds_doe_result_free(r);
    ds_doe_result_free(NULL);
}

/* ---------------------------------------------------------------- physics on the thesis's quarter car */

/* The 2^3 knee-curve DoE of the thesis (Table 3.4 with stated N s/m levels) on a log sweep strong enough
 * to drive the damper past its knee: constant velocity amplitude 0.3 m/s against 0.05-0.15 m/s knees. */
static ds_doe_result *sweep_doe(unsigned threads, ds_metric m[2])
{
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    ds_damper base;
    ds_damper_side side = {2113.62, 1000.0, 0.1};
    assert_int_equal(ds_damper_knee(&base, &side, &side, NULL), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_sweep(&road, 0.5, 20.0, 60.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 65.0;
    assert_int_equal(ds_metric_parse("body_acceleration.time_rms@8:15", &model, &road, &m[0], NULL), DS_OK);
    assert_int_equal(ds_metric_parse("wheel_displacement.time_rms@8:15", &model, &road, &m[1], NULL), DS_OK);
    ds_doe_factor f[3];
    assert_int_equal(ds_doe_factor_parse("hs=500:2000", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("ls=1500:4000", DS_MODEL_QUARTER2, &f[1], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("knee=0.05:0.15", DS_MODEL_QUARTER2, &f[2], NULL), DS_OK);
    ds_doe_options o;
    ds_doe_options_default(&o);
    o.threads = threads;
    ds_doe_result *r = NULL;
    ds_error err;
    ds_error_clear(&err);
    ds_status st = ds_doe_simulate(f, 3, &v, &base, &road, &opt, m, 2, &o, &r, &err);
    if (st != DS_OK) {
        print_error("doe: %s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    return r;
}

static void raising_hs_raises_body_acceleration_and_lowers_wheel_displacement_in_8_15_hz(void **state)
{
    (void)state;
    ds_metric m[2];
    ds_doe_result *r = sweep_doe(0, m);
    /* Thesis Figs. 4.19-4.20: HS is the dominant factor in 8-15 Hz, with opposite signs for the masses. */
    const ds_doe_effect *body = r->effects;
    const ds_doe_effect *wheel = r->effects + r->n_columns;
    assert_true(body[0].effect > 0.0);
    assert_true(wheel[0].effect < 0.0);
    assert_int_equal(body[0].rank, 1);
    assert_int_equal(wheel[0].rank, 1);
    char buf[160];
    ds_doe_sign_text(r, 1, 0, buf, sizeof buf);
    assert_string_equal(buf, "raising HS lowers wheel displacement time RMS in 8-15 Hz");
    ds_doe_sign_text(r, 0, 0, buf, sizeof buf);
    assert_string_equal(buf, "raising HS raises body acceleration time RMS in 8-15 Hz");
    ds_doe_result_free(r);
}

static void simulated_effects_equal_a_recomputation_from_the_run_table(void **state)
{
    (void)state;
    ds_metric m[2];
    ds_doe_result *r = sweep_doe(2, m);
    double y[8];
    for (size_t j = 0; j < 2; j++) {
        double scale = 0.0;
        for (size_t run = 0; run < 8; run++) {
            y[run] = r->values[run * 2 + j];
            scale = fmax(scale, fabs(y[run]));
        }
        for (size_t c = 0; c < 7; c++) {
            ds_check_abs(r->effects[j * 7 + c].effect, direct_effect(3, y, c), EXACT_TOL * scale,
                         "response %zu column %zu", j, c);
        }
    }
    ds_doe_result_free(r);
}

static void simulated_doe_is_bit_identical_for_one_and_four_threads(void **state)
{
    (void)state;
    ds_metric m[2];
    ds_doe_result *a = sweep_doe(1, m);
    ds_doe_result *b = sweep_doe(4, m);
    assert_memory_equal(a->values, b->values, 8 * 2 * sizeof(double));
    assert_memory_equal(a->effects, b->effects, 7 * 2 * sizeof(ds_doe_effect));
    assert_memory_equal(a->settings, b->settings, 8 * 3 * sizeof(double));
    ds_doe_result_free(a);
    ds_doe_result_free(b);
}

static void raising_rebound_damping_lowers_the_body_step_overshoot(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    ds_damper base;
    ds_damper_side reb = {3000.0, 1200.0, 0.1}, comp = {1500.0, 600.0, 0.1};
    assert_int_equal(ds_damper_knee(&base, &reb, &comp, NULL), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_step(&road, 0.05, 0.0, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    ds_metric m[1];
    assert_int_equal(ds_metric_parse("body.overshoot_pct", &model, &road, &m[0], NULL), DS_OK);
    ds_doe_factor f[2];
    assert_int_equal(ds_doe_factor_parse("ls_rebound=1500:4000", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("ls_compression=800:2000", DS_MODEL_QUARTER2, &f[1], NULL), DS_OK);
    ds_doe_options o;
    ds_doe_options_default(&o);
    o.center = 1;
    ds_doe_result *r = NULL;
    assert_int_equal(ds_doe_simulate(f, 2, &v, &base, &road, &opt, m, 1, &o, &r, NULL), DS_OK);
    /* Thesis Fig. 4.6: more rebound damping, less overshoot; every run with the higher rebound level
     * overshoots less than its partner at the lower level. */
    assert_true(r->effects[0].effect < 0.0);
    assert_true(r->values[1] < r->values[0]);
    assert_true(r->values[3] < r->values[2]);
    assert_true(isfinite(r->curvature[0]));
    ds_doe_result_free(r);
}

static void simulated_doe_refuses_hs_on_a_base_without_knee_before_running(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_damper base;
    assert_int_equal(ds_damper_linear(&base, 2113.62, NULL), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_step(&road, 0.05, 0.0, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    ds_metric m;
    assert_int_equal(ds_metric_parse("body.peak", &model, &road, &m, NULL), DS_OK);
    ds_doe_factor f[1];
    assert_int_equal(ds_doe_factor_parse("hs=500:2000", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    ds_doe_result *r = NULL;
    ds_error err;
    assert_int_equal(ds_doe_simulate(f, 1, &v, &base, &road, &opt, &m, 1, NULL, &r, &err), DS_EINVAL);
    assert_null(r);
    assert_string_equal(err.param, "hs");
}

/* ---------------------------------------------------------------- undefined responses and rounding */

/* Response 0 is finite everywhere; response 1 is NaN in run 2 (index 1), like a settling time that
 * never came. */
static int nan_in_run_two(void *user, size_t run, const double x[], const double coded[], size_t k, double y[],
                          size_t n_responses, ds_error *err)
{
    (void)user;
    (void)x;
    (void)k;
    (void)n_responses;
    (void)err;
    y[0] = 4.39 + 1.5 * coded[0] - 0.25 * coded[1];
    y[1] = run == 1 ? NAN : 2.0;
    return 0;
}

static void a_response_undefined_in_any_run_has_undefined_effects_and_says_where(void **state)
{
    (void)state;
    const double y[4] = {1.0, NAN, 2.0, 3.0};
    ds_doe_effect e[3];
    assert_int_equal(ds_doe_effects(2, y, 4, e, 3, NULL), DS_OK);
    for (size_t c = 0; c < 3; c++) {
        assert_int_equal(e[c].state, DS_DOE_EFFECT_UNDEFINED);
        assert_true(isnan(e[c].effect) && isnan(e[c].normalised));
        assert_int_equal(e[c].rank, c + 1);
    }
    ds_doe_factor f[2] = {make_factor("hs", "HS", 500, 2000), make_factor("knee", "KP", 0.05, 0.15)};
    ds_doe_result *r = NULL;
    assert_int_equal(ds_doe_run(f, 2, 2, nan_in_run_two, NULL, NULL, &r, NULL), DS_OK);
    assert_int_equal(r->undefined_run[0], r->n_runs);
    assert_int_equal(r->undefined_run[1], 1);
    /* The defined response keeps its effects: 2 x its coefficients. */
    ds_check_rel(r->effects[0].effect, 3.0, EXACT_TOL, "HS effect on response 0");
    assert_int_equal(r->effects[0].state, DS_DOE_EFFECT_SIGNIFICANT);
    char buf[200];
    ds_doe_sign_text(r, 1, 0, buf, sizeof buf);
    assert_string_equal(buf, "undefined: response 1 is not defined in run 2 (not a finite number)");
    ds_doe_sign_text(r, 0, 0, buf, sizeof buf);
    assert_string_equal(buf, "raising HS raises response 0");
    ds_doe_result_free(r);
}

/* The acceptance review's DoE: with the low-speed slope at 0 the damper is force-free below its 0.1 m/s
 * knees, so the body keeps swinging at small amplitude (a zero-damping oscillator inside the knees) and
 * never stays in the 2 % band: run 1 has no settling time, and its effects must say so, not "no effect". */
static void a_body_that_never_settles_makes_the_settling_time_effect_undefined(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    ds_damper base;
    ds_damper_side reb = {3000.0, 1200.0, 0.1}, comp = {1500.0, 600.0, 0.1};
    assert_int_equal(ds_damper_knee(&base, &reb, &comp, NULL), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_step(&road, 0.05, 0.0, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    ds_metric m[64];
    size_t n = ds_metrics_default(&model, &road, m, 64);
    assert_int_equal(n, 8);
    ds_doe_factor f[1];
    assert_int_equal(ds_doe_factor_parse("ls=0:1000", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    ds_doe_result *r = NULL;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_doe_simulate(f, 1, &v, &base, &road, &opt, m, n, NULL, &r, &err), DS_OK);
    /* Independent of the metrics: run 1's body, simulated directly, is outside the 2 % band at the end. */
    ds_vehicle v1;
    ds_damper d1;
    const double x_low[1] = {0.0};
    assert_int_equal(ds_doe_apply(f, 1, x_low, &v, &base, &v1, &d1, NULL), DS_OK);
    ds_damper ds1[DS_MAX_MOUNTS] = {d1};
    ds_channels *ch = NULL;
    assert_int_equal(ds_simulate(&model, ds1, 1, &road, &opt, &ch, NULL), DS_OK);
    const double *xb = ds_channels_get(ch, "body_displacement");
    double worst = 0.0;
    for (size_t i = ch->n - 200; i < ch->n; i++) { /* the last 0.2 s */
        worst = fmax(worst, fabs(xb[i] - 0.05));
    }
    printf("    run 1: body still %.3g m from its final value in the last 0.2 s (band %.3g m)\n", worst, 0.02 * 0.05);
    assert_true(worst > 0.02 * 0.05);
    ds_channels_free(ch);
    size_t j = 0;
    while (j < n && strcmp(m[j].name, "body.settling_time") != 0) {
        j++;
    }
    assert_true(j < n);
    assert_true(isnan(r->values[0 * n + j]) && isfinite(r->values[1 * n + j]));
    assert_int_equal(r->undefined_run[j], 0);
    assert_int_equal(r->effects[j * r->n_columns].state, DS_DOE_EFFECT_UNDEFINED);
    char buf[200];
    ds_doe_sign_text(r, j, 0, buf, sizeof buf);
    assert_string_equal(buf, "undefined: body settling time is not defined in run 1 (did not settle)");
    /* The wheel, carried by the swinging body, does not settle either; every other response is
     * defined, and no reading holds a NaN. */
    for (size_t q = 0; q < n; q++) {
        ds_doe_sign_text(r, q, 0, buf, sizeof buf);
        assert_null(strstr(buf, "nan"));
        if (strstr(m[q].name, "settling_time") == NULL) {
            assert_int_equal(r->undefined_run[q], r->n_runs);
            assert_null(strstr(buf, "undefined"));
        } else {
            assert_int_equal(r->undefined_run[q], 0);
        }
    }
    ds_doe_result_free(r);
}

static void effects_within_rounding_are_no_effect_and_never_the_largest(void **state)
{
    (void)state;
    /* Runs equal to the last bit: the KP effect is one ulp of 0.43938 (5.6e-17), far inside the floor. */
    const double a = 0.43938, a1 = nextafter(0.43938, 1.0);
    const double flat[4] = {a, a, a1, a1};
    ds_doe_effect e[3];
    assert_int_equal(ds_doe_effects(2, flat, 4, e, 3, NULL), DS_OK);
    assert_true(e[1].effect != 0.0);
    for (size_t c = 0; c < 3; c++) {
        assert_int_equal(e[c].state, DS_DOE_EFFECT_BELOW_ROUNDING);
        ds_check_abs(e[c].normalised, 0.0, 0.0, "normalised %zu", c);
        assert_int_equal(e[c].rank, c + 1);
    }
    /* One real effect (HS: 1e-3) beside rounding noise: it alone is significant and the largest. */
    const double mixed[4] = {a, a + 1e-3, a1, a1 + 1e-3};
    assert_int_equal(ds_doe_effects(2, mixed, 4, e, 3, NULL), DS_OK);
    assert_int_equal(e[0].state, DS_DOE_EFFECT_SIGNIFICANT);
    ds_check_abs(e[0].normalised, 1.0, 0.0, "HS normalised");
    assert_int_equal(e[0].rank, 1);
    for (size_t c = 1; c < 3; c++) {
        assert_int_equal(e[c].state, DS_DOE_EFFECT_BELOW_ROUNDING);
        ds_check_abs(e[c].normalised, 0.0, 0.0, "normalised %zu", c);
        assert_int_equal(e[c].rank, c + 1);
    }
    /* The floor is relative, 1e-9 of the largest |y|: an effect 4e-9 of it is physics. */
    const double small[4] = {1.0, 1.0, 1.0 + 4e-9, 1.0 + 4e-9};
    assert_int_equal(ds_doe_effects(2, small, 4, e, 3, NULL), DS_OK);
    assert_int_equal(e[0].state, DS_DOE_EFFECT_BELOW_ROUNDING);
    assert_int_equal(e[1].state, DS_DOE_EFFECT_SIGNIFICANT);
    assert_int_equal(e[1].rank, 1);
}

/* The acceptance review's half-roll DoE: an anti-roll bar acts only on roll, and the symmetric car's
 * in-phase step does not roll it, so k_R has no effect on anything the load case moves. The default set
 * holds no roll response (roll is not moved), and every effect is below rounding: none is read as
 * "raising KR lowers ...". */
static void an_anti_roll_bar_has_no_effect_on_an_in_phase_step(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    ds_damper base;
    assert_int_equal(ds_damper_linear(&base, 2113.62, NULL), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_step(&road, 0.05, 0.0, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    ds_metric m[64];
    size_t n = ds_metrics_default(&model, &road, m, 64);
    ds_doe_factor f[1];
    assert_int_equal(ds_doe_factor_parse("kr=1000:10000", DS_MODEL_HALF_ROLL, &f[0], NULL), DS_OK);
    ds_doe_result *r = NULL;
    assert_int_equal(ds_doe_simulate(f, 1, &v, &base, &road, &opt, m, n, NULL, &r, NULL), DS_OK);
    char buf[200];
    for (size_t j = 0; j < n; j++) {
        assert_null(strstr(m[j].name, "roll"));
        const ds_doe_effect *e = &r->effects[j];
        assert_int_not_equal(e->state, DS_DOE_EFFECT_SIGNIFICANT);
        ds_check_abs(e->normalised, 0.0, 0.0, "%s normalised", m[j].name);
        ds_doe_sign_text(r, j, 0, buf, sizeof buf);
        assert_non_null(strstr(buf, "KR has no effect on"));
    }
    ds_doe_result_free(r);
}

/* ---------------------------------------------------------------- memory and sweep length */

static ds_status small_step_doe(double budget, unsigned threads, ds_doe_result **r, ds_error *err)
{
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    ds_damper base;
    assert_int_equal(ds_damper_linear(&base, 2113.62, NULL), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_step(&road, 0.05, 0.0, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 2.0;
    ds_metric m[1];
    assert_int_equal(ds_metric_parse("body.peak", &model, &road, &m[0], NULL), DS_OK);
    ds_doe_factor f[3];
    assert_int_equal(ds_doe_factor_parse("ls=1000:3000", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("ms=350:450", DS_MODEL_QUARTER2, &f[1], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("kt=150000:250000", DS_MODEL_QUARTER2, &f[2], NULL), DS_OK);
    ds_doe_options o;
    ds_doe_options_default(&o);
    o.threads = threads;
    o.memory_budget = budget;
    return ds_doe_simulate(f, 3, &v, &base, &road, &opt, m, 1, &o, r, err);
}

static void threads_are_lowered_so_concurrent_runs_fit_the_memory_budget(void **state)
{
    (void)state;
    /* One run: 2 s at 1 kHz is 2001 samples of the 15 quarter-car channels (sim.h) of 8 bytes. */
    const double run_bytes = 2001.0 * 15.0 * 8.0;
    ds_doe_result *serial = NULL, *r = NULL;
    assert_int_equal(small_step_doe(0.0, 1, &serial, NULL), DS_OK);
    ds_check_rel(serial->run_bytes, run_bytes, 0.0, "bytes of one run");
    assert_int_equal(serial->threads_used, 1);
    /* A budget for 2.5 runs lets 2 of the 4 threads asked for run. */
    assert_int_equal(small_step_doe(2.5 * run_bytes, 4, &r, NULL), DS_OK);
    assert_int_equal(r->threads_used, 2);
    assert_memory_equal(r->values, serial->values, r->n_runs * sizeof(double));
    ds_doe_result_free(r);
    /* The default budget (3.2 GB) takes all 4. */
    assert_int_equal(small_step_doe(0.0, 4, &r, NULL), DS_OK);
    assert_int_equal(r->threads_used, 4);
    ds_doe_result_free(r);
    /* Less than one run: refused before anything runs, naming the duration. */
    ds_error err;
    ds_error_clear(&err);
    r = NULL;
    assert_int_equal(small_step_doe(0.5 * run_bytes, 4, &r, &err), DS_ETOOBIG);
    assert_null(r);
    assert_string_equal(err.param, "duration");
    assert_non_null(strstr(err.msg, "2001 samples of 15 channels"));
    ds_doe_result_free(serial);
}

/* A sweep DoE with the duration left to the library records each run for its own ring-out: the lower
 * damping rings longer. Truth from the 2-DoF poles (modes.h): T + ceil(30 / min |Re p|). */
static void each_sweep_run_records_its_own_ring_out(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    ds_damper base;
    assert_int_equal(ds_damper_linear(&base, 2113.62, NULL), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_sweep(&road, 0.5, 15.0, 20.0, DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT, 0.01, NULL),
                     DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = DS_METRICS_DURATION_AUTO;
    opt.rate = 200.0;
    ds_metric m[1];
    assert_int_equal(ds_metric_parse("body_displacement.peak@0.5:3", &model, &road, &m[0], NULL), DS_OK);
    ds_doe_factor f[1];
    assert_int_equal(ds_doe_factor_parse("ls=500:2000", DS_MODEL_QUARTER2, &f[0], NULL), DS_OK);
    ds_doe_result *r = NULL;
    ds_error err;
    ds_error_clear(&err);
    ds_status st = ds_doe_simulate(f, 1, &v, &base, &road, &opt, m, 1, NULL, &r, &err);
    if (st != DS_OK) {
        print_error("doe: %s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    const double c[2] = {500.0, 2000.0};
    for (size_t run = 0; run < 2; run++) {
        const double c_mount[DS_MAX_MOUNTS] = {c[run]};
        ds_modes modes;
        assert_int_equal(ds_modes_compute_linear(&model, c_mount, &modes, NULL), DS_OK);
        double sigma = INFINITY;
        for (size_t q = 0; q < modes.n; q++) {
            sigma = fmin(sigma, fabs(modes.mode[q].re));
        }
        const double expect = 20.0 + ceil(30.0 / sigma);
        printf("    run %zu (c = %g N s/m): %g s recorded, expected %g\n", run + 1, c[run], r->durations[run], expect);
        ds_check_rel(r->durations[run], expect, 0.0, "run %zu duration", run + 1);
        ds_check_rel(r->ring_out[run], expect, 0.0, "run %zu ring-out", run + 1);
    }
    assert_true(r->durations[0] > r->durations[1]);
    ds_doe_result_free(r);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(design_matrix_matches_thesis_fig_3_10),
        cmocka_unit_test(every_column_is_the_product_of_its_factors),
        cmocka_unit_test(effects_of_known_coefficients_are_recovered_for_k_1_to_6),
        cmocka_unit_test(effects_equal_an_independent_split_mean_recomputation),
        cmocka_unit_test(effects_of_thesis_fig_4_16_table_are_reproduced_with_pareto_ranks),
        cmocka_unit_test(ties_keep_column_order_and_all_zero_effects_normalise_to_zero),
        cmocka_unit_test(effects_reject_bad_sizes_naming_them),
        cmocka_unit_test(centre_point_measures_curvature),
        cmocka_unit_test(results_are_bit_identical_for_one_and_four_threads),
        cmocka_unit_test(progress_reports_every_run_in_order),
        cmocka_unit_test(a_failing_run_stops_the_design_and_the_lowest_is_reported),
        cmocka_unit_test(factor_text_parses_with_units_and_thesis_labels),
        cmocka_unit_test(bad_factor_text_is_refused_naming_the_factor),
        cmocka_unit_test(factor_sets_refuse_duplicates_conflicts_and_more_than_ten),
        cmocka_unit_test(both_direction_factors_keep_the_base_ratio),
        cmocka_unit_test(straight_bases_stay_straight_and_need_a_knee_for_hs),
        cmocka_unit_test(sign_text_reads_the_effect_in_words),
        cmocka_unit_test(raising_hs_raises_body_acceleration_and_lowers_wheel_displacement_in_8_15_hz),
        cmocka_unit_test(simulated_effects_equal_a_recomputation_from_the_run_table),
        cmocka_unit_test(simulated_doe_is_bit_identical_for_one_and_four_threads),
        cmocka_unit_test(raising_rebound_damping_lowers_the_body_step_overshoot),
        cmocka_unit_test(simulated_doe_refuses_hs_on_a_base_without_knee_before_running),
        cmocka_unit_test(a_response_undefined_in_any_run_has_undefined_effects_and_says_where),
        cmocka_unit_test(a_body_that_never_settles_makes_the_settling_time_effect_undefined),
        cmocka_unit_test(effects_within_rounding_are_no_effect_and_never_the_largest),
        cmocka_unit_test(an_anti_roll_bar_has_no_effect_on_an_in_phase_step),
        cmocka_unit_test(threads_are_lowered_so_concurrent_runs_fit_the_memory_budget),
        cmocka_unit_test(each_sweep_run_records_its_own_ring_out),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
