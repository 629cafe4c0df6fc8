/* test_bandrms.c: frequency-sector analysis against independent truths: a constant-amplitude sweep's
 * RMS A/sqrt(2), brute-force per-sample band selection, closed-form band means of |H|, and knee
 * crossings of a sine whose crossing instants are known in closed form and checked on the samples.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/bandrms.h>
#include <dampspec/damper.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>

#include "ds_check.h"

#define PI 3.14159265358979323846

/* Build with -DDS_SEE_FAIL=1 to move every expectation by twice its tolerance (each check must fail). */
#ifndef DS_SEE_FAIL
#define DS_SEE_FAIL 0
#endif
#define MOVE(tol) (DS_SEE_FAIL * 2.0 * (tol))

/* Same samples summed in the same order by two selections: equal up to rounding of the sum. */
static const double TOL_SAME_SUM = 1e-12;
/* Fractions of one integer count: exact up to one rounding per division. */
static const double TOL_FRACTIONS = 1e-14;

static ds_road make_sweep(double f0, double f1, double T, ds_sweep_law law, ds_amplitude_law alaw, double a)
{
    ds_road r;
    ds_error err;
    assert_int_equal(ds_road_sweep(&r, f0, f1, T, law, alaw, a, &err), DS_OK);
    return r;
}

static void default_bands_are_the_thesis_sectors_and_parse_back(void **state)
{
    (void)state;
    ds_bands def, parsed;
    ds_bandrms_default_bands(&def);
    assert_int_equal(ds_bandrms_parse("0:1,1:3,3:8,8:15", &parsed, NULL), DS_OK);
    assert_int_equal(def.n, 4);
    assert_int_equal(parsed.n, 4);
    for (size_t b = 0; b < 4; b++) {
        ds_check_rel(parsed.band[b].lo_hz, def.band[b].lo_hz, 0.0, "lo of band %zu", b);
        ds_check_rel(parsed.band[b].hi_hz, def.band[b].hi_hz, 0.0, "hi of band %zu", b);
    }
    ds_check_rel(def.band[3].hi_hz, 15.0, 0.0, "wheel-hop sector ends at 15 Hz");
    assert_int_equal(ds_bandrms_parse(" 2.5 : 8 , 0.1:1.3 ", &parsed, NULL), DS_OK);
    char buf[64];
    ds_bandrms_format_band(&parsed.band[0], buf, sizeof buf);
    assert_string_equal(buf, "2.5:8");
    ds_bandrms_format_band(&parsed.band[1], buf, sizeof buf);
    assert_string_equal(buf, "0.1:1.3");
}

static void expect_parse_error(const char *text, ds_status code)
{
    ds_bands bands;
    ds_bandrms_default_bands(&bands);
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_bandrms_parse(text, &bands, &err), code);
    assert_string_equal(err.param, "bands");
    assert_non_null(strstr(err.msg, "bands"));
    assert_int_equal(bands.n, 4); /* untouched */
}

static void parse_rejects_empty_overlapping_and_malformed_bands(void **state)
{
    (void)state;
    expect_parse_error("3:1", DS_EINVAL);
    expect_parse_error("2:2", DS_EINVAL);
    expect_parse_error("-1:2", DS_EINVAL);
    expect_parse_error("0:2,1:3", DS_EINVAL);
    expect_parse_error("1:3,0:1.5", DS_EINVAL);
    expect_parse_error("0:1;1:3", DS_EPARSE);
    expect_parse_error("0-1", DS_EPARSE);
    expect_parse_error("", DS_EPARSE);
    expect_parse_error("0:1,", DS_EPARSE);
    expect_parse_error("0:inf", DS_EINVAL);
    ds_bands ok;
    assert_int_equal(ds_bandrms_parse("8:15,0:1", &ok, NULL), DS_OK); /* any order, touching is fine */
    assert_int_equal(ds_bandrms_parse("0:1,1:3", &ok, NULL), DS_OK);
}

static void check_rejects_bands_above_nyquist_or_outside_the_sweep(void **state)
{
    (void)state;
    ds_bands b;
    ds_error err;
    assert_int_equal(ds_bandrms_parse("0:1,1:3,3:8,8:15", &b, NULL), DS_OK);
    assert_int_equal(ds_bandrms_check(&b, 500.0, 0.1, 20.0, &err), DS_OK);
    assert_int_equal(ds_bandrms_check(&b, 12.0, 0.1, 20.0, &err), DS_EINVAL);
    assert_string_equal(err.param, "bands");
    assert_non_null(strstr(err.msg, "Nyquist"));
    ds_check_rel(err.value, 15.0, 0.0, "offending edge");
    assert_int_equal(ds_bandrms_check(&b, 500.0, 1.0, 20.0, &err), DS_EINVAL); /* 0:1 ends where the sweep starts */
    assert_non_null(strstr(err.msg, "outside the sweep"));
    assert_int_equal(ds_bandrms_check(&b, 500.0, 0.0, INFINITY, &err), DS_OK);
}

static void time_rms_of_a_constant_amplitude_sweep_is_amplitude_over_sqrt2(void **state)
{
    (void)state;
    const double a = 0.0173, rate = 1000.0, T = 200.0, f0 = 0.1, f1 = 20.0;
    ds_road r = make_sweep(f0, f1, T, DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT, a);
    size_t n = (size_t)(T * rate) + 10001; /* plus a 10 s tail, which must belong to no band */
    double *x = malloc(sizeof(double) * n);
    for (size_t i = 0; i < n; i++) {
        ds_road_jet j;
        ds_road_eval(&r, (double)i / rate, &j);
        x[i] = j.y;
    }
    ds_bands b;
    ds_bandrms_default_bands(&b);
    double rms[4];
    assert_int_equal(ds_bandrms_time(&r, rate, x, n, &b, rms, 4, NULL), DS_OK);
    for (size_t k = 0; k < 4; k++) {
        /* Over a band the sweep makes C = (hi - lo) T / ln(f1/f0) cycles (lo clipped to f0); the mean of
         * sin^2 over a whole number of cycles is 1/2, the part cycle left over shifts the mean square by at
         * most 1/(2 pi C) relative, so the RMS by half that. */
        double lo = fmax(b.band[k].lo_hz, f0), hi = b.band[k].hi_hz;
        double cycles = (hi - lo) * T / log(f1 / f0);
        double tol = 1.0 / (4.0 * PI * cycles);
        ds_check_rel(rms[k], a / sqrt(2.0) * (1.0 + MOVE(tol)), tol, "time RMS in band %zu (%g cycles)", k, cycles);
    }
    free(x);
}

/* Brute force: every sample's own sweep frequency decides its band (no bisection). */
static void brute_force_rms(const ds_road *r, double rate, const double x[], size_t n, const ds_band *band, double *rms,
                            size_t *count)
{
    double ss = 0.0;
    size_t c = 0;
    for (size_t i = 0; i < n; i++) {
        double f = ds_road_frequency(r, (double)i / rate);
        if (f >= band->lo_hz && f < band->hi_hz) {
            ss += x[i] * x[i];
            c++;
        }
    }
    *rms = c > 0 ? sqrt(ss / (double)c) : NAN;
    *count = c;
}

static void time_rms_selects_exactly_the_samples_whose_sweep_frequency_is_in_band(void **state)
{
    (void)state;
    const double rate = 731.0;
    ds_road roads[2] = {make_sweep(0.37, 17.0, 43.9, DS_SWEEP_LINEAR, DS_AMPLITUDE_VELOCITY, 0.1),
                        make_sweep(0.37, 17.0, 43.9, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.1)};
    size_t n = (size_t)(50.0 * rate);
    double *x = malloc(sizeof(double) * n);
    ds_bands b;
    assert_int_equal(ds_bandrms_parse("0:1,1:3,3.3:8,8:15,16.9:40", &b, NULL), DS_OK);
    for (size_t q = 0; q < 2; q++) {
        for (size_t i = 0; i < n; i++) {
            ds_road_jet j;
            ds_road_eval(&roads[q], (double)i / rate, &j);
            x[i] = j.ydot + 0.01 * sin(0.37 * (double)i); /* something not constant in band */
        }
        double rms[5];
        assert_int_equal(ds_bandrms_time(&roads[q], rate, x, n, &b, rms, 5, NULL), DS_OK);
        for (size_t k = 0; k < 5; k++) {
            double expect;
            size_t c;
            brute_force_rms(&roads[q], rate, x, n, &b.band[k], &expect, &c);
            assert_true(c > 0);
            ds_check_rel(rms[k], expect * (1.0 + MOVE(TOL_SAME_SUM)), TOL_SAME_SUM, "road %zu band %zu", q, k);
        }
    }
    free(x);
}

static void spectral_rms_of_a_linear_magnitude_matches_its_integral_mean(void **state)
{
    (void)state;
    /* mag(f) = 3.1 f + 0.4 on bins every df from 0: over [lo, hi) the mean of mag^2 tends to the integral
     * mean (1/(hi - lo)) int mag^2 df; with bins starting at lo the midpoint error is O(df) relative. */
    const double df = 1e-4;
    const size_t nb = 200001;
    double *f = malloc(sizeof(double) * nb), *mag = malloc(sizeof(double) * nb);
    for (size_t k = 0; k < nb; k++) {
        f[k] = (double)k * df;
        mag[k] = 3.1 * f[k] + 0.4;
    }
    ds_bands b;
    assert_int_equal(ds_bandrms_parse("0:1,1:3,3:8,8:15,30:40", &b, NULL), DS_OK);
    double rms[5];
    assert_int_equal(ds_bandrms_spectral(f, mag, nb, &b, rms, 5, NULL), DS_OK);
    for (size_t k = 0; k < 4; k++) {
        double lo = b.band[k].lo_hz, hi = b.band[k].hi_hz;
        /* int (3.1 f + 0.4)^2 df = ((3.1 f + 0.4)^3) / (3 * 3.1) */
        double ms = (pow(3.1 * hi + 0.4, 3) - pow(3.1 * lo + 0.4, 3)) / (3.0 * 3.1 * (hi - lo));
        double tol = 3.0 * df / (hi - lo) + 1e-12; /* one bin's share of the band, with margin */
        ds_check_rel(rms[k], sqrt(ms) * (1.0 + MOVE(tol)), tol, "spectral RMS of band %zu", k);
    }
    assert_true(isnan(rms[4])); /* no bin in 30:40 */
    free(f);
    free(mag);
}

static void peaks_find_the_largest_bin_of_each_band(void **state)
{
    (void)state;
    const size_t nb = 4000;
    double *f = malloc(sizeof(double) * nb), *mag = malloc(sizeof(double) * nb);
    for (size_t k = 0; k < nb; k++) {
        f[k] = 0.005 * (double)k;
        /* two resonances, body near 1.23 Hz, wheel hop near 11.7 Hz */
        mag[k] = 1.7 / (1.0 + pow((f[k] - 1.23) / 0.3, 2)) + 0.4 / (1.0 + pow((f[k] - 11.7) / 1.1, 2));
    }
    mag[3] = NAN; /* skipped */
    ds_bands b;
    ds_bandrms_default_bands(&b);
    ds_band_peak p[4];
    assert_int_equal(ds_bandrms_peaks(f, mag, nb, &b, p, 4, NULL), DS_OK);
    ds_check_abs(p[1].f_hz, 1.23 + MOVE(0.0025), 0.0025, "body peak frequency within half a bin");
    ds_check_abs(p[3].f_hz, 11.7 + MOVE(0.0025), 0.0025, "wheel peak frequency within half a bin");
    for (size_t k = 0; k < 4; k++) {
        double best = -1.0;
        for (size_t j = 0; j < nb; j++) {
            if (f[j] >= b.band[k].lo_hz && f[j] < b.band[k].hi_hz && !isnan(mag[j]) && mag[j] > best) {
                best = mag[j];
            }
        }
        ds_check_rel(p[k].mag, best, 0.0, "peak of band %zu is its largest bin", k);
    }
    free(f);
    free(mag);
}

static ds_damper knee_damper(void)
{
    ds_damper d;
    ds_damper_side rebound = {3000.0, 1200.0, 0.1}, compression = {1500.0, 600.0, 0.07};
    assert_int_equal(ds_damper_knee(&d, &rebound, &compression, NULL), DS_OK);
    return d;
}

static void region_fractions_add_to_one_and_match_brute_force_counting(void **state)
{
    (void)state;
    const double rate = 1000.0, T = 60.0;
    ds_road r = make_sweep(0.5, 15.0, T, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.1);
    ds_damper d = knee_damper();
    size_t n = (size_t)(T * rate) + 5000;
    double *v = malloc(sizeof(double) * n);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / rate;
        ds_road_jet j;
        ds_road_eval(&r, t, &j);
        v[i] = 2.3 * j.ydot * (0.4 + t / T) + 0.013; /* growing amplitude, asymmetric offset */
    }
    ds_bands b;
    ds_bandrms_default_bands(&b);
    ds_band_regions reg[4];
    assert_int_equal(ds_bandrms_regions(&r, rate, v, n, &d, &b, reg, 4, NULL), DS_OK);
    for (size_t k = 0; k < 4; k++) {
        size_t count[DS_REGION_COUNT] = {0}, total = 0;
        for (size_t i = 0; i < n; i++) {
            double f = ds_road_frequency(&r, (double)i / rate);
            if (f >= b.band[k].lo_hz && f < b.band[k].hi_hz) {
                count[ds_damper_region(&d, v[i])]++;
                total++;
            }
        }
        assert_int_equal(reg[k].samples, total);
        double sum = 0.0;
        for (size_t q = 0; q < DS_REGION_COUNT; q++) {
            sum += reg[k].fraction[q];
            ds_check_abs(reg[k].fraction[q], (double)count[q] / (double)total + MOVE(TOL_FRACTIONS), TOL_FRACTIONS,
                         "band %zu region %s", k, ds_region_name((ds_region)q));
        }
        ds_check_abs(sum, 1.0 + MOVE(4 * TOL_FRACTIONS), 4 * TOL_FRACTIONS, "fractions of band %zu add to 1", k);
    }
    /* the low band sees mostly low speed, the wheel-hop band all four regions */
    assert_true(reg[0].fraction[DS_REGION_HS_REBOUND] < reg[3].fraction[DS_REGION_HS_REBOUND]);
    assert_true(reg[3].fraction[DS_REGION_HS_COMPRESSION] > 0.0);
    free(v);
}

static void knee_crossings_of_a_sine_are_at_the_closed_form_instants(void **state)
{
    (void)state;
    const double rate = 1000.0, fr = 2.3, V = 0.25, w = 2.0 * PI * fr;
    const size_t n = 2000; /* 0 .. 1.999 s: 4.6 periods */
    ds_damper d = knee_damper();
    double kr = d.knee_rebound, kc = d.knee_compression;
    double *v = malloc(sizeof(double) * n);
    for (size_t i = 0; i < n; i++) {
        v[i] = V * sin(w * (double)i / rate);
    }
    ds_knee_crossing c[64];
    size_t count = 0;
    double t_leave = 0.0;
    assert_int_equal(ds_bandrms_knee_crossings(NULL, rate, v, n, &d, c, 64, &count, &t_leave, NULL), DS_OK);
    /* Closed form per period m: rebound in at (asin(kr/V) + 2 pi m)/w, out at (pi - asin(kr/V) + 2 pi m)/w;
     * compression in at (pi + asin(-kc/V) + 2 pi m)/w, out at (2 pi - asin(-kc/V) + 2 pi m)/w. */
    double ar = asin(kr / V), ac = asin(-kc / V);
    double phases[4] = {ar, PI - ar, PI + ac, 2.0 * PI - ac};
    ds_knee_side sides[4] = {DS_KNEE_REBOUND, DS_KNEE_REBOUND, DS_KNEE_COMPRESSION, DS_KNEE_COMPRESSION};
    int entering[4] = {1, 0, 1, 0};
    double t_end = (double)(n - 1) / rate;
    size_t j = 0;
    for (int m = 0; m < 10; m++) {
        for (size_t q = 0; q < 4; q++) {
            double t = (phases[q] + 2.0 * PI * m) / w;
            if (t > t_end) {
                continue;
            }
            assert_true(j < count);
            /* Linear interpolation of a sine between samples dt apart misplaces the crossing by at most
             * dt^2 |v''| / (8 |v'|) = dt^2 w |tan(phase)| / 8. */
            double dt = 1.0 / rate, tol = dt * dt * w * fabs(tan(phases[q])) / 8.0 + 1e-12;
            ds_check_abs(c[j].t, t + MOVE(tol), tol, "crossing %zu", j);
            assert_int_equal(c[j].side, sides[q]);
            assert_int_equal(c[j].entering, entering[q]);
            assert_true(isnan(c[j].f_hz));
            j++;
        }
    }
    assert_int_equal(count, j);
    ds_check_rel(t_leave, c[0].t, 0.0, "leaves low speed at the first crossing");
    /* Against the channel itself: the two samples around each instant straddle the knee and the line
     * through them meets it at that instant. */
    for (size_t k = 0; k < count; k++) {
        double knee = c[k].side == DS_KNEE_REBOUND ? kr : kc;
        size_t i = (size_t)floor(c[k].t * rate);
        assert_true((v[i] - knee) * (v[i + 1] - knee) <= 0.0);
        double t_line = ((double)i + (knee - v[i]) / (v[i + 1] - v[i])) / rate;
        ds_check_abs(c[k].t, t_line + MOVE(1e-12), 1e-12, "crossing %zu on the samples", k);
    }
    /* a small cap still reports the total */
    size_t count2 = 0;
    assert_int_equal(ds_bandrms_knee_crossings(NULL, rate, v, n, &d, c, 2, &count2, NULL, NULL), DS_OK);
    assert_int_equal(count2, count);
    free(v);
}

static void knee_crossings_carry_the_sweep_frequency_and_linear_dampers_have_none(void **state)
{
    (void)state;
    const double rate = 1000.0, T = 20.0;
    ds_road r = make_sweep(0.5, 15.0, T, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.2);
    size_t n = (size_t)(T * rate) + 2000;
    double *v = malloc(sizeof(double) * n);
    for (size_t i = 0; i < n; i++) {
        ds_road_jet j;
        ds_road_eval(&r, (double)i / rate, &j);
        v[i] = j.ydot;
    }
    ds_damper d = knee_damper();
    size_t count = 0;
    double t_leave;
    ds_knee_crossing c[4];
    assert_int_equal(ds_bandrms_knee_crossings(&r, rate, v, n, &d, c, 4, &count, &t_leave, NULL), DS_OK);
    assert_true(count > 4);
    for (size_t k = 0; k < 4; k++) {
        ds_check_rel(c[k].f_hz, ds_road_frequency(&r, c[k].t), 0.0, "crossing %zu frequency", k);
    }
    /* a constant-velocity sweep starts at ydot(0) = V = 0.2 m/s, already beyond the 0.1 m/s rebound knee */
    ds_check_abs(v[0], 0.2, 1e-12, "initial velocity");
    ds_check_abs(t_leave, 0.0 + MOVE(1e-12), 1e-12, "high speed from the first sample");
    ds_damper lin;
    assert_int_equal(ds_damper_linear(&lin, 2113.62, NULL), DS_OK);
    assert_int_equal(ds_bandrms_knee_crossings(&r, rate, v, n, &lin, c, 4, &count, &t_leave, NULL), DS_OK);
    assert_int_equal(count, 0);
    assert_true(isnan(t_leave));
    free(v);
}

static void knee_crossings_of_a_simulated_knee_run_are_on_its_damper_velocity_channel(void **state)
{
    (void)state;
    /* The non-linear car of the benchmark on a shorter sweep: the crossings must be where the recorded
     * damper_velocity passes the knees, and together with the sign changes of v (the rebound/compression
     * switch) they account for the breakpoint crossings the simulator located, except pairs that fall
     * between two samples (a brief excursion past a knee), which a sampled channel cannot show. */
    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER2);
    ds_model model;
    ds_damper d;
    ds_damper_side rebound = {3000.0, 1200.0, 0.1}, compression = {1500.0, 600.0, 0.1};
    ds_road r = make_sweep(0.5, 15.0, 40.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3);
    ds_error err;
    assert_int_equal(ds_model_build(&model, &veh, &err), DS_OK);
    assert_int_equal(ds_damper_knee(&d, &rebound, &compression, &err), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 45.0;
    ds_sim *sim = ds_sim_alloc(&model, &d, 1, &r, &opt, &err);
    assert_non_null(sim);
    ds_channels *ch = NULL;
    assert_int_equal(ds_sim_run(sim, &ch, &err), DS_OK);
    ds_sim_stats stats;
    ds_sim_get_stats(sim, &stats);
    ds_sim_free(sim);
    const double *v = ds_channels_get(ch, "damper_velocity");
    assert_non_null(v);
    size_t n = ch->n, count = 0;
    double t_leave;
    assert_int_equal(ds_bandrms_knee_crossings(&r, ch->rate, v, n, &d, NULL, 0, &count, NULL, &err), DS_OK);
    ds_knee_crossing *c = malloc(sizeof(ds_knee_crossing) * count);
    assert_int_equal(ds_bandrms_knee_crossings(&r, ch->rate, v, n, &d, c, count, &count, &t_leave, &err), DS_OK);
    assert_true(count > 100);
    size_t sign_changes = 0;
    for (size_t i = 0; i + 1 < n; i++) {
        /* the run starts at rest on the v = 0 breakpoint: leaving it is not a crossing */
        sign_changes += (i > 0 || v[0] != 0.0) && ((v[i] >= 0.0) != (v[i + 1] >= 0.0));
    }
    for (size_t k = 0; k < count; k++) {
        double knee = c[k].side == DS_KNEE_REBOUND ? d.knee_rebound : d.knee_compression;
        size_t i = (size_t)floor(c[k].t * ch->rate);
        assert_true(i + 1 < n);
        assert_true((v[i] - knee) * (v[i + 1] - knee) <= 0.0);
        ds_check_abs(c[k].t, ((double)i + (knee - v[i]) / (v[i + 1] - v[i])) / ch->rate + MOVE(1e-12), 1e-12,
                     "crossing %zu on the channel", k);
        assert_true(k == 0 || c[k].t >= c[k - 1].t);
        ds_check_rel(c[k].f_hz, ds_road_frequency(&r, c[k].t), 0.0, "crossing %zu frequency", k);
        /* entering high speed means the next sample lies beyond the knee */
        int beyond = c[k].side == DS_KNEE_REBOUND ? v[i + 1] >= knee : v[i + 1] < knee;
        assert_int_equal(c[k].entering, beyond);
    }
    ds_check_rel(t_leave, c[0].t, 0.0, "first crossing leaves low speed");
    /* Margin: the simulator may see excursions within one sample (2 crossings each); 1 % of the total. */
    double located = (double)stats.crossings, seen = (double)(count + sign_changes);
    print_message("knee crossings %zu + sign changes %zu = %.0f; simulator located %zu breakpoint crossings\n", count,
                  sign_changes, seen, stats.crossings);
    assert_true(seen <= located);
    ds_check_abs(seen, located + MOVE(0.01 * located), 0.01 * located, "crossings seen vs located");
    free(c);
    ds_channels_free(ch);
}

static void band_functions_reject_bad_runs_naming_the_parameter(void **state)
{
    (void)state;
    double x[100] = {0};
    double rms[4] = {7.0, 7.0, 7.0, 7.0};
    ds_bands b;
    ds_bandrms_default_bands(&b);
    ds_road step;
    assert_int_equal(ds_road_step(&step, 0.05, 0.0, NULL), DS_OK);
    ds_road r = make_sweep(0.5, 15.0, 0.1, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.2);
    ds_error err;
    assert_int_equal(ds_bandrms_time(&step, 1000.0, x, 100, &b, rms, 4, &err), DS_EINVAL);
    assert_string_equal(err.param, "road");
    assert_int_equal(ds_bandrms_time(&r, 0.0, x, 100, &b, rms, 4, &err), DS_EINVAL);
    assert_string_equal(err.param, "rate");
    assert_int_equal(ds_bandrms_time(&r, 1000.0, x, 100, &b, rms, 3, &err), DS_EBADLEN);
    ds_check_rel(rms[0], 7.0, 0.0, "untouched on failure");
    ds_damper d = knee_damper();
    ds_band_regions reg[4];
    x[50] = NAN;
    assert_int_equal(ds_bandrms_regions(&r, 1000.0, x, 100, &d, &b, reg, 4, &err), DS_EINVAL);
    assert_string_equal(err.param, "velocity");
    size_t count = 99;
    assert_int_equal(ds_bandrms_knee_crossings(&r, 1000.0, x, 100, &d, NULL, 0, &count, NULL, &err), DS_EINVAL);
    assert_string_equal(err.param, "velocity");
    assert_int_equal(count, 99);
    assert_int_equal(ds_bandrms_knee_crossings(&r, -1.0, x, 100, &d, NULL, 0, &count, NULL, &err), DS_EINVAL);
    assert_string_equal(err.param, "rate");
    ds_band_peak p[3];
    assert_int_equal(ds_bandrms_peaks(x, x, 100, &b, p, 3, &err), DS_EBADLEN);
    assert_int_equal(ds_bandrms_spectral(x, x, 100, &b, rms, 5, &err), DS_EBADLEN);
    assert_string_equal(ds_knee_side_name(DS_KNEE_COMPRESSION), "compression");
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(default_bands_are_the_thesis_sectors_and_parse_back),
        cmocka_unit_test(parse_rejects_empty_overlapping_and_malformed_bands),
        cmocka_unit_test(check_rejects_bands_above_nyquist_or_outside_the_sweep),
        cmocka_unit_test(time_rms_of_a_constant_amplitude_sweep_is_amplitude_over_sqrt2),
        cmocka_unit_test(time_rms_selects_exactly_the_samples_whose_sweep_frequency_is_in_band),
        cmocka_unit_test(spectral_rms_of_a_linear_magnitude_matches_its_integral_mean),
        cmocka_unit_test(peaks_find_the_largest_bin_of_each_band),
        cmocka_unit_test(region_fractions_add_to_one_and_match_brute_force_counting),
        cmocka_unit_test(knee_crossings_of_a_sine_are_at_the_closed_form_instants),
        cmocka_unit_test(knee_crossings_carry_the_sweep_frequency_and_linear_dampers_have_none),
        cmocka_unit_test(knee_crossings_of_a_simulated_knee_run_are_on_its_damper_velocity_channel),
        cmocka_unit_test(band_functions_reject_bad_runs_naming_the_parameter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
