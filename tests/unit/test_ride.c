/* test_ride.c: ride metrics. A linear quarter car on an ISO 8608 class-C road at 20 m/s, simulated exactly
 * for 100 s at 500 Hz: body acceleration RMS, ISO 2631-1 a_w and the dynamic load coefficient equal the
 * spectral route (|H|^2 x road PSD integrated) within 3 %; VDV, MTVV and crest factor of a sine against
 * their closed forms; DLC, load extremes and unloaded time of a known signal; the comfort bands.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/damper.h>
#include <dampspec/limits.h>
#include <dampspec/model.h>
#include <dampspec/ride.h>
#include <dampspec/sim.h>

#include "ds_check.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Simulated vs spectral: the record is one realisation of 513 random-phase lines over 98 s (after the 2 s
 * fade-in); the cross terms of close lines average out as 1/(T df). Measured at 100 s: body acceleration
 * 1.0 %, a_w 0.4 %, DLC 0.7 % (200 s: 0.7, 0.2, 0.4 %); the bar is 3 %. */
#define SPECTRAL_RTOL 0.03
#define RIDE_DURATION 100.0
#define RIDE_RATE 500.0

static void test_spectral_route_matches_simulation(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model m;
    assert_int_equal(ds_model_build(&m, &v, NULL), DS_OK);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 2113.62, NULL), DS_OK);
    double gd0;
    assert_int_equal(ds_iso8608_class_gd0("C", &gd0, NULL), DS_OK);
    ds_road_lines *l = NULL;
    assert_int_equal(ds_road_lines_alloc(gd0, 2.0, 0.011, 2.83, 20.0, 2.0, 64, 1, DS_TRACKS_IDENTICAL, 1.0, &l, NULL),
                     DS_OK);
    ds_road r;
    assert_int_equal(ds_road_random(&r, l, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = RIDE_DURATION;
    opt.rate = RIDE_RATE;
    ds_channels *ch = NULL;
    assert_int_equal(ds_simulate(&m, &d, 1, &r, &opt, &ch, NULL), DS_OK);
    const size_t i0 = (size_t)(l->fade * RIDE_RATE);
    const double *acc = ds_channels_get(ch, "body_acceleration");
    const double *tyre = ds_channels_get(ch, "tyre_force");
    double rms;
    ds_ride_rms_range(acc, ch->n, i0, &rms, NULL, NULL);
    ds_comfort cf;
    assert_int_equal(ds_ride_comfort(DS_WEIGHTING_WK, acc, ch->n, ch->rate, i0, &cf, NULL, NULL), DS_OK);
    ds_static_state ss;
    ds_model_static_state(&m, &ss);
    ds_check_rel(ss.tyre_load[0], (439.38 + 42.27) * 9.80665, 1e-15, "static tyre load");
    ds_road_holding rh;
    assert_int_equal(ds_ride_road_holding(tyre, ch->n, ch->rate, i0, ss.tyre_load[0], &rh, NULL), DS_OK);
    double c = 2113.62;
    ds_ride_spectral sr;
    assert_int_equal(ds_ride_spectral_route(&m, &c, l, DS_WEIGHTING_WK, 0, &sr, NULL), DS_OK);
    ds_check_rel(rms, sr.body_acc_rms, SPECTRAL_RTOL, "body acceleration RMS, simulated vs spectral");
    ds_check_rel(cf.aw, sr.aw, SPECTRAL_RTOL, "a_w, simulated vs spectral");
    ds_check_rel(rh.dlc, sr.dlc[0], SPECTRAL_RTOL, "DLC, simulated vs spectral");
    double tr;
    ds_ride_rms_range(ds_channels_get(ch, "travel"), ch->n, i0, &tr, NULL, NULL);
    ds_check_rel(tr, sr.travel_rms[0], SPECTRAL_RTOL, "travel RMS, simulated vs spectral");
    /* The weighting matters: a_w is below the raw RMS on this car (most power near the 1 Hz body mode, where
     * |Wk| ~ 0.48, and near wheel hop, where |Wk| ~ 0.9). */
    assert_true(cf.aw < 0.9 * rms);
    ds_channels_free(ch);
    ds_road_lines_free(l);
}

static void test_sine_closed_forms(void **state)
{
    (void)state;
    /* a = B sin(2 pi f t) at f = 5 Hz: after weighting it is |W(5)| B sin(...) in steady state; the figures
     * over whole periods: a_w = |W| B / sqrt 2, VDV = |W| B (3 T / 8)^(1/4), MTVV = a_w, crest = sqrt 2. */
    const double rate = 1000.0, f = 5.0, B = 1.3;
    const size_t n = 60000;
    double *a = malloc(n * sizeof *a);
    for (size_t i = 0; i < n; i++) {
        a[i] = B * sin(2.0 * M_PI * f * (double)i / rate);
    }
    const size_t i0 = 20000; /* 20 s: the 0.4 Hz high pass has rung out */
    ds_comfort cf;
    assert_int_equal(ds_ride_comfort(DS_WEIGHTING_WK, a, n, rate, i0, &cf, NULL, NULL), DS_OK);
    const double Bw = ds_weighting_mag(DS_WEIGHTING_WK, f) * B;
    const double T = (double)(n - i0) / rate;
    /* The tail of the record is the filter's ring-out of a truncated sine (the padded convolution), within
     * 1e-6 of the steady state over the window; a sampled sine's sums are exact over whole periods. */
    ds_check_rel(cf.aw, Bw / sqrt(2.0), 1e-5, "a_w of a sine");
    ds_check_rel(cf.vdv, Bw * pow(3.0 * T / 8.0, 0.25), 1e-5, "VDV of a sine");
    ds_check_rel(cf.mtvv, Bw / sqrt(2.0), 1e-4, "MTVV of a sine");
    ds_check_rel(cf.crest, sqrt(2.0), 1e-4, "crest factor of a sine");
    free(a);
}

static void test_road_holding_known_signal(void **state)
{
    (void)state;
    /* f = 1.5 S0 sin: load dips below zero where sin < -2/3, a share of acos(2/3)/pi... of each period:
     * time with sin(x) < -2/3 per period = (pi - 2 asin(2/3)) / (2 pi). */
    const double rate = 10000.0, S0 = 1000.0;
    const size_t n = 100000; /* 10 s, 10 periods of 1 Hz */
    double *f = malloc(n * sizeof *f);
    for (size_t i = 0; i < n; i++) {
        f[i] = 1.5 * S0 * sin(2.0 * M_PI * (double)i / rate);
    }
    ds_road_holding rh;
    assert_int_equal(ds_ride_road_holding(f, n, rate, 0, S0, &rh, NULL), DS_OK);
    ds_check_rel(rh.dlc, 1.5 / sqrt(2.0), 1e-9, "DLC of a sine");
    ds_check_rel(rh.min_load, -0.5 * S0, 1e-6, "minimum load");
    assert_int_equal(rh.lift_offs, 10);
    ds_check_rel(rh.share_off, (M_PI - 2.0 * asin(2.0 / 3.0)) / (2.0 * M_PI), 1e-3, "unloaded share");
    ds_error err;
    assert_int_equal(ds_ride_road_holding(f, n, rate, 0, 0.0, &rh, &err), DS_EINVAL);
    assert_string_equal(err.param, "static_load");
    assert_int_equal(ds_ride_road_holding(f, n, rate, n - 1, S0, &rh, &err), DS_EINVAL);
    assert_string_equal(err.param, "i0");
    free(f);
}

static void test_comfort_bands(void **state)
{
    (void)state;
    assert_string_equal(ds_ride_comfort_band(0.2), "not uncomfortable");
    assert_string_equal(ds_ride_comfort_band(0.4), "a little uncomfortable");
    assert_string_equal(ds_ride_comfort_band(0.55), "a little uncomfortable to fairly uncomfortable");
    assert_string_equal(ds_ride_comfort_band(0.9), "fairly uncomfortable to uncomfortable");
    assert_string_equal(ds_ride_comfort_band(3.0), "extremely uncomfortable");
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spectral_route_matches_simulation),
        cmocka_unit_test(test_sine_closed_forms),
        cmocka_unit_test(test_road_holding_known_signal),
        cmocka_unit_test(test_comfort_bands),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
