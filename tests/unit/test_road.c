/* test_road.c: road inputs against independent truths: the sweep's analytic rate and acceleration
 * against 6th-order central differences of its height, its phase against a GSL quadrature of its
 * frequency, the frequency inverse, the constant-velocity envelope, step/ramp/profile limits and
 * events, and every error path naming its parameter.
 * SPDX-License-Identifier: MIT */
#include <float.h>
#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <dampspec/road.h>

#include "ds_check.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* FD step per local period: omega h = 2 pi 0.005 keeps the 6th-order truncation ((omega h)^6/140) near 1e-11. */
#define FD_STEP_PERIODS 0.005
/* ydot vs FD, relative to A omega: truncation 1e-11 plus the phase rounding eps |phi| (phi ~ 1e3 rad) amplified
 * by sum|c|/(60 omega h) ~ 10: 1e-11 is the floor, 1e-9 leaves two decades. */
#define FD_YDOT_RTOL 1e-9
/* yddot vs FD, relative to A omega^2: the same phase noise amplified by sum|c|/(180 (omega h)^2) ~ 6e3. */
#define FD_YDDOT_RTOL 1e-7
/* Phase from quadrature: QAG at 1e-12 relative on a phase of ~1e3 rad, so y/A agrees to ~1e-9. */
#define PHASE_QUAD_RTOL 1e-12
#define PHASE_Y_ATOL 1e-8
/* Frequency <-> time round trip: a log, an exp and a division, each a few ulps, times L T ~ 3.4. */
#define INVERSE_RTOL (64.0 * DBL_EPSILON)

/* High-entropy sweep: 0.53 -> 14.7 Hz over 37.3 s. */
#define F0 0.53
#define F1 14.7
#define T_SWEEP 37.3
#define A0 0.0127 /* [m] */
#define V0 0.0391 /* [m/s] */

static ds_road make_sweep(ds_sweep_law law, ds_amplitude_law alaw)
{
    ds_road r;
    ds_error err;
    const double amp = alaw == DS_AMPLITUDE_VELOCITY ? V0 : A0;
    assert_int_equal(ds_road_sweep(&r, F0, F1, T_SWEEP, law, alaw, amp, &err), DS_OK);
    return r;
}

static double height(const ds_road *r, double t)
{
    ds_road_jet j;
    ds_road_eval(r, t, &j);
    return j.y;
}

/* Displacement amplitude of the sweep at frequency f, written out from DESIGN 1. */
static double amplitude_at(const ds_road *r, double f)
{
    return r->amplitude_law == DS_AMPLITUDE_VELOCITY ? V0 / (2.0 * M_PI * f) : A0;
}

static void sweep_rates_match_finite_differences_of_height(void **state)
{
    (void)state;
    const ds_sweep_law laws[] = {DS_SWEEP_LOG, DS_SWEEP_LINEAR};
    const ds_amplitude_law alaws[] = {DS_AMPLITUDE_DISPLACEMENT, DS_AMPLITUDE_VELOCITY};
    for (size_t a = 0; a < 2; a++) {
        for (size_t b = 0; b < 2; b++) {
            const ds_road r = make_sweep(laws[a], alaws[b]);
            for (double t = 0.137; t < T_SWEEP - 0.2; t += 0.8731) {
                const double f = ds_road_frequency(&r, t);
                const double w = 2.0 * M_PI * f;
                const double h = FD_STEP_PERIODS / f;
                double y[7];
                for (int k = -3; k <= 3; k++) {
                    y[k + 3] = height(&r, t + k * h);
                }
                /* 6th-order central differences (Fornberg weights). */
                const double d1 =
                    (-y[0] + 9.0 * y[1] - 45.0 * y[2] + 45.0 * y[4] - 9.0 * y[5] + y[6]) / (60.0 * h);
                const double d2 = (2.0 * y[0] - 27.0 * y[1] + 270.0 * y[2] - 490.0 * y[3] + 270.0 * y[4] -
                                   27.0 * y[5] + 2.0 * y[6]) /
                                  (180.0 * h * h);
                ds_road_jet j;
                ds_road_eval(&r, t, &j);
                const double A = amplitude_at(&r, f);
                ds_check_abs(j.y, y[3], 0.0, "same height");
                ds_check_abs(j.ydot, d1, FD_YDOT_RTOL * A * w, "law %zu amp %zu ydot at t = %g", a, b, t);
                ds_check_abs(j.yddot, d2, FD_YDDOT_RTOL * A * w * w, "law %zu amp %zu yddot at t = %g", a, b, t);
            }
        }
    }
}

static double frequency_integrand(double t, void *params)
{
    return ds_road_frequency((const ds_road *)params, t);
}

static void sweep_phase_is_the_integral_of_its_frequency(void **state)
{
    (void)state;
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(200);
    assert_non_null(ws);
    const ds_sweep_law laws[] = {DS_SWEEP_LOG, DS_SWEEP_LINEAR};
    for (size_t a = 0; a < 2; a++) {
        const ds_road r = make_sweep(laws[a], DS_AMPLITUDE_VELOCITY);
        gsl_function fn = {.function = frequency_integrand, .params = (void *)&r};
        for (double t = 0.0113; t <= T_SWEEP; t += 0.3917) {
            double cycles, abserr;
            int rc = gsl_integration_qag(&fn, 0.0, t, 0.0, PHASE_QUAD_RTOL, 200, GSL_INTEG_GAUSS61, ws, &cycles,
                                         &abserr);
            assert_int_equal(rc, GSL_SUCCESS);
            const double A = amplitude_at(&r, ds_road_frequency(&r, t));
            const double expected = A * sin(2.0 * M_PI * cycles);
            ds_check_abs(height(&r, t) / A, expected / A, PHASE_Y_ATOL, "law %zu: y/A at t = %g", a, t);
        }
    }
    gsl_integration_workspace_free(ws);
}

static void sweep_starts_from_rest_and_stops_at_its_end(void **state)
{
    (void)state;
    const ds_road r = make_sweep(DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT);
    ds_road_jet j;
    ds_road_eval_left(&r, 0.0, &j);
    assert_true(j.y == 0.0 && j.ydot == 0.0 && j.yddot == 0.0);
    ds_road_eval(&r, 0.0, &j);
    ds_check_abs(j.y, 0.0, 0.0, "y(0+)");
    ds_check_rel(j.ydot, 2.0 * M_PI * F0 * A0, 4 * DBL_EPSILON, "ydot(0+) = omega0 A0");
    ds_road_eval(&r, -1.0, &j);
    assert_true(j.y == 0.0 && j.ydot == 0.0);
    /* At T: right limit flat, left limit the sweep's own value. */
    ds_road_eval(&r, T_SWEEP, &j);
    assert_true(j.y == 0.0 && j.ydot == 0.0 && j.yddot == 0.0);
    ds_road_eval_left(&r, T_SWEEP, &j);
    ds_road_jet before;
    ds_road_eval(&r, nextafter(T_SWEEP, 0.0), &before);
    ds_check_abs(j.y, before.y, 1e-9 * A0, "left limit at T continues the sweep");
    assert_true(fabs(j.ydot) > 0.0);
    ds_road_eval(&r, T_SWEEP + 0.5, &j);
    assert_true(j.y == 0.0 && j.ydot == 0.0);
    double ev[4];
    assert_int_equal(ds_road_events(&r, -1.0, 100.0, ev, 4), 2);
    ds_check_rel(ev[0], 0.0, 0.0, "start event");
    ds_check_rel(ev[1], T_SWEEP, 0.0, "end event");
    assert_int_equal(ds_road_events(&r, 0.0, 100.0, ev, 4), 1);
    assert_int_equal(ds_road_events(&r, 0.0, T_SWEEP - 1e-9, ev, 4), 0);
}

static void frequency_and_its_inverse_round_trip(void **state)
{
    (void)state;
    const ds_sweep_law laws[] = {DS_SWEEP_LOG, DS_SWEEP_LINEAR};
    for (size_t a = 0; a < 2; a++) {
        const ds_road r = make_sweep(laws[a], DS_AMPLITUDE_DISPLACEMENT);
        for (double f = F0; f <= F1; f += 0.2311) {
            const double t = ds_road_time_at_frequency(&r, f);
            assert_true(t >= 0.0 && t <= T_SWEEP);
            ds_check_rel(ds_road_frequency(&r, t), f, INVERSE_RTOL, "law %zu: f(t(%g))", a, f);
        }
        ds_check_abs(ds_road_time_at_frequency(&r, F0), 0.0, 0.0, "t(f0)");
        ds_check_rel(ds_road_time_at_frequency(&r, F1), T_SWEEP, INVERSE_RTOL, "t(f1)");
        ds_check_rel(ds_road_frequency(&r, 0.0), F0, 0.0, "f(0)");
        ds_check_rel(ds_road_frequency(&r, T_SWEEP), F1, INVERSE_RTOL, "f(T)");
        /* The laws written out at mid-sweep: geometric mean (log) or arithmetic mean (linear). */
        const double mid = laws[a] == DS_SWEEP_LOG ? sqrt(F0 * F1) : 0.5 * (F0 + F1);
        ds_check_rel(ds_road_frequency(&r, 0.5 * T_SWEEP), mid, INVERSE_RTOL, "law %zu: f(T/2)", a);
        assert_true(isnan(ds_road_frequency(&r, -0.1)));
        assert_true(isnan(ds_road_frequency(&r, T_SWEEP + 0.1)));
        assert_true(isnan(ds_road_time_at_frequency(&r, 0.5 * F0)));
        assert_true(isnan(ds_road_time_at_frequency(&r, 2.0 * F1)));
    }
    ds_road step;
    assert_int_equal(ds_road_step(&step, 0.05, 0.0, NULL), DS_OK);
    assert_true(isnan(ds_road_frequency(&step, 1.0)));
    assert_true(isnan(ds_road_time_at_frequency(&step, 1.0)));
}

static void constant_velocity_sweep_has_rate_envelope_v(void **state)
{
    (void)state;
    const ds_sweep_law laws[] = {DS_SWEEP_LOG, DS_SWEEP_LINEAR};
    for (size_t a = 0; a < 2; a++) {
        const ds_road r = make_sweep(laws[a], DS_AMPLITUDE_VELOCITY);
        /* ydot = V cos(phi) + A' sin(phi) with A' = -V f'/(2 pi f^2): its envelope is V sqrt(1 + e^2) with
         * e = f'/(2 pi f^2), largest at the start. Sampling every h misses the crest by at most
         * 1 - cos(pi f h) ~ (pi f h)^2 / 2. */
        const double h = 1e-4;
        const double fd0 = laws[a] == DS_SWEEP_LOG ? log(F1 / F0) / T_SWEEP * F0 : (F1 - F0) / T_SWEEP;
        const double e_max = fd0 / (2.0 * M_PI * F0 * F0);
        const double upper = V0 * sqrt(1.0 + e_max * e_max) * (1.0 + 8 * DBL_EPSILON);
        const double lower = V0 * (1.0 - 0.5 * pow(M_PI * F1 * h, 2));
        for (double t0 = 0.0; t0 + 2.0 < T_SWEEP; t0 += 2.0) {
            double peak = 0.0;
            for (double t = t0; t < t0 + 2.0; t += h) {
                ds_road_jet j;
                ds_road_eval(&r, t, &j);
                peak = fmax(peak, fabs(j.ydot));
            }
            assert_true(peak <= upper);
            if (peak < lower) {
                print_error("law %zu window %g: peak |ydot| %.17g below %.17g\n", a, t0, peak, lower);
                fail();
            }
        }
    }
}

static void step_has_right_limit_a_and_left_limit_zero(void **state)
{
    (void)state;
    ds_road r;
    assert_int_equal(ds_road_step(&r, -0.0437, 0.0, NULL), DS_OK);
    ds_road_jet j;
    ds_road_eval(&r, 0.0, &j);
    ds_check_rel(j.y, -0.0437, 0.0, "y(0+)");
    ds_road_eval_left(&r, 0.0, &j);
    ds_check_abs(j.y, 0.0, 0.0, "y(0-)");
    ds_road_eval(&r, 3.7, &j);
    ds_check_rel(j.y, -0.0437, 0.0, "y(3.7)");
    assert_true(j.ydot == 0.0 && j.yddot == 0.0);
    double ev[4];
    assert_int_equal(ds_road_events(&r, -1.0, 10.0, ev, 4), 1);
    ds_check_abs(ev[0], 0.0, 0.0, "event at 0");
    assert_int_equal(ds_road_events(&r, 0.0, 10.0, ev, 4), 0);
}

static void ramp_rises_linearly_with_events_at_both_ends(void **state)
{
    (void)state;
    ds_road r;
    const double A = 0.0613, ramp = 0.0234;
    assert_int_equal(ds_road_step(&r, A, ramp, NULL), DS_OK);
    ds_road_jet j;
    ds_road_eval(&r, 0.0, &j);
    ds_check_abs(j.y, 0.0, 0.0, "y(0+)");
    ds_check_rel(j.ydot, A / ramp, 0.0, "ydot(0+)");
    ds_road_eval_left(&r, 0.0, &j);
    assert_true(j.ydot == 0.0);
    ds_road_eval(&r, 0.3 * ramp, &j);
    ds_check_rel(j.y, 0.3 * A, 4 * DBL_EPSILON, "y at 30 %% of the ramp");
    ds_road_eval_left(&r, ramp, &j);
    ds_check_rel(j.y, A, 4 * DBL_EPSILON, "y(ramp-)");
    ds_check_rel(j.ydot, A / ramp, 0.0, "ydot(ramp-)");
    ds_road_eval(&r, ramp, &j);
    ds_check_rel(j.y, A, 0.0, "y(ramp+)");
    assert_true(j.ydot == 0.0);
    double ev[4];
    assert_int_equal(ds_road_events(&r, -1.0, 1.0, ev, 4), 2);
    ds_check_rel(ev[1], ramp, 0.0, "ramp end event");
    assert_int_equal(ds_road_events(&r, 0.0, 0.5 * ramp, ev, 4), 0);
}

static void profile_interpolates_holds_and_lists_samples(void **state)
{
    (void)state;
    const double t[] = {0.25, 0.5, 0.875, 1.5};
    const double y[] = {0.0, 0.031, -0.012, 0.007};
    ds_road r;
    assert_int_equal(ds_road_profile(&r, t, y, 4, NULL), DS_OK);
    ds_road_jet j;
    ds_road_eval(&r, 0.1, &j);
    ds_check_abs(j.y, y[0], 0.0, "held before t[0]");
    ds_road_eval(&r, 0.6, &j);
    const double s1 = (y[2] - y[1]) / (t[2] - t[1]);
    ds_check_rel(j.y, y[1] + s1 * (0.6 - t[1]), 4 * DBL_EPSILON, "interpolated");
    ds_check_rel(j.ydot, s1, 0.0, "segment slope");
    /* At a sample: right limit uses the next segment, left limit the previous one. */
    ds_road_eval(&r, t[2], &j);
    ds_check_rel(j.ydot, (y[3] - y[2]) / (t[3] - t[2]), 0.0, "right slope at t[2]");
    ds_check_rel(j.y, y[2], 0.0, "y at t[2]");
    ds_road_eval_left(&r, t[2], &j);
    ds_check_rel(j.ydot, s1, 0.0, "left slope at t[2]");
    ds_check_rel(j.y, y[2], 4 * DBL_EPSILON, "y(t[2]-)");
    ds_road_eval(&r, t[3], &j);
    assert_true(j.ydot == 0.0);
    ds_check_rel(j.y, y[3], 0.0, "held after");
    ds_road_eval(&r, 9.0, &j);
    ds_check_rel(j.y, y[3], 0.0, "held after");
    double ev[8];
    assert_int_equal(ds_road_events(&r, -1.0, 10.0, ev, 8), 5); /* 0 (leaving rest) and each sample */
    ds_check_abs(ev[0], 0.0, 0.0, "rest event");
    ds_check_rel(ev[4], 1.5, 0.0, "last sample");
    assert_int_equal(ds_road_events(&r, 0.5, 0.875, ev, 8), 1);
    ds_check_rel(ev[0], 0.875, 0.0, "only t[2] inside (0.5, 0.875]");
    /* cap smaller than the count: returns the total, writes cap. */
    ev[1] = -7.0;
    assert_int_equal(ds_road_events(&r, 0.0, 10.0, ev, 1), 4);
    ds_check_rel(ev[0], 0.25, 0.0, "first written");
    ds_check_rel(ev[1], -7.0, 0.0, "beyond cap untouched");
}

static void expect_einval(ds_status s, const ds_error *err, const char *param, const char *needle)
{
    assert_int_equal(s, DS_EINVAL);
    assert_string_equal(err->param, param);
    if (strstr(err->msg, needle) == NULL) {
        print_error("message '%s' lacks '%s'\n", err->msg, needle);
        fail();
    }
}

static void bad_roads_are_refused_naming_the_parameter(void **state)
{
    (void)state;
    ds_road r, before;
    memset(&r, 0x6b, sizeof r);
    before = r;
    ds_error err;
    expect_einval(ds_road_step(&r, 0.0, 0.0, &err), &err, "amplitude", "0 m");
    expect_einval(ds_road_step(&r, NAN, 0.0, &err), &err, "amplitude", "nan");
    expect_einval(ds_road_step(&r, 0.05, -0.01, &err), &err, "ramp", "-0.01 s");
    expect_einval(ds_road_sweep(&r, 0.0, 15.0, 60.0, DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT, 0.01, &err), &err,
                  "f0_hz", "0 Hz");
    expect_einval(ds_road_sweep(&r, 5.0, 4.5, 60.0, DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT, 0.01, &err), &err,
                  "f1_hz", "4.5 Hz");
    expect_einval(ds_road_sweep(&r, 0.5, 15.0, -2.0, DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT, 0.01, &err), &err,
                  "sweep_time", "-2 s");
    expect_einval(ds_road_sweep(&r, 0.5, 15.0, 60.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, -0.03, &err), &err,
                  "amplitude", "-0.03 m/s");
    expect_einval(ds_road_sweep(&r, 0.5, 15.0, 60.0, (ds_sweep_law)7, DS_AMPLITUDE_VELOCITY, 0.03, &err), &err,
                  "law", "7");
    expect_einval(ds_road_sweep(&r, 0.5, 15.0, 60.0, DS_SWEEP_LINEAR, (ds_amplitude_law)9, 0.03, &err), &err,
                  "amplitude_law", "9");
    const double t_bad[] = {0.0, 0.5, 0.5};
    const double t_neg[] = {-0.1, 0.5, 0.6};
    const double t_nan[] = {0.0, NAN, 0.6};
    const double y3[] = {0.0, 0.01, 0.02};
    expect_einval(ds_road_profile(&r, t_bad, y3, 3, &err), &err, "t", "sample 3: time 0.5 s not above");
    expect_einval(ds_road_profile(&r, t_neg, y3, 3, &err), &err, "t", "-0.1 s");
    expect_einval(ds_road_profile(&r, t_nan, y3, 3, &err), &err, "t", "sample 2");
    expect_einval(ds_road_profile(&r, t_bad, y3, 1, &err), &err, "n", "1 samples");
    expect_einval(ds_road_profile(&r, NULL, y3, 3, &err), &err, "t", "NULL");
    expect_einval(ds_road_step(NULL, 0.1, 0.0, &err), &err, "r", "NULL");
    assert_int_equal(memcmp(&r, &before, sizeof r), 0);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sweep_rates_match_finite_differences_of_height),
        cmocka_unit_test(sweep_phase_is_the_integral_of_its_frequency),
        cmocka_unit_test(sweep_starts_from_rest_and_stops_at_its_end),
        cmocka_unit_test(frequency_and_its_inverse_round_trip),
        cmocka_unit_test(constant_velocity_sweep_has_rate_envelope_v),
        cmocka_unit_test(step_has_right_limit_a_and_left_limit_zero),
        cmocka_unit_test(ramp_rises_linearly_with_events_at_both_ends),
        cmocka_unit_test(profile_interpolates_holds_and_lists_samples),
        cmocka_unit_test(bad_roads_are_refused_naming_the_parameter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
