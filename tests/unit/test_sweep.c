/* test_sweep.c: the sweep analysis (sweep.h) against independent truths: on a linear quarter car the
 * swept-sine estimate equals the analytic response (ds_frf_compute) within 1e-4 over 0.5-15 Hz; per band
 * time_rms^2 = band_mean^2 + mean_removed_rms^2 (two formulas, one identity); region shares sum to 1 and
 * a linear curve never crosses a knee; a knee curve's first exit from the low-speed region is a sample
 * where |v| exceeds the knee and none before it does; bad options fail before the run, naming the option.
 * SPDX-License-Identifier: MIT */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/freq.h>
#include <dampspec/metrics.h>
#include <dampspec/sweep.h>

#include "ds_check.h"

#define PI 3.14159265358979323846

/* Build with -DDS_SEE_FAIL=1 to move every expectation by twice its tolerance (each check must fail). */
#ifndef DS_SEE_FAIL
#define DS_SEE_FAIL 0
#endif
#define MOVE(tol) (DS_SEE_FAIL * 2.0 * (tol))

/* The swept-sine estimate with jumps and impulses on a rung-out linear record (spectral.h's bar). */
static const double TOL_ESTIMATE = 1e-4;
/* rms^2 = mean^2 + vib^2 from sums over the same samples: a few roundings of a sum of squares. */
static const double TOL_IDENTITY = 1e-10;
/* Shares of one integer count. */
static const double TOL_SHARES = 1e-14;

typedef struct car {
    ds_vehicle veh;
    ds_model model;
    ds_road road;
    ds_sim_options sim;
} car;

static void quarter_car(car *c, double f1, double T)
{
    ds_error err;
    ds_vehicle_default(&c->veh, DS_MODEL_QUARTER2);
    assert_int_equal(ds_model_build(&c->model, &c->veh, &err), DS_OK);
    assert_int_equal(ds_road_sweep(&c->road, 0.5, f1, T, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.05, &err), DS_OK);
    ds_sim_options_default(&c->sim);
    c->sim.rate = 1000;
    c->sim.duration = DS_METRICS_DURATION_AUTO;
}

static void linear_car_estimate_matches_analytic_and_bands_add_up(void **state)
{
    (void)state;
    car c;
    quarter_car(&c, 20.0, 40.0);
    ds_damper d;
    ds_error err;
    assert_int_equal(ds_damper_linear(&d, 2113.62, &err), DS_OK);
    ds_sweep_options opt;
    ds_sweep_options_default(&opt);
    ds_sweep_result *r = NULL;
    assert_int_equal(ds_sweep_run(&c.model, &d, 1, &c.road, &c.sim, &opt, &r, &err), DS_OK);
    assert_non_null(r);
    assert_string_equal(r->input, "road");
    assert_true(r->n_est >= 4);
    assert_true(r->run->n > (size_t)(40.0 * 500)); /* auto duration: the sweep plus its ring-out */
    const ds_sweep_channel *body = ds_sweep_find(r, "body_displacement");
    assert_non_null(body);
    assert_null(ds_sweep_find(r, "road"));
    /* Against the analytic response of the same car, complex relative error. */
    ds_frf_point *pts = malloc(sizeof *pts * r->n_bins);
    assert_int_equal(ds_frf_compute(&c.model, &d, 1, 0, r->f_hz, r->n_bins, pts, NULL, &err), DS_OK);
    double worst = 0.0;
    for (size_t k = 0; k < r->n_bins; k++) {
        if (r->f_hz[k] < 0.5 || r->f_hz[k] > 15.0) {
            continue;
        }
        double complex ref = pts[k].q_re[0] + I * pts[k].q_im[0];
        double complex h = body->mag[k] * cexp(I * body->phase_deg[k] * PI / 180.0);
        worst = fmax(worst, cabs(h - ref) / cabs(ref));
    }
    free(pts);
    print_message("sweep analysis body estimate vs ds_frf_compute, 0.5-15 Hz: %.3g\n", worst);
    ds_check_abs(worst, MOVE(TOL_ESTIMATE), TOL_ESTIMATE, "body estimate vs analytic");
    for (size_t e = 0; e < r->n_est; e++) {
        const ds_sweep_channel *ch = &r->est[e];
        for (size_t b = 0; b < r->bands.n; b++) {
            double rms2 = ch->time_rms[b] * ch->time_rms[b];
            double split = ch->band_mean[b] * ch->band_mean[b] + ch->mean_removed_rms[b] * ch->mean_removed_rms[b];
            ds_check_rel(split * (1 + MOVE(TOL_IDENTITY)), rms2, TOL_IDENTITY, "%s band %zu: mean^2 + vib^2", ch->name,
                         b);
            assert_true(ch->peak[b].mag >= ch->spectral_rms[b]); /* a peak is at least the RMS */
        }
    }
    const ds_sweep_mount *m = &r->mount[0];
    assert_int_equal(r->n_mounts, 1);
    for (size_t b = 0; b < r->bands.n; b++) {
        double sum = 0;
        for (size_t q = 0; q < DS_REGION_COUNT; q++) {
            sum += m->regions[b].fraction[q];
        }
        ds_check_rel(sum + MOVE(TOL_SHARES), 1.0, TOL_SHARES, "region shares of band %zu", b);
    }
    assert_int_equal(m->n_crossings, 0);
    assert_true(isnan(m->t_leave));
    ds_check_abs(r->ringout_ratio, MOVE(1e-4), 1e-4, "rung out (the CLI warns above 1e-4)");
    ds_sweep_result_free(r);
}

static void knee_curve_leaves_low_speed_where_the_samples_say(void **state)
{
    (void)state;
    car c;
    quarter_car(&c, 15.0, 30.0);
    ds_damper d;
    ds_error err;
    ds_damper_side side = {3000.0, 800.0, 0.05};
    assert_int_equal(ds_damper_knee(&d, &side, &side, &err), DS_OK);
    ds_sweep_options opt;
    ds_sweep_options_default(&opt);
    opt.max_crossings = 5;
    static const char *const want[] = {"body_acceleration", "no_such_channel", "wheel_displacement"};
    opt.channels = want;
    opt.n_channels = 3;
    opt.skip_absent = 1;
    ds_sweep_result *r = NULL;
    assert_int_equal(ds_sweep_run(&c.model, &d, 1, &c.road, &c.sim, &opt, &r, &err), DS_OK);
    assert_int_equal(r->n_est, 2);
    assert_string_equal(r->est[0].name, "body_acceleration");
    assert_string_equal(r->est[1].name, "wheel_displacement");
    const ds_sweep_mount *m = &r->mount[0];
    assert_true(m->n_crossings > 5);
    assert_int_equal(m->n_listed, 5);
    assert_true(isfinite(m->t_leave));
    /* Independent: the first sample with |v| above the knee lies within one sample after t_leave. */
    const double *v = ds_channels_get(r->run, "damper_velocity");
    size_t first = 0;
    while (first < r->run->n && fabs(v[first]) <= 0.05) {
        first++;
    }
    double t_first = (double)first / r->run->rate;
    ds_check_abs(m->t_leave + MOVE(1.0 / r->run->rate), t_first, 1.0 / r->run->rate, "t_leave vs samples");
    ds_check_rel(m->f_leave_hz, ds_road_frequency(&c.road, m->t_leave), 0.0, "f at t_leave");
    ds_check_rel(m->crossings[0].t, m->t_leave, 1e-12, "the first crossing is the exit");
    ds_sweep_result_free(r);
}

static void bad_input_fails_before_the_run_naming_the_option(void **state)
{
    (void)state;
    car c;
    quarter_car(&c, 20.0, 40.0);
    ds_damper d;
    ds_error err;
    assert_int_equal(ds_damper_linear(&d, 2113.62, &err), DS_OK);
    ds_sweep_options opt;
    ds_sweep_options_default(&opt);
    ds_sweep_result *r = (ds_sweep_result *)&opt; /* must come back NULL */
    opt.spectral.method = DS_SPECTRAL_WELCH;
    opt.spectral.nfft = 1000; /* not a power of two */
    assert_int_equal(ds_sweep_run(&c.model, &d, 1, &c.road, &c.sim, &opt, &r, &err), DS_EINVAL);
    assert_null(r);
    assert_string_equal(err.param, "nfft");
    /* The same with no error object: the status still says why. */
    assert_int_equal(ds_sweep_run(&c.model, &d, 1, &c.road, &c.sim, &opt, &r, NULL), DS_EINVAL);
    ds_sweep_options_default(&opt);
    opt.bands.band[3].hi_hz = 600; /* above rate / 2 */
    assert_int_equal(ds_sweep_run(&c.model, &d, 1, &c.road, &c.sim, &opt, &r, &err), DS_EINVAL);
    assert_string_equal(err.param, "bands");
    ds_sweep_options_default(&opt);
    static const char *const missing[] = {"no_such_channel"};
    opt.channels = missing;
    opt.n_channels = 1;
    assert_int_equal(ds_sweep_run(&c.model, &d, 1, &c.road, &c.sim, &opt, &r, &err), DS_EINVAL);
    assert_string_equal(err.param, "channels");
    ds_road step;
    assert_int_equal(ds_road_step(&step, 0.05, 0.0, &err), DS_OK);
    ds_sweep_options_default(&opt);
    assert_int_equal(ds_sweep_run(&c.model, &d, 1, &step, &c.sim, &opt, &r, &err), DS_EINVAL);
    assert_string_equal(err.param, "road");
    assert_int_equal(ds_sweep_run(&c.model, &d, 2, &c.road, &c.sim, &opt, &r, &err), DS_EBADLEN);
    ds_sweep_result_free(NULL);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(linear_car_estimate_matches_analytic_and_bands_add_up),
        cmocka_unit_test(knee_curve_leaves_low_speed_where_the_samples_say),
        cmocka_unit_test(bad_input_fails_before_the_run_naming_the_option),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
