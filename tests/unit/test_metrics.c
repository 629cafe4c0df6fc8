/* test_metrics.c: the response catalogue: every catalogue channel exists in a real run of every model,
 * names parse and bad names are refused naming them, and each value equals an independent computation
 * from the recorded channels (band samples from the closed-form log-sweep time law, the analytic
 * frequency response for the spectral values of a linear car, direct maxima and RMS).
 * SPDX-License-Identifier: MIT */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/metrics.h>
#include <dampspec/spectral.h>
#include <dampspec/stepinfo.h>

#include "ds_check.h"

/* A sum of n squares in a different order than the library's: rounding of n terms. */
#define SUM_TOL(n) (4.0 * (double)(n) * DBL_EPSILON)
/* The swept-sine estimate of a rung-out linear car is exact up to aliasing and rounding (DESIGN 4;
 * measured 1.7e-7 on the 1-3 Hz body RMS), far inside DESIGN 6's 0.2 %: 1e-5 leaves room for the
 * residue of the 10 s ring-out, and a band RMS or peak inherits the bound of its bins. */
#define SWEEP_ESTIMATE_RTOL 1e-5
/* A resonance sampled on bins 1/118 Hz apart, with a half-power width 2 zeta f_n ~ 0.1 Hz: the peak bin
 * lies within half a bin of the maximum, |H| there short by ~ (0.5 df / (zeta f_n))^2 / 2 ~ 0.3 %. */
#define PEAK_BIN_RTOL 3e-3

typedef struct run {
    ds_model model;
    ds_damper dampers[DS_MAX_MOUNTS];
    ds_road road;
    ds_sim_options opt;
    ds_channels *ch;
} run;

static void make_model(run *r, ds_model_kind kind)
{
    ds_vehicle v;
    ds_vehicle_default(&v, kind);
    assert_int_equal(ds_model_build(&r->model, &v, NULL), DS_OK);
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        assert_int_equal(ds_damper_linear(&r->dampers[j], 2113.62, NULL), DS_OK);
    }
    ds_sim_options_default(&r->opt);
    r->ch = NULL;
}

static void simulate(run *r)
{
    ds_error err;
    ds_error_clear(&err);
    ds_status st = ds_simulate(&r->model, r->dampers, r->model.n_mounts, &r->road, &r->opt, &r->ch, &err);
    if (st != DS_OK) {
        print_error("simulate: %s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
}

static void parse_ok(const run *r, const char *text, ds_metric *m)
{
    ds_error err;
    ds_error_clear(&err);
    ds_status st = ds_metric_parse(text, &r->model, &r->road, m, &err);
    if (st != DS_OK) {
        print_error("%s: %s\n", text, err.msg);
    }
    assert_int_equal(st, DS_OK);
}

/* ---------------------------------------------------------------- catalogue vs real runs */

static void every_catalogue_metric_evaluates_on_a_run_of_every_model(void **state)
{
    (void)state;
    for (int kind = 0; kind < DS_MODEL_COUNT; kind++) {
        run r;
        make_model(&r, (ds_model_kind)kind);
        /* Step: every step key of every coordinate and mount. */
        assert_int_equal(ds_road_step(&r.road, 0.05, 0.0, NULL), DS_OK);
        r.opt.duration = 0.5;
        simulate(&r);
        ds_metric m[DS_METRICS_MAX];
        double v[DS_METRICS_MAX];
        size_t n = ds_metrics_all(&r.model, &r.road, m, DS_METRICS_MAX);
        assert_true(n >= 17 && n <= DS_METRICS_MAX);
        ds_error err;
        ds_error_clear(&err);
        ds_status st = ds_metrics_from_channels(&r.model, r.dampers, r.model.n_mounts, &r.road, r.ch, m, n, v, &err);
        if (st != DS_OK) {
            print_error("%s step: %s\n", ds_model_kind_name((ds_model_kind)kind), err.msg);
        }
        assert_int_equal(st, DS_OK);
        ds_channels_free(r.ch);
        /* Profile: every recorded channel the catalogue knows, as whole-record statistics. */
        static const double pt[3] = {0.0, 0.1, 0.3}, py[3] = {0.0, 0.02, -0.01};
        assert_int_equal(ds_road_profile(&r.road, pt, py, 3, NULL), DS_OK);
        simulate(&r);
        n = ds_metrics_all(&r.model, &r.road, m, DS_METRICS_MAX);
        assert_true(n >= 6);
        assert_int_equal(ds_metrics_from_channels(&r.model, r.dampers, r.model.n_mounts, &r.road, r.ch, m, n, v, &err),
                         DS_OK);
        for (size_t i = 0; i < n; i++) {
            assert_true(isfinite(v[i]));
        }
        ds_channels_free(r.ch);
    }
}

static void every_recorded_channel_is_known_to_the_catalogue(void **state)
{
    (void)state;
    for (int kind = 0; kind < DS_MODEL_COUNT; kind++) {
        run r;
        make_model(&r, (ds_model_kind)kind);
        assert_int_equal(ds_road_step(&r.road, 0.05, 0.0, NULL), DS_OK);
        r.opt.duration = 0.01;
        simulate(&r);
        static const double pt[2] = {0.0, 1.0}, py[2] = {0.0, 0.0};
        ds_road prof;
        assert_int_equal(ds_road_profile(&prof, pt, py, 2, NULL), DS_OK);
        for (size_t c = 1; c < r.ch->n_ch; c++) {
            char text[96];
            snprintf(text, sizeof text, "%s.rms", r.ch->name[c]);
            ds_metric m;
            ds_error err;
            ds_status st = ds_metric_parse(text, &r.model, &prof, &m, &err);
            if (st != DS_OK) {
                print_error("%s: %s\n", text, err.msg);
            }
            assert_int_equal(st, DS_OK);
            assert_string_equal(m.unit, r.ch->unit[c]);
        }
        ds_channels_free(r.ch);
    }
}

/* ---------------------------------------------------------------- parse */

static void names_parse_into_channel_key_band_unit_and_best(void **state)
{
    (void)state;
    run r;
    make_model(&r, DS_MODEL_QUARTER2);
    assert_int_equal(ds_road_sweep(&r.road, 0.1, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, NULL), DS_OK);
    ds_metric m;
    parse_ok(&r, "wheel_displacement.time_rms@8:15", &m);
    assert_string_equal(m.name, "wheel_displacement.time_rms@8:15");
    assert_string_equal(m.channel, "wheel_displacement");
    assert_string_equal(m.key, "time_rms");
    assert_int_equal(m.source, DS_METRIC_SWEEP);
    assert_true(m.has_band);
    ds_check_rel(m.lo_hz, 8.0, 0.0, "lo");
    ds_check_rel(m.hi_hz, 15.0, 0.0, "hi");
    assert_string_equal(m.unit, "m");
    assert_int_equal(m.best, DS_BEST_LOWER);
    char words[128];
    ds_metric_describe(&m, words, sizeof words);
    assert_string_equal(words, "wheel displacement time RMS in 8-15 Hz");
    parse_ok(&r, "body_acceleration.spectral_rms@1:2.5", &m);
    assert_string_equal(m.name, "body_acceleration.spectral_rms@1:2.5");
    assert_string_equal(m.unit, "m/s^2/m");
    parse_ok(&r, "body_acceleration.peak_hz@1:3", &m);
    assert_int_equal(m.best, DS_BEST_NONE);
    assert_string_equal(m.unit, "Hz");
    assert_int_equal(ds_road_step(&r.road, 0.05, 0.0, NULL), DS_OK);
    parse_ok(&r, "body.overshoot_pct", &m);
    assert_int_equal(m.source, DS_METRIC_STEP);
    assert_false(m.has_band);
    assert_string_equal(m.unit, "%");
    ds_metric_describe(&m, words, sizeof words);
    assert_string_equal(words, "body overshoot");
    parse_ok(&r, "damper.travel_min", &m);
    assert_string_equal(m.unit, "m");
    parse_ok(&r, "wheel.peak_acceleration", &m);
    assert_string_equal(m.unit, "m/s^2");
    parse_ok(&r, "tyre_force.max_abs", &m);
    assert_int_equal(m.source, DS_METRIC_RECORD);
    assert_string_equal(m.unit, "N");
}

static void bad_names_are_refused_naming_the_text_and_what_is_accepted(void **state)
{
    (void)state;
    run r;
    make_model(&r, DS_MODEL_QUARTER2);
    assert_int_equal(ds_road_sweep(&r.road, 0.5, 20.0, 60.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.1, NULL), DS_OK);
    ds_metric m;
    memset(&m, 0x3c, sizeof m);
    const ds_metric before = m;
    ds_error err;
    assert_int_equal(ds_metric_parse("bdy_displacement.time_rms@8:15", &r.model, &r.road, &m, &err), DS_EINVAL);
    assert_string_equal(err.param, "response");
    assert_non_null(strstr(err.msg, "bdy_displacement"));
    assert_non_null(strstr(err.msg, "wheel_displacement")); /* the accepted list */
    assert_int_equal(ds_metric_parse("body_displacement.median@8:15", &r.model, &r.road, &m, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "median"));
    assert_non_null(strstr(err.msg, "time_rms"));
    assert_int_equal(ds_metric_parse("body_displacement.time_rms", &r.model, &r.road, &m, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "band"));
    assert_int_equal(ds_metric_parse("body_displacement.rms@1:3", &r.model, &r.road, &m, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "no band"));
    assert_int_equal(ds_metric_parse("body_displacement.time_rms@25:30", &r.model, &r.road, &m, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "outside the sweep"));
    assert_int_equal(ds_metric_parse("body_displacement.time_rms@3:1", &r.model, &r.road, &m, &err), DS_EINVAL);
    assert_int_equal(ds_metric_parse("body_displacement.time_rms@1:x", &r.model, &r.road, &m, &err), DS_EPARSE);
    assert_int_equal(ds_metric_parse("body.overshoot_pct", &r.model, &r.road, &m, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "step"));
    assert_int_equal(ds_metric_parse("overshoot", &r.model, &r.road, &m, &err), DS_EPARSE);
    assert_non_null(strstr(err.msg, "CHANNEL.KEY"));
    assert_int_equal(ds_metric_parse("roll.time_rms@1:3", &r.model, &r.road, &m, &err), DS_EINVAL);
    assert_int_equal(ds_road_step(&r.road, 0.05, 0.0, NULL), DS_OK);
    assert_int_equal(ds_metric_parse("chassis.peak", &r.model, &r.road, &m, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "body, wheel"));
    assert_int_equal(ds_metric_parse("body.travel_max", &r.model, &r.road, &m, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "damper"));
    assert_int_equal(ds_metric_parse("wheel_displacement.time_rms@8:15", &r.model, &r.road, &m, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "sweep"));
    assert_memory_equal(&m, &before, sizeof m);
}

static void default_sets_are_the_thesis_responses(void **state)
{
    (void)state;
    run r;
    make_model(&r, DS_MODEL_QUARTER2);
    assert_int_equal(ds_road_sweep(&r.road, 0.1, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, NULL), DS_OK);
    ds_metric m[64];
    assert_int_equal(ds_metrics_default(&r.model, &r.road, m, 64), 16);
    assert_string_equal(m[0].name, "body_displacement.time_rms@0:1");
    assert_string_equal(m[3].name, "body_displacement.time_rms@8:15");
    assert_string_equal(m[4].name, "body_acceleration.time_rms@0:1");
    assert_string_equal(m[15].name, "wheel_acceleration.time_rms@8:15");
    /* A sweep above 3 Hz keeps only the bands it reaches; cap limits what is written, not the count. */
    assert_int_equal(ds_road_sweep(&r.road, 4.0, 20.0, 60.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, NULL), DS_OK);
    assert_int_equal(ds_metrics_default(&r.model, &r.road, m, 2), 8);
    assert_string_equal(m[0].name, "body_displacement.time_rms@3:8");
    assert_int_equal(ds_road_step(&r.road, 0.05, 0.0, NULL), DS_OK);
    assert_int_equal(ds_metrics_default(&r.model, &r.road, m, 64), 8);
    assert_string_equal(m[1].name, "body.overshoot_pct");
    assert_int_equal(ds_metrics_all(&r.model, &r.road, m, 64), 2 * 11 + 6);
    run h;
    make_model(&h, DS_MODEL_HALF_ROLL);
    assert_int_equal(ds_road_sweep(&h.road, 0.1, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, NULL), DS_OK);
    /* An in-phase sweep of the symmetric half car cannot move roll: 3 coordinates x 2 channels x 4 bands. */
    assert_int_equal(ds_metrics_default(&h.model, &h.road, m, 64), 24);
    assert_string_equal(m[4].name, "bounce_acceleration.time_rms@0:1");
    assert_string_equal(m[8].name, "left_wheel_displacement.time_rms@0:1");
    for (size_t i = 0; i < 24; i++) {
        assert_null(strstr(m[i].name, "roll"));
    }
    /* Anti-phase: roll moves, bounce does not. */
    h.road.anti_phase = 1;
    assert_int_equal(ds_metrics_default(&h.model, &h.road, m, 64), 24);
    assert_string_equal(m[0].name, "roll.time_rms@0:1");
    for (size_t i = 0; i < 24; i++) {
        assert_null(strstr(m[i].name, "bounce"));
    }
}

static int has_metric(const ds_metric m[], size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++) {
        if (strcmp(m[i].name, name) == 0) {
            return 1;
        }
    }
    return 0;
}

/* The default step set holds only what the load case defines. Independent truth, from the car's
 * statics and symmetry: a step of height A on both wheels of the symmetric half car lifts every
 * translation by A and leaves roll at 0 without ever moving it (the roll equation decouples); the
 * anti-phase step (right wheel -A) leaves bounce at 0 and unmoved and rolls the body to 2A/(b1+b2); on
 * the half-pitch car the rear wheel meets the step later, so pitch moves but ends at 0. */
static void default_step_sets_hold_only_what_the_load_case_defines(void **state)
{
    (void)state;
    ds_metric m[64];
    run h;
    make_model(&h, DS_MODEL_HALF_ROLL);
    assert_int_equal(ds_road_step(&h.road, 0.05, 0.0, NULL), DS_OK);
    size_t n = ds_metrics_default(&h.model, &h.road, m, 64);
    assert_int_equal(n, 3 * 4); /* bounce and both wheels: peak, overshoot, settling, peak acceleration */
    for (size_t i = 0; i < n; i++) {
        assert_null(strstr(m[i].name, "roll"));
    }
    assert_true(has_metric(m, n, "bounce.settling_time"));
    h.road.anti_phase = 1;
    n = ds_metrics_default(&h.model, &h.road, m, 64);
    assert_int_equal(n, 3 * 4);
    assert_true(has_metric(m, n, "roll.overshoot_pct"));
    assert_false(has_metric(m, n, "bounce.peak"));
    run p;
    make_model(&p, DS_MODEL_HALF_PITCH);
    assert_int_equal(ds_road_step(&p.road, 0.05, 0.0, NULL), DS_OK);
    n = ds_metrics_default(&p.model, &p.road, m, 64);
    assert_int_equal(n, 3 * 4 + 2);
    assert_true(has_metric(m, n, "pitch.peak"));
    assert_true(has_metric(m, n, "pitch.peak_acceleration"));
    assert_false(has_metric(m, n, "pitch.overshoot_pct"));
    assert_false(has_metric(m, n, "pitch.settling_time"));
    /* The readings' reasons: a coordinate left at 0, then by key. */
    ds_metric x;
    char why[96];
    parse_ok(&p, "pitch.settling_time", &x);
    ds_metric_undefined_reason(&x, &p.model, &p.road, why, sizeof why);
    assert_string_equal(why, "its final value is 0 for this load case");
    parse_ok(&p, "bounce.settling_time", &x);
    ds_metric_undefined_reason(&x, &p.model, &p.road, why, sizeof why);
    assert_string_equal(why, "did not settle");
    parse_ok(&p, "front_wheel.rise_time", &x);
    ds_metric_undefined_reason(&x, &p.model, &p.road, why, sizeof why);
    assert_string_equal(why, "did not rise to 90 % of its final value");
}

/* ---------------------------------------------------------------- sweep ring-out */

static void quarter2_response(const ds_vehicle *v, double c, double f, double *body, double *wheel);

/* The 1-DoF car's poles solve m s^2 + c s + k = 0: Re p = -c / (2 m) while under-damped, so the tail is
 * ceil(30 * 2 m / c) seconds (thesis eq. 2.18's decay rate zeta omega_n). */
static void sweep_duration_is_the_sweep_plus_30_time_constants_of_the_slowest_mode(void **state)
{
    (void)state;
    run r;
    make_model(&r, DS_MODEL_QUARTER1);
    const double T = 37.0;
    assert_int_equal(ds_road_sweep(&r.road, 0.5, 15.0, T, DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT, 0.01, NULL),
                     DS_OK);
    const double m_s = r.model.vehicle.m_s;
    const double cs[3] = {2113.62, 300.0, 47.3};
    for (size_t i = 0; i < 3; i++) {
        assert_int_equal(ds_damper_linear(&r.dampers[0], cs[i], NULL), DS_OK);
        double expect = T + ceil(DS_METRICS_RING_OUT_TIME_CONSTANTS * 2.0 * m_s / cs[i]);
        ds_check_rel(ds_metrics_sweep_duration(&r.model, r.dampers, 1, &r.road), expect, 0.0,
                     "sweep duration for c = %g N s/m", cs[i]);
    }
    /* A very stiff damper leaves a fast decay: the tail is at least 2 s. */
    assert_int_equal(ds_damper_linear(&r.dampers[0], 1e6, NULL), DS_OK);
    double d = ds_metrics_sweep_duration(&r.model, r.dampers, 1, &r.road);
    assert_true(d >= T + DS_METRICS_RING_OUT_MIN_S);
    assert_int_equal(ds_road_step(&r.road, 0.05, 0.0, NULL), DS_OK);
    assert_true(isnan(ds_metrics_sweep_duration(&r.model, r.dampers, 1, &r.road)));
}

/* The acceptance review's case: a lightly damped car (c = 300 N s/m, body zeta ~ 0.05, decay 0.34/s)
 * swept 0.5-15 Hz in 30 s. Recorded for T + 10 s the body is still ringing when the record ends: the
 * estimate leaks (measured 2.6e-4 off the analytic |H| at its peak bin) and its coarse bins (1/40 Hz)
 * miss the resonance peak by 3 %. Recorded for its own ring-out (duration AUTO, 118 s) the estimate at
 * its peak bin equals the analytic |H| there, and the finer bins come within PEAK_BIN_RTOL of the
 * continuous maximum. */
static void an_auto_length_sweep_rings_out_so_its_peak_is_the_transfer_function(void **state)
{
    (void)state;
    run r;
    make_model(&r, DS_MODEL_QUARTER2);
    const double c = 300.0;
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        assert_int_equal(ds_damper_linear(&r.dampers[j], c, NULL), DS_OK);
    }
    assert_int_equal(ds_road_sweep(&r.road, 0.5, 15.0, 30.0, DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT, 0.01, NULL),
                     DS_OK);
    ds_metric m[2];
    parse_ok(&r, "body_displacement.peak@0.5:3", &m[0]);
    parse_ok(&r, "body_displacement.peak_hz@0.5:3", &m[1]);
    double v[2], v_short[2];
    ds_error err;
    ds_error_clear(&err);
    r.opt.duration = DS_METRICS_DURATION_AUTO;
    ds_status st = ds_metrics_evaluate(&r.model, r.dampers, 1, &r.road, &r.opt, m, 2, v, &err);
    if (st != DS_OK) {
        print_error("%s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    r.opt.duration = 30.0 + 10.0;
    assert_int_equal(ds_metrics_evaluate(&r.model, r.dampers, 1, &r.road, &r.opt, m, 2, v_short, NULL), DS_OK);
    double hb, hw, hb_short;
    quarter2_response(&r.model.vehicle, c, v[1], &hb, &hw);
    quarter2_response(&r.model.vehicle, c, v_short[1], &hb_short, &hw);
    printf("    peak |H| %.9g at %.6g Hz (analytic %.9g); T + 10 s: %.9g at %.6g Hz (analytic %.9g)\n", v[0], v[1], hb,
           v_short[0], v_short[1], hb_short);
    ds_check_rel(v[0], hb, SWEEP_ESTIMATE_RTOL, "rung-out estimate at its peak bin vs analytic |H|");
    /* The continuous maximum of the analytic |H| over 0.5-3 Hz, on a 1e-5 Hz grid. */
    double h_max = 0.0;
    for (double f = 0.5; f < 3.0; f += 1e-5) {
        quarter2_response(&r.model.vehicle, c, f, &hb, &hw);
        h_max = fmax(h_max, hb);
    }
    printf("    continuous max |H| %.9g: rung out %.3g short, T + 10 s %.3g short\n", h_max, 1.0 - v[0] / h_max,
           1.0 - v_short[0] / h_max);
    ds_check_rel(v[0], h_max, PEAK_BIN_RTOL, "rung-out peak vs the continuous maximum");
    /* The checks can fail: the truncated record misses both by far more than their tolerances. */
    assert_true(fabs(v_short[0] / hb_short - 1.0) > 10.0 * SWEEP_ESTIMATE_RTOL);
    assert_true(fabs(v_short[0] / h_max - 1.0) > 10.0 * PEAK_BIN_RTOL);
}

/* ---------------------------------------------------------------- values */

/* Analytic quarter-car response per unit road height at f [Hz] (thesis eqs. 2.2-2.3 in the frequency
 * domain, Cramer's rule on the 2x2 system), independent of the library's frequency-response solver. */
static void quarter2_response(const ds_vehicle *v, double c, double f, double *body, double *wheel)
{
    const double complex s = I * 2.0 * 3.14159265358979323846 * f;
    const double complex a11 = v->m_s * s * s + c * s + v->k_s;
    const double complex a12 = -(c * s + v->k_s);
    const double complex a22 = v->m_u * s * s + (c + v->c_t) * s + v->k_s + v->k_t;
    const double complex rhs = v->c_t * s + v->k_t;
    const double complex det = a11 * a22 - a12 * a12;
    *body = cabs(-a12 * rhs / det);
    *wheel = cabs(a11 * rhs / det);
}


static void step_values_are_the_recorded_extremes_and_step_metrics(void **state)
{
    (void)state;
    run r;
    make_model(&r, DS_MODEL_QUARTER2);
    ds_damper_side reb = {3000.0, 1200.0, 0.1}, comp = {1500.0, 600.0, 0.1};
    assert_int_equal(ds_damper_knee(&r.dampers[0], &reb, &comp, NULL), DS_OK);
    assert_int_equal(ds_road_step(&r.road, 0.0437, 0.0, NULL), DS_OK);
    r.opt.duration = 4.0;
    simulate(&r);
    const char *names[] = {"damper.force_max", "damper.force_min", "damper.travel_min", "body.peak",
                           "body.overshoot_pct", "wheel.rms_acceleration"};
    ds_metric m[6];
    double v[6];
    for (size_t i = 0; i < 6; i++) {
        parse_ok(&r, names[i], &m[i]);
    }
    assert_int_equal(ds_metrics_from_channels(&r.model, r.dampers, 1, &r.road, r.ch, m, 6, v, NULL), DS_OK);
    const double *force = ds_channels_get(r.ch, "damper_force");
    const double *travel = ds_channels_get(r.ch, "travel");
    const double *xs = ds_channels_get(r.ch, "body_displacement");
    const double *au = ds_channels_get(r.ch, "wheel_acceleration");
    double fmax = -INFINITY, fmin = INFINITY, tmin = INFINITY, xmax = 0.0, acc = 0.0;
    for (size_t i = 0; i < r.ch->n; i++) {
        fmax = fmax > force[i] ? fmax : force[i];
        fmin = fmin < force[i] ? fmin : force[i];
        tmin = tmin < travel[i] ? tmin : travel[i];
        xmax = fabs(xs[i]) > fabs(xmax) ? xs[i] : xmax;
        acc += au[i] * au[i];
    }
    ds_check_rel(v[0], fmax, 0.0, "force max");
    ds_check_rel(v[1], fmin, 0.0, "force min");
    ds_check_rel(v[2], tmin, 0.0, "travel min");
    ds_check_rel(v[3], xmax, 0.0, "body peak");
    /* Overshoot from its definition: 100 (max x_s - A) / A. */
    ds_check_rel(v[4], 100.0 * (xmax - 0.0437) / 0.0437, 1e-12, "overshoot");
    ds_check_rel(v[5], sqrt(acc / (double)r.ch->n), SUM_TOL(r.ch->n), "wheel RMS acceleration");
    ds_channels_free(r.ch);
}

static void time_rms_uses_the_samples_of_the_band_by_the_log_sweep_law(void **state)
{
    (void)state;
    run r;
    make_model(&r, DS_MODEL_QUARTER2);
    const double f0 = 0.5, f1 = 20.0, T = 40.0;
    assert_int_equal(ds_road_sweep(&r.road, f0, f1, T, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.1, NULL), DS_OK);
    r.opt.duration = T + 5.0;
    simulate(&r);
    const char *names[] = {"wheel_displacement.time_rms@8:15", "body_acceleration.time_rms@1:3",
                           "body_acceleration.time_rms@0:15", "body_acceleration.rms", "travel.max_abs"};
    ds_metric m[5];
    double v[5];
    for (size_t i = 0; i < 5; i++) {
        parse_ok(&r, names[i], &m[i]);
    }
    ds_error err;
    assert_int_equal(ds_metrics_from_channels(&r.model, r.dampers, 1, &r.road, r.ch, m, 5, v, &err), DS_OK);
    /* Independent band selection: f(t) = f0 (f1/f0)^(t/T) lies in [lo, hi) for
     * T ln(lo/f0)/ln(f1/f0) <= t < T ln(hi/f0)/ln(f1/f0). */
    for (size_t k = 0; k < 3; k++) {
        const double *x = ds_channels_get(r.ch, m[k].channel);
        double t_lo = m[k].lo_hz > f0 ? T * log(m[k].lo_hz / f0) / log(f1 / f0) : 0.0;
        double t_hi = T * log(m[k].hi_hz / f0) / log(f1 / f0);
        double acc = 0.0;
        size_t cnt = 0;
        for (size_t i = 0; i < r.ch->n; i++) {
            double t = (double)i / r.ch->rate;
            if (t >= t_lo && t < t_hi) {
                acc += x[i] * x[i];
                cnt++;
            }
        }
        assert_true(cnt > 1000);
        ds_check_rel(v[k], sqrt(acc / (double)cnt), SUM_TOL(cnt), "%s", m[k].name);
    }
    const double *a = ds_channels_get(r.ch, "body_acceleration");
    const double *tr = ds_channels_get(r.ch, "travel");
    double acc = 0.0, big = 0.0;
    for (size_t i = 0; i < r.ch->n; i++) {
        acc += a[i] * a[i];
        big = fabs(tr[i]) > big ? fabs(tr[i]) : big;
    }
    ds_check_rel(v[3], sqrt(acc / (double)r.ch->n), SUM_TOL(r.ch->n), "record rms");
    ds_check_rel(v[4], big, 0.0, "record max_abs");
    ds_channels_free(r.ch);
}

static void spectral_values_of_a_linear_car_match_the_analytic_response(void **state)
{
    (void)state;
    run r;
    make_model(&r, DS_MODEL_QUARTER2);
    const double f0 = 0.5, f1 = 20.0, T = 60.0;
    assert_int_equal(ds_road_sweep(&r.road, f0, f1, T, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.1, NULL), DS_OK);
    r.opt.duration = T + 10.0; /* ring-out: the body mode (zeta ~ 0.3) decays far below rounding */
    simulate(&r);
    const char *names[] = {"body_displacement.spectral_rms@1:3", "wheel_displacement.spectral_rms@8:15",
                           "body_acceleration.peak@1:3", "body_acceleration.peak_hz@1:3"};
    ds_metric m[4];
    double v[4];
    for (size_t i = 0; i < 4; i++) {
        parse_ok(&r, names[i], &m[i]);
    }
    ds_error err;
    ds_error_clear(&err);
    ds_status st = ds_metrics_from_channels(&r.model, r.dampers, 1, &r.road, r.ch, m, 4, v, &err);
    if (st != DS_OK) {
        print_error("%s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    /* The estimate's bins (same workspace options as the catalogue), evaluated analytically. */
    ds_spectral_options so;
    ds_spectral_options_default(&so);
    so.rate = r.ch->rate;
    so.fmin_hz = f0;
    so.fmax_hz = f1;
    ds_spectral *sp = ds_spectral_alloc(r.ch->n, &so, NULL);
    assert_non_null(sp);
    size_t nb = ds_spectral_bins(sp);
    double *f = malloc(nb * sizeof *f);
    assert_non_null(f);
    assert_int_equal(ds_spectral_frequencies(sp, f, nb, NULL), DS_OK);
    double s_body = 0.0, s_wheel = 0.0, peak = 0.0, peak_f = 0.0;
    size_t n_body = 0, n_wheel = 0;
    for (size_t k = 0; k < nb; k++) {
        double w = 2.0 * 3.14159265358979323846 * f[k];
        double hb, hw;
        quarter2_response(&r.model.vehicle, 2113.62, f[k], &hb, &hw);
        if (f[k] >= 1.0 && f[k] < 3.0) {
            s_body += hb * hb;
            n_body++;
            if (w * w * hb > peak) {
                peak = w * w * hb;
                peak_f = f[k];
            }
        }
        if (f[k] >= 8.0 && f[k] < 15.0) {
            s_wheel += hw * hw;
            n_wheel++;
        }
    }
    double df = f[1] - f[0];
    ds_check_rel(v[0], sqrt(s_body / (double)n_body), SWEEP_ESTIMATE_RTOL, "body spectral RMS 1-3 Hz");
    ds_check_rel(v[1], sqrt(s_wheel / (double)n_wheel), SWEEP_ESTIMATE_RTOL, "wheel spectral RMS 8-15 Hz");
    ds_check_rel(v[2], peak, SWEEP_ESTIMATE_RTOL, "body acceleration peak 1-3 Hz");
    ds_check_abs(v[3], peak_f, 2.0 * df, "peak frequency within two bins");
    free(f);
    ds_spectral_free(sp);
    ds_channels_free(r.ch);
}

static void a_metric_that_does_not_fit_the_run_leaves_values_untouched(void **state)
{
    (void)state;
    run r;
    make_model(&r, DS_MODEL_QUARTER2);
    assert_int_equal(ds_road_sweep(&r.road, 0.5, 20.0, 2.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.1, NULL), DS_OK);
    ds_metric m[2];
    parse_ok(&r, "body_acceleration.time_rms@1:3", &m[0]);
    parse_ok(&r, "body_acceleration.time_rms@8:15", &m[1]);
    r.opt.duration = 2.0;
    r.opt.rate = 25.0; /* Nyquist 12.5 Hz: the 8-15 Hz band cannot be resolved */
    simulate(&r);
    double v[2] = {-7.0, -7.0};
    ds_error err;
    assert_int_equal(ds_metrics_from_channels(&r.model, r.dampers, 1, &r.road, r.ch, m, 2, v, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "Nyquist"));
    ds_check_rel(v[0], -7.0, 0.0, "untouched");
    ds_channels_free(r.ch);
    /* The same metrics on a step run. */
    assert_int_equal(ds_road_step(&r.road, 0.05, 0.0, NULL), DS_OK);
    r.opt.rate = 1000.0;
    simulate(&r);
    assert_int_equal(ds_metrics_from_channels(&r.model, r.dampers, 1, &r.road, r.ch, m, 2, v, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "sweep"));
    ds_check_rel(v[1], -7.0, 0.0, "untouched");
    ds_channels_free(r.ch);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_catalogue_metric_evaluates_on_a_run_of_every_model),
        cmocka_unit_test(every_recorded_channel_is_known_to_the_catalogue),
        cmocka_unit_test(names_parse_into_channel_key_band_unit_and_best),
        cmocka_unit_test(bad_names_are_refused_naming_the_text_and_what_is_accepted),
        cmocka_unit_test(default_sets_are_the_thesis_responses),
        cmocka_unit_test(default_step_sets_hold_only_what_the_load_case_defines),
        cmocka_unit_test(sweep_duration_is_the_sweep_plus_30_time_constants_of_the_slowest_mode),
        cmocka_unit_test(an_auto_length_sweep_rings_out_so_its_peak_is_the_transfer_function),
        cmocka_unit_test(step_values_are_the_recorded_extremes_and_step_metrics),
        cmocka_unit_test(time_rms_uses_the_samples_of_the_band_by_the_log_sweep_law),
        cmocka_unit_test(spectral_values_of_a_linear_car_match_the_analytic_response),
        cmocka_unit_test(a_metric_that_does_not_fit_the_run_leaves_values_untouched),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
