/* test_compare.c: the damper comparison: values equal single runs, relative values and the best of each
 * row equal their definitions recomputed here, thread count does not change a bit, the thesis's
 * section 3.5 trend (more rebound damping, less body overshoot), several load cases equal to each case
 * run alone, and bad input named.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dampspec/compare.h>

#include "ds_check.h"

#define REL_PCT_RTOL 1e-12 /* the same quotient in another association order: a few ulps */

typedef struct setup {
    ds_vehicle vehicle;
    ds_model model;
    ds_road road;
    ds_sim_options opt;
    ds_compare_entry e[3];
    ds_metric m[DS_METRICS_MAX];
    size_t n_metrics;
} setup;

/* Thesis section 3.5: a linear, an asymmetric and an asymmetric knee-point damper on a step. */
static void make_setup(setup *s)
{
    ds_vehicle_default(&s->vehicle, DS_MODEL_QUARTER2);
    assert_int_equal(ds_model_build(&s->model, &s->vehicle, NULL), DS_OK);
    assert_int_equal(ds_road_step(&s->road, 0.05, 0.0, NULL), DS_OK);
    ds_sim_options_default(&s->opt);
    snprintf(s->e[0].name, sizeof s->e[0].name, "linear");
    assert_int_equal(ds_damper_linear(&s->e[0].damper, 2113.62, NULL), DS_OK);
    snprintf(s->e[1].name, sizeof s->e[1].name, "asym");
    assert_int_equal(ds_damper_asymmetric(&s->e[1].damper, 3000.0, 1500.0, NULL), DS_OK);
    snprintf(s->e[2].name, sizeof s->e[2].name, "asym_knee");
    ds_damper_side reb = {3000.0, 1200.0, 0.1}, comp = {1500.0, 600.0, 0.1};
    assert_int_equal(ds_damper_knee(&s->e[2].damper, &reb, &comp, NULL), DS_OK);
    s->n_metrics = ds_metrics_all(&s->model, &s->road, s->m, DS_METRICS_MAX);
    assert_true(s->n_metrics > 20);
}

static void values_relative_values_and_best_follow_their_definitions(void **state)
{
    (void)state;
    setup s;
    make_setup(&s);
    ds_compare_result *r = NULL;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_compare_run(&s.vehicle, s.e, 3, &s.road, &s.opt, s.m, s.n_metrics, 0, &r, &err), DS_OK);
    assert_int_equal(r->n_dampers, 3);
    assert_int_equal(r->n_metrics, s.n_metrics);
    assert_string_equal(r->dampers[2].name, "asym_knee");
    double single[3][DS_METRICS_MAX];
    for (size_t d = 0; d < 3; d++) {
        assert_int_equal(
            ds_metrics_evaluate(&s.model, &s.e[d].damper, 1, &s.road, &s.opt, s.m, s.n_metrics, single[d], NULL),
            DS_OK);
    }
    size_t marked = 0;
    for (size_t m = 0; m < s.n_metrics; m++) {
        const int lower = s.m[m].best == DS_BEST_LOWER;
        double lo = INFINITY;
        for (size_t d = 0; d < 3; d++) {
            const double v = r->values[m * 3 + d];
            /* Same run, same arithmetic: identical. */
            assert_memory_equal(&v, &single[d][m], sizeof v);
            const double base = single[0][m];
            if (isfinite(base) && base != 0.0 && isfinite(v)) {
                /* Smallest-|value| rows: change of the magnitude; the others: signed change of the value. */
                const double want = lower ? 100.0 * (fabs(v) / fabs(base) - 1.0) : 100.0 * (v - base) / fabs(base);
                ds_check_rel(r->relative_pct[m * 3 + d], want, REL_PCT_RTOL, "%s %zu", s.m[m].name, d);
            }
            lo = isfinite(v) ? fmin(lo, fabs(v)) : lo;
        }
        /* These three dampers differ: a tie is an exact one (the undershoot, 0 for all three). */
        size_t n_best = 0, first = DS_COMPARE_NO_BEST;
        for (size_t d = 0; d < 3; d++) {
            const int is = lower && isfinite(r->values[m * 3 + d]) && fabs(r->values[m * 3 + d]) == lo;
            n_best += (size_t)is;
            first = is && first == DS_COMPARE_NO_BEST ? d : first;
        }
        if (n_best == 3) {
            n_best = 0; /* all equal: no best */
        }
        for (size_t d = 0; d < 3; d++) {
            const int is = n_best > 0 && isfinite(r->values[m * 3 + d]) && fabs(r->values[m * 3 + d]) == lo;
            assert_int_equal(r->is_best[m * 3 + d], is);
        }
        assert_int_equal(r->best[m], n_best == 1 ? first : DS_COMPARE_NO_BEST);
        marked += n_best == 1;
        if (!lower) {
            assert_int_equal(r->best[m], DS_COMPARE_NO_BEST);
        }
    }
    assert_true(marked > 10);
    ds_compare_result_free(r);
    ds_compare_result_free(NULL);
}

static void more_rebound_damping_gives_less_body_overshoot(void **state)
{
    (void)state;
    setup s;
    make_setup(&s);
    ds_metric m;
    assert_int_equal(ds_metric_parse("body.overshoot_pct", &s.model, &s.road, &m, NULL), DS_OK);
    ds_compare_result *r = NULL;
    assert_int_equal(ds_compare_run(&s.vehicle, s.e, 2, &s.road, &s.opt, &m, 1, 1, &r, NULL), DS_OK);
    /* linear 2113.62 N s/m vs rebound 3000 / compression 1500 N s/m (thesis Fig. 4.6 trend). */
    assert_true(r->values[1] < r->values[0]);
    assert_int_equal(r->best[0], 1);
    assert_true(r->relative_pct[1] < 0.0);
    ds_check_abs(r->relative_pct[0], 0.0, 0.0, "baseline relative to itself");
    ds_compare_result_free(r);
}

/* The acceptance review's case: asym = rebound 2536 / compression 1691 N s/m. The knee damper's body
 * peak jerk is negative and half the linear one's in magnitude; its most negative damper force is much
 * smaller in magnitude; its most negative travel is larger. "Relative" and "best" follow the magnitude. */
static void signed_quantities_are_compared_by_their_magnitude(void **state)
{
    (void)state;
    setup s;
    make_setup(&s);
    assert_int_equal(ds_damper_asymmetric(&s.e[1].damper, 2536.0, 1691.0, NULL), DS_OK);
    static const char *const names[] = {"body.peak_jerk", "damper.force_min", "damper.travel_min"};
    ds_metric m[3];
    for (size_t k = 0; k < 3; k++) {
        assert_int_equal(ds_metric_parse(names[k], &s.model, &s.road, &m[k], NULL), DS_OK);
    }
    ds_compare_result *r = NULL;
    assert_int_equal(ds_compare_run(&s.vehicle, s.e, 3, &s.road, &s.opt, m, 3, 0, &r, NULL), DS_OK);
    /* body.peak_jerk: baseline positive, knee negative and smaller in magnitude (1033 vs -504). */
    assert_true(r->values[0] > 0.0 && r->values[2] < 0.0 && fabs(r->values[2]) < fabs(r->values[0]));
    assert_true(r->relative_pct[2] < 0.0 && r->relative_pct[2] > -100.0);
    assert_int_equal(r->best[0], 2);
    /* damper.force_min: both negative, the knee's magnitude smaller: a fall, not a rise. */
    assert_true(r->values[3] < 0.0 && r->values[5] < 0.0 && fabs(r->values[5]) < fabs(r->values[3]));
    assert_true(r->relative_pct[5] < 0.0);
    /* damper.travel_min: more negative travel is more travel: a rise. */
    assert_true(r->values[8] < r->values[6] && r->values[6] < 0.0);
    assert_true(r->relative_pct[8] > 0.0);
    assert_int_equal(r->best[2], 0);
    ds_compare_result_free(r);
}

/* Two dampers with the same curve give bit-identical runs: both are the best of a row, neither alone;
 * a row where every damper gives the same value has none. */
static void tied_dampers_are_all_marked_best_and_all_equal_rows_have_none(void **state)
{
    (void)state;
    setup s;
    make_setup(&s);
    snprintf(s.e[1].name, sizeof s.e[1].name, "same");
    s.e[1].damper = s.e[0].damper;
    snprintf(s.e[2].name, sizeof s.e[2].name, "soft");
    assert_int_equal(ds_damper_linear(&s.e[2].damper, 1000.0, NULL), DS_OK);
    ds_metric m[2];
    assert_int_equal(ds_metric_parse("body.overshoot_pct", &s.model, &s.road, &m[0], NULL), DS_OK);
    assert_int_equal(ds_metric_parse("body.undershoot_pct", &s.model, &s.road, &m[1], NULL), DS_OK);
    ds_compare_result *r = NULL;
    assert_int_equal(ds_compare_run(&s.vehicle, s.e, 3, &s.road, &s.opt, m, 2, 0, &r, NULL), DS_OK);
    /* Less damping, more overshoot: linear and same tie for best. */
    assert_true(r->values[2] > r->values[0]);
    assert_memory_equal(&r->values[0], &r->values[1], sizeof(double));
    assert_int_equal(r->is_best[0], 1);
    assert_int_equal(r->is_best[1], 1);
    assert_int_equal(r->is_best[2], 0);
    assert_int_equal(r->best[0], DS_COMPARE_NO_BEST);
    /* Undershoot (below the start, stepinfo.h): the body rises from rest on an upward step and never
       dips below 0, so every damper's is exactly 0: all equal, no best. */
    for (size_t d = 0; d < 3; d++) {
        ds_check_abs(r->values[3 + d], 0.0, 0.0, "undershoot of damper %zu", d);
        assert_int_equal(r->is_best[3 + d], 0);
    }
    assert_int_equal(r->best[1], DS_COMPARE_NO_BEST);
    ds_compare_result_free(r);
}

static void comparison_is_bit_identical_for_one_and_four_threads(void **state)
{
    (void)state;
    setup s;
    make_setup(&s);
    ds_compare_result *a = NULL, *b = NULL;
    assert_int_equal(ds_compare_run(&s.vehicle, s.e, 3, &s.road, &s.opt, s.m, s.n_metrics, 1, &a, NULL), DS_OK);
    assert_int_equal(ds_compare_run(&s.vehicle, s.e, 3, &s.road, &s.opt, s.m, s.n_metrics, 4, &b, NULL), DS_OK);
    assert_memory_equal(a->values, b->values, 3 * s.n_metrics * sizeof(double));
    assert_memory_equal(a->relative_pct, b->relative_pct, 3 * s.n_metrics * sizeof(double));
    assert_memory_equal(a->best, b->best, s.n_metrics * sizeof(size_t));
    assert_memory_equal(a->is_best, b->is_best, 3 * s.n_metrics);
    ds_compare_result_free(a);
    ds_compare_result_free(b);
}

static void sweep_comparison_with_spectral_rows_is_bit_identical_for_one_and_four_threads(void **state)
{
    (void)state;
    setup s;
    make_setup(&s);
    /* Spectral rows make every run plan FFTs concurrently (FFTW planning is serialised in spectral.c). */
    assert_int_equal(ds_road_sweep(&s.road, 0.5, 20.0, 20.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, NULL), DS_OK);
    s.opt.duration = 25.0;
    s.n_metrics = ds_metrics_all(&s.model, &s.road, s.m, DS_METRICS_MAX);
    assert_int_equal(s.n_metrics, 6 * 4 * 4); /* 6 channels x 4 keys x 4 bands */
    ds_compare_result *a = NULL, *b = NULL;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_compare_run(&s.vehicle, s.e, 3, &s.road, &s.opt, s.m, s.n_metrics, 1, &a, &err), DS_OK);
    assert_int_equal(ds_compare_run(&s.vehicle, s.e, 3, &s.road, &s.opt, s.m, s.n_metrics, 4, &b, &err), DS_OK);
    assert_memory_equal(a->values, b->values, 3 * s.n_metrics * sizeof(double));
    assert_memory_equal(a->best, b->best, s.n_metrics * sizeof(size_t));
    assert_memory_equal(a->is_best, b->is_best, 3 * s.n_metrics);
    for (size_t i = 0; i < 3 * s.n_metrics; i++) {
        assert_true(isfinite(a->values[i]));
    }
    ds_compare_result_free(a);
    ds_compare_result_free(b);
}

static void name_spec_text_splits_at_the_first_equals_sign(void **state)
{
    (void)state;
    ds_compare_entry e;
    const char *spec = NULL;
    assert_int_equal(ds_compare_split("asym_knee=rebound:3000,1200,0.1/compression:1500,600,0.1", &e, &spec, NULL),
                     DS_OK);
    assert_string_equal(e.name, "asym_knee");
    assert_string_equal(spec, "rebound:3000,1200,0.1/compression:1500,600,0.1");
    assert_int_equal(ds_compare_split("t=table:a=b.csv", &e, &spec, NULL), DS_OK);
    assert_string_equal(spec, "table:a=b.csv");
    ds_error err;
    assert_int_equal(ds_compare_split("2113.62", &e, &spec, &err), DS_EPARSE);
    assert_string_equal(err.param, "damper");
    assert_non_null(strstr(err.msg, "NAME=SPEC"));
    assert_int_equal(ds_compare_split("=2113.62", &e, &spec, &err), DS_EPARSE);
    assert_int_equal(ds_compare_split("so ft=2113.62", &e, &spec, &err), DS_EPARSE);
    assert_non_null(strstr(err.msg, "so ft"));
}

static void bad_comparisons_are_refused_naming_the_problem(void **state)
{
    (void)state;
    setup s;
    make_setup(&s);
    ds_compare_result *r = (ds_compare_result *)&s; /* must be reset to NULL */
    ds_error err;
    assert_int_equal(ds_compare_run(&s.vehicle, s.e, 1, &s.road, &s.opt, s.m, s.n_metrics, 0, &r, &err), DS_EINVAL);
    assert_null(r);
    assert_string_equal(err.param, "dampers");
    snprintf(s.e[2].name, sizeof s.e[2].name, "linear");
    assert_int_equal(ds_compare_run(&s.vehicle, s.e, 3, &s.road, &s.opt, s.m, s.n_metrics, 0, &r, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "'linear' is given twice"));
    assert_int_equal(ds_compare_run(&s.vehicle, s.e, 2, &s.road, &s.opt, s.m, 0, 0, &r, &err), DS_EINVAL);
    assert_string_equal(err.param, "metrics");
    /* A run failure names the damper. */
    s.opt.rate = -5.0;
    assert_int_equal(ds_compare_run(&s.vehicle, s.e, 2, &s.road, &s.opt, s.m, 1, 0, &r, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "damper linear"));
    assert_null(r);
}

/* Two load cases of different kinds, a step and a short constant-velocity log sweep, in lc[0..2) (the
 * rest of lc is room for tests that add more). */
typedef struct two_cases {
    setup s;
    ds_metric sweep_m[DS_METRICS_MAX];
    ds_compare_case lc[DS_COMPARE_MAX_CASES + 1];
} two_cases;

static void make_cases(two_cases *t)
{
    make_setup(&t->s);
    ds_road sweep;
    assert_int_equal(ds_road_sweep(&sweep, 0.7, 12.0, 8.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.25, NULL), DS_OK);
    ds_compare_case *lc = t->lc;
    memset(lc, 0, sizeof t->lc);
    snprintf(lc[0].name, sizeof lc[0].name, "kerb");
    lc[0].road = t->s.road;
    lc[0].sim = t->s.opt;
    lc[0].metrics = t->s.m;
    lc[0].n_metrics = t->s.n_metrics;
    snprintf(lc[1].name, sizeof lc[1].name, "wash-board");
    lc[1].road = sweep;
    lc[1].sim = t->s.opt;
    lc[1].sim.duration = 14.5; /* the 8 s sweep and its ring-out */
    lc[1].metrics = t->sweep_m;
    lc[1].n_metrics = ds_metrics_all(&t->s.model, &sweep, t->sweep_m, DS_METRICS_MAX);
    assert_true(lc[1].n_metrics > 20);
}

static void every_load_case_gives_the_values_of_its_comparison_alone(void **state)
{
    (void)state;
    static two_cases t;
    make_cases(&t);
    setup *const sp = &t.s;
    ds_compare_case *const lc = t.lc;
    ds_compare_result *all = NULL, *all3 = NULL, *alone[2] = {NULL, NULL};
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_compare_run_cases(&sp->vehicle, sp->e, 3, lc, 2, 1, &all, &err), DS_OK);
    assert_int_equal(ds_compare_run_cases(&sp->vehicle, sp->e, 3, lc, 2, 3, &all3, &err), DS_OK);
    for (size_t c = 0; c < 2; c++) {
        assert_int_equal(ds_compare_run(&sp->vehicle, sp->e, 3, &lc[c].road, &lc[c].sim, lc[c].metrics, lc[c].n_metrics,
                                        2, &alone[c], &err),
                         DS_OK);
    }
    assert_int_equal(all->n_cases, 2);
    assert_int_equal(all->n_metrics, lc[0].n_metrics + lc[1].n_metrics);
    assert_string_equal(all->cases[1].name, "wash-board");
    assert_string_equal(alone[0]->cases[0].name, "step"); /* the single case is named after its road */
    size_t row = 0;
    for (size_t c = 0; c < 2; c++) {
        const ds_compare_result *a = alone[c];
        assert_ptr_equal(all->cases[c].metrics, all->metrics + row);
        assert_int_equal(all->cases[c].n_metrics, a->n_metrics);
        for (size_t m = 0; m < a->n_metrics; m++, row++) {
            assert_int_equal(all->row_case[row], c);
            assert_string_equal(all->metrics[row].name, a->metrics[m].name);
            /* The same runs with the same arithmetic: bit for bit, relative values and best included. */
            assert_memory_equal(&all->values[row * 3], &a->values[m * 3], 3 * sizeof(double));
            assert_memory_equal(&all->relative_pct[row * 3], &a->relative_pct[m * 3], 3 * sizeof(double));
            assert_int_equal(all->best[row], a->best[m]);
        }
    }
    assert_int_equal(row, all->n_metrics);
    assert_memory_equal(all->values, all3->values, 3 * all->n_metrics * sizeof(double));
    /* The cases really differ: the step's body peak is not the sweep's anything. */
    assert_true(all->metrics[0].source == DS_METRIC_STEP && all->metrics[lc[0].n_metrics].source == DS_METRIC_SWEEP);
    ds_compare_result_free(all);
    ds_compare_result_free(all3);
    ds_compare_result_free(alone[0]);
    ds_compare_result_free(alone[1]);
}

static void bad_load_cases_are_refused_naming_the_case(void **state)
{
    (void)state;
    static two_cases t;
    make_cases(&t);
    setup *const sp = &t.s;
    ds_compare_case *const lc = t.lc;
    ds_compare_result *r = (ds_compare_result *)sp; /* must be reset to NULL */
    ds_error err;
    assert_int_equal(ds_compare_run_cases(&sp->vehicle, sp->e, 3, lc, 0, 0, &r, &err), DS_EINVAL);
    assert_null(r);
    assert_string_equal(err.param, "cases");
    for (size_t c = 2; c < DS_COMPARE_MAX_CASES + 1; c++) {
        lc[c] = lc[0];
        snprintf(lc[c].name, sizeof lc[c].name, "c%zu", c);
    }
    assert_int_equal(ds_compare_run_cases(&sp->vehicle, sp->e, 3, lc, DS_COMPARE_MAX_CASES + 1, 0, &r, &err),
                     DS_EINVAL);
    assert_non_null(strstr(err.msg, "17 load cases"));
    snprintf(lc[1].name, sizeof lc[1].name, "kerb");
    assert_int_equal(ds_compare_run_cases(&sp->vehicle, sp->e, 3, lc, 2, 0, &r, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "'kerb' is given twice"));
    snprintf(lc[1].name, sizeof lc[1].name, "wash.board"); /* '.' would make "case.metric" ambiguous */
    assert_int_equal(ds_compare_run_cases(&sp->vehicle, sp->e, 3, lc, 2, 0, &r, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "wash.board"));
    assert_false(ds_compare_case_name_ok(""));
    assert_true(ds_compare_case_name_ok("wash-board_2"));
    snprintf(lc[1].name, sizeof lc[1].name, "wash");
    lc[1].n_metrics = 0;
    assert_int_equal(ds_compare_run_cases(&sp->vehicle, sp->e, 3, lc, 2, 0, &r, &err), DS_EINVAL);
    assert_string_equal(err.param, "metrics");
    assert_non_null(strstr(err.msg, "load case wash"));
    /* A step metric on the sweep case fails in its run, which names case and damper. */
    lc[1].metrics = sp->m;
    lc[1].n_metrics = 1;
    assert_int_equal(ds_compare_run_cases(&sp->vehicle, sp->e, 3, lc, 2, 0, &r, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "load case wash: damper linear"));
    assert_null(r);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(values_relative_values_and_best_follow_their_definitions),
        cmocka_unit_test(more_rebound_damping_gives_less_body_overshoot),
        cmocka_unit_test(signed_quantities_are_compared_by_their_magnitude),
        cmocka_unit_test(tied_dampers_are_all_marked_best_and_all_equal_rows_have_none),
        cmocka_unit_test(comparison_is_bit_identical_for_one_and_four_threads),
        cmocka_unit_test(sweep_comparison_with_spectral_rows_is_bit_identical_for_one_and_four_threads),
        cmocka_unit_test(name_spec_text_splits_at_the_first_equals_sign),
        cmocka_unit_test(bad_comparisons_are_refused_naming_the_problem),
        cmocka_unit_test(every_load_case_gives_the_values_of_its_comparison_alone),
        cmocka_unit_test(bad_load_cases_are_refused_naming_the_case),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
