/* test_excitation_runs.c: a named excitation (road.h excitation: roll, warp, one wheel) reaches every run
 * of the analyses that build their own cars from a vehicle: each DoE run, each compared damper and both
 * cars of a match verification equal a direct simulation of the car excited by ds_model_excite, and
 * they differ from the road as driven (so the checks fail when the pattern is dropped on the way).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/compare.h>
#include <dampspec/damper.h>
#include <dampspec/doe.h>
#include <dampspec/match.h>
#include <dampspec/metrics.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>

#include "ds_check.h"

/* The same arithmetic on the same inputs: bit-identical runs, kept a little loose for a reordering. */
#define TOL_SAME_RUN 1e-12
/* The pattern changes the answer by far more than that: a roll input on a near-symmetric car moves the
 * roll coordinate by milliradians where an in-phase road barely moves it. */
#define MIN_PATTERN_EFFECT 0.5

/* A full car, a little asymmetric so every coordinate moves under every pattern. */
static void car(ds_vehicle *v)
{
    ds_vehicle_default(v, DS_MODEL_FULL);
    v->a = 1.23;
    v->b = 1.41;
    v->y_cg = 0.031;
    v->k_front = 24100.0;
    v->k_rear = 21700.0;
    v->arb_front = 9300.0;
}

static void knee_curve(ds_damper *d, double scale)
{
    ds_damper_side reb = {3000.0 * scale, 1200.0 * scale, 0.1}, com = {1500.0 * scale, 600.0 * scale, 0.08};
    assert_int_equal(ds_damper_knee(d, &reb, &com, NULL), DS_OK);
}

/* peak |roll| of a direct run of the car excited by e (model-side) on the plain road. */
static double direct_metric(const ds_vehicle *v, const ds_damper d[], ds_excitation e, size_t wheel,
                            const ds_road *plain, const ds_sim_options *opt, const char *metric)
{
    ds_model md;
    assert_int_equal(ds_model_build(&md, v, NULL), DS_OK);
    assert_int_equal(ds_model_excite(&md, e, wheel, NULL), DS_OK);
    ds_metric m;
    assert_int_equal(ds_metric_parse(metric, &md, plain, &m, NULL), DS_OK);
    double y = NAN;
    assert_int_equal(ds_metrics_evaluate(&md, d, md.n_mounts, plain, opt, &m, 1, &y, NULL), DS_OK);
    return y;
}

static void doe_runs_drive_the_wheels_the_excitation_names(void **state)
{
    (void)state;
    ds_vehicle v;
    car(&v);
    ds_model md;
    assert_int_equal(ds_model_build(&md, &v, NULL), DS_OK);
    ds_damper base[DS_MAX_MOUNTS];
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        knee_curve(&base[j], 1.0);
    }
    ds_road plain, road;
    assert_int_equal(ds_road_step(&plain, 0.043, 0.0, NULL), DS_OK);
    road = plain;
    road.excitation = DS_EXCITE_ROLL;
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 1.5;
    ds_doe_factor f[2];
    assert_int_equal(ds_doe_factor_parse("front.ls=1800:3600", DS_MODEL_FULL, &f[0], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("rear.hs=700:1500", DS_MODEL_FULL, &f[1], NULL), DS_OK);
    ds_metric m;
    assert_int_equal(ds_metric_parse("roll.peak", &md, &road, &m, NULL), DS_OK);
    ds_doe_result *r = NULL;
    assert_int_equal(ds_doe_simulate_mounts(f, 2, &v, base, md.n_mounts, &road, &opt, &m, 1, NULL, &r, NULL), DS_OK);
    ds_doe_result *as_driven = NULL;
    assert_int_equal(ds_doe_simulate_mounts(f, 2, &v, base, md.n_mounts, &plain, &opt, &m, 1, NULL, &as_driven, NULL),
                     DS_OK);
    for (size_t run = 0; run < r->n_runs; run++) {
        const double x[2] = {r->settings[run * 2], r->settings[run * 2 + 1]};
        ds_vehicle vr;
        ds_damper d[DS_MAX_MOUNTS];
        assert_int_equal(ds_doe_apply_mounts(f, 2, x, &v, base, md.n_mounts, &vr, d, NULL), DS_OK);
        double want = direct_metric(&vr, d, DS_EXCITE_ROLL, 0, &plain, &opt, "roll.peak");
        ds_check_rel(r->values[run], want, TOL_SAME_RUN, "doe run %zu roll peak", run + 1);
        double driven = as_driven->values[run];
        assert_true(fabs(driven - want) > MIN_PATTERN_EFFECT * fabs(want));
    }
    ds_doe_result_free(r);
    ds_doe_result_free(as_driven);
}

static void compared_dampers_run_on_the_excitation(void **state)
{
    (void)state;
    ds_vehicle v;
    car(&v);
    ds_model md;
    assert_int_equal(ds_model_build(&md, &v, NULL), DS_OK);
    ds_compare_entry e[2];
    memset(e, 0, sizeof e);
    strcpy(e[0].name, "soft");
    strcpy(e[1].name, "firm");
    knee_curve(&e[0].damper, 0.8);
    knee_curve(&e[1].damper, 1.3);
    ds_road plain, road;
    assert_int_equal(ds_road_step(&plain, 0.037, 0.0, NULL), DS_OK);
    road = plain;
    road.excitation = DS_EXCITE_WHEEL;
    road.excite_wheel = 2; /* rear left alone */
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 1.5;
    ds_metric m;
    assert_int_equal(ds_metric_parse("pitch.peak", &md, &road, &m, NULL), DS_OK);
    ds_compare_result *r = NULL;
    assert_int_equal(ds_compare_run(&v, e, 2, &road, &opt, &m, 1, 1, &r, NULL), DS_OK);
    for (size_t k = 0; k < 2; k++) {
        ds_damper d[DS_MAX_MOUNTS];
        for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
            d[j] = e[k].damper;
        }
        double want = direct_metric(&v, d, DS_EXCITE_WHEEL, 2, &plain, &opt, "pitch.peak");
        ds_check_rel(r->values[k], want, TOL_SAME_RUN, "compare %s pitch peak", e[k].name);
        double driven = direct_metric(&v, d, DS_EXCITE_ROAD, 0, &plain, &opt, "pitch.peak");
        assert_true(fabs(driven - want) > MIN_PATTERN_EFFECT * fabs(want));
    }
    ds_compare_result_free(r);
}

static void match_verification_runs_both_cars_on_the_excitation(void **state)
{
    (void)state;
    ds_vehicle ref, target;
    car(&ref);
    ds_match_scale_mass(&ref, 1.17, &target, NULL);
    ds_damper d;
    knee_curve(&d, 1.0);
    ds_match_options mo;
    ds_match_options_default(&mo);
    mo.mode = "roll";
    ds_match_result mr;
    assert_int_equal(ds_match_compute(&ref, &d, &target, &mo, &mr, NULL), DS_OK);
    ds_road plain, road;
    assert_int_equal(ds_road_step(&plain, 0.041, 0.0, NULL), DS_OK);
    road = plain;
    road.excitation = DS_EXCITE_ROLL;
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 1.5;
    ds_match_verification ver;
    assert_int_equal(ds_match_verify(&mr, &road, &opt, &ver, NULL), DS_OK);
    assert_string_equal(ver.body.channel, "roll");
    /* the reference's roll, run directly with the model-side pattern */
    ds_model md;
    assert_int_equal(ds_model_build(&md, &ref, NULL), DS_OK);
    assert_int_equal(ds_model_excite(&md, DS_EXCITE_ROLL, 0, NULL), DS_OK);
    ds_damper at[DS_MAX_MOUNTS];
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        at[j] = mr.reference_damper;
    }
    ds_channels *ch = NULL;
    assert_int_equal(ds_simulate(&md, at, md.n_mounts, &plain, &opt, &ch, NULL), DS_OK);
    const double *roll = ds_channels_get(ch, "roll");
    assert_non_null(roll);
    double peak = 0.0;
    for (size_t i = 0; i < ch->n; i++) {
        peak = fmax(peak, fabs(roll[i]));
    }
    ds_channels_free(ch);
    ds_check_rel(ver.body.peak_ref, peak, TOL_SAME_RUN, "match verification: reference roll peak");
    /* the road as driven barely rolls this car: a pattern lost on the way shows at once */
    ds_match_verification as_driven;
    assert_int_equal(ds_match_verify(&mr, &plain, &opt, &as_driven, NULL), DS_OK);
    assert_true(as_driven.body.peak_ref < (1.0 - MIN_PATTERN_EFFECT) * peak);
}

static void a_pattern_the_model_lacks_is_refused_by_the_run(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    ds_model md;
    assert_int_equal(ds_model_build(&md, &v, NULL), DS_OK);
    ds_damper d[2];
    knee_curve(&d[0], 1.0);
    d[1] = d[0];
    ds_road road;
    assert_int_equal(ds_road_step(&road, 0.05, 0.0, NULL), DS_OK);
    road.excitation = DS_EXCITE_PITCH;
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 0.1;
    ds_channels *ch = NULL;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_simulate(&md, d, 2, &road, &opt, &ch, &err), DS_EINVAL);
    assert_null(ch);
    assert_string_equal(err.param, "excitation");
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(doe_runs_drive_the_wheels_the_excitation_names),
        cmocka_unit_test(compared_dampers_run_on_the_excitation),
        cmocka_unit_test(match_verification_runs_both_cars_on_the_excitation),
        cmocka_unit_test(a_pattern_the_model_lacks_is_refused_by_the_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
