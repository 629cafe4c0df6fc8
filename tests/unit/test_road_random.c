/* test_road_random.c: ISO 8608 random roads, bumps and potholes. A class-C road at 20 m/s, sampled and
 * analysed by Welch's method (ds_spectral_psd), has the target PSD within 10 % in every octave band of its
 * range; the band variance equals the closed-form integral; the same seed gives the same road (pinned values:
 * GSL's MT19937 is the same on every machine) and another seed another road; the jets are the derivatives of
 * the height (central differences); coherent tracks follow the isotropic model; bump and pothole closed forms
 * and events; the class table and every error path.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/road.h>
#include <dampspec/spectral.h>

#include "ds_check.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define SPEED 20.0
#define RATE 200.0
#define DURATION 1200.0 /* s: 24 km, 23 Welch segments of 102.4 s (resolution 0.0098 Hz, 22 bins in the lowest octave) */
#define NFFT 16384
/* The bar for the octave bands: Welch leakage at the band edges (the PSD is cut to zero outside the
 * road's band) and the segments' finite averaging; measured worst band 3.3 %. */
#define OCTAVE_RTOL 0.10

static ds_road_lines *class_c(unsigned long seed, ds_track_mode tracks)
{
    double gd0;
    assert_int_equal(ds_iso8608_class_gd0("C", &gd0, NULL), DS_OK);
    ds_road_lines *l = NULL;
    assert_int_equal(ds_road_lines_alloc(gd0, 2.0, 0.011, 2.83, SPEED, 2.0, 64, seed, tracks, 1.4, &l, NULL), DS_OK);
    return l;
}

static void test_class_table(void **state)
{
    (void)state;
    double g;
    assert_int_equal(ds_iso8608_class_gd0("A", &g, NULL), DS_OK);
    ds_check_rel(g, 16e-6, 1e-15, "class A");
    assert_int_equal(ds_iso8608_class_gd0("c", &g, NULL), DS_OK);
    ds_check_rel(g, 256e-6, 1e-15, "class C");
    assert_int_equal(ds_iso8608_class_gd0("H", &g, NULL), DS_OK);
    ds_check_rel(g, 262144e-6, 1e-15, "class H");
    ds_error err;
    assert_int_equal(ds_iso8608_class_gd0("I", &g, &err), DS_EINVAL);
    assert_string_equal(err.param, "class");
    assert_int_equal(ds_iso8608_class_gd0("CC", &g, &err), DS_EINVAL);
}

static void test_octave_bands_welch(void **state)
{
    (void)state;
    ds_road_lines *l = class_c(7, DS_TRACKS_IDENTICAL);
    ds_road r;
    assert_int_equal(ds_road_random(&r, l, NULL), DS_OK);
    const size_t n = (size_t)(DURATION * RATE) + 1;
    double *y = malloc(n * sizeof *y);
    assert_non_null(y);
    double var_lines = 0.0;
    for (size_t k = 0; k < l->n; k++) {
        var_lines += 0.5 * l->amp[k] * l->amp[k];
    }
    /* The lines carry the band's variance exactly: Gd0 n0^2 (1/n_lo - 1/n_hi) for w = 2. */
    ds_check_rel(var_lines, l->gd0 * 0.01 * (1.0 / 0.011 - 1.0 / 2.83), 1e-12, "variance of the lines");
    for (size_t i = 0; i < n; i++) {
        ds_road_jet j;
        ds_road_eval(&r, (double)i / RATE, &j);
        y[i] = j.y;
    }
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.method = DS_SPECTRAL_WELCH;
    opt.rate = RATE;
    opt.nfft = NFFT;
    ds_spectral *sp = ds_spectral_alloc(n, &opt, NULL);
    assert_non_null(sp);
    size_t nb = ds_spectral_bins(sp);
    double *f = malloc(nb * sizeof *f), *psd = malloc(nb * sizeof *psd);
    assert_int_equal(ds_spectral_frequencies(sp, f, nb, NULL), DS_OK);
    assert_int_equal(ds_spectral_psd(sp, y, n, psd, nb, NULL), DS_OK);
    const double df = RATE / NFFT;
    /* Octaves n_lo 2^k .. n_lo 2^(k+1) in cycles/m, 8 of them up to 2.816 (the band ends at 2.83). */
    for (int k = 0; k < 8; k++) {
        const double a = 0.011 * pow(2.0, k) * SPEED, b = 0.011 * pow(2.0, k + 1) * SPEED;
        double welch = 0.0;
        for (size_t i = 0; i < nb; i++) {
            /* Bins of width df centred on f[i], the part inside [a, b]. */
            double lo = fmax(f[i] - 0.5 * df, a), hi = fmin(f[i] + 0.5 * df, b);
            if (hi > lo) {
                welch += psd[i] * (hi - lo);
            }
        }
        /* Target: int_a^b Gd(f/V)/V df = Gd0 n0^2 V (1/a - 1/b) for w = 2 (f in Hz). */
        const double target = l->gd0 * 0.01 * SPEED * (1.0 / a - 1.0 / b);
        ds_check_rel(welch, target, OCTAVE_RTOL, "octave %d (%.3g-%.3g Hz) power", k, a, b);
    }
    free(f);
    free(psd);
    ds_spectral_free(sp);
    free(y);
    ds_road_lines_free(l);
}

static void test_same_seed_same_road(void **state)
{
    (void)state;
    ds_road_lines *a = class_c(42, DS_TRACKS_INDEPENDENT), *b = class_c(42, DS_TRACKS_INDEPENDENT);
    ds_road_lines *c = class_c(43, DS_TRACKS_INDEPENDENT);
    assert_int_equal(a->n, 513); /* ceil(64 log2(2.83 / 0.011)) */
    for (size_t k = 0; k < a->n; k++) {
        assert_true(a->n_cyc[k] == b->n_cyc[k] && a->phase[k] == b->phase[k] && a->phase2[k] == b->phase2[k]);
    }
    assert_true(a->phase[0] != c->phase[0]);
    /* Pinned: the first line's phase is 2 pi x the second output of MT19937 seeded 42 (init_genrand, 32-bit
     * outputs / 2^32), 0.7965429842006415 from the reference algorithm written out separately in Python; the
     * generator is specified bit for bit, so the road is the same on every machine up to libm's rounding. */
    ds_check_rel(a->phase[0], 2.0 * M_PI * 0.7965429842006415, 1e-15, "first phase, seed 42");
    ds_road r;
    assert_int_equal(ds_road_random(&r, a, NULL), DS_OK);
    ds_road_jet j;
    ds_road_eval(&r, 10.0, &j);
    /* Regression pin of this implementation (a change of generator, draw order or line layout shows here). */
    ds_check_rel(j.y, -0.0054201527793497619, 1e-9, "road height at 10 s, seed 42");
    ds_road_lines_free(a);
    ds_road_lines_free(b);
    ds_road_lines_free(c);
}

static void test_jets_are_derivatives(void **state)
{
    (void)state;
    ds_road_lines *l = class_c(3, DS_TRACKS_IDENTICAL);
    ds_road r;
    assert_int_equal(ds_road_random(&r, l, NULL), DS_OK);
    const double h = 1e-4;
    const double ts[] = {0.7, 1.9, 5.3}; /* inside the fade-in and after it */
    for (size_t q = 0; q < 3; q++) {
        ds_road_jet jm, j0, jp;
        ds_road_eval(&r, ts[q] - h, &jm);
        ds_road_eval(&r, ts[q], &j0);
        ds_road_eval(&r, ts[q] + h, &jp);
        /* Central differences, O(h^2): (omega_max h)^2 / 6 ~ 2e-3 at 56 Hz; checked against the rate scale. */
        ds_check_abs((jp.y - jm.y) / (2 * h), j0.ydot, 1e-3 * 2.0, "ydot at %g s", ts[q]);
        ds_check_abs((jp.ydot - jm.ydot) / (2 * h), j0.yddot, 1e-3 * 500.0, "yddot at %g s", ts[q]);
    }
    ds_road_jet j;
    ds_road_eval(&r, 0.0, &j);
    assert_true(j.y == 0.0 && j.ydot == 0.0); /* faded in from rest */
    double ev[4];
    assert_int_equal(ds_road_events(&r, -1.0, 10.0, ev, 4), 2);
    ds_check_rel(ev[1], 2.0, 0.0, "fade-in end event");
    ds_road_lines_free(l);
}

static void test_coherent_tracks(void **state)
{
    (void)state;
    ds_road_lines *l = class_c(5, DS_TRACKS_COHERENT);
    /* x K1(x) at x = 2 pi n B (w = 2). Small x: the series 1 + (x^2/2)(ln(x/2) + gamma - 1/2), next term
     * O(x^4 ln x) ~ 2e-5 at x = 0.0968; x = 1: K1(1) = 0.6019072301972346 (tables of Bessel functions). */
    const double x = 2.0 * M_PI * 0.011 * 1.4;
    ds_check_abs(ds_road_track_coherence(l, 0.011), 1.0 + 0.5 * x * x * (log(0.5 * x) + 0.5772156649015329 - 0.5),
                 1e-4, "coherence at 0.011 cycles/m, B = 1.4 m");
    ds_check_rel(ds_road_track_coherence(l, 1.0 / (2.0 * M_PI * 1.4)), 0.6019072301972346, 1e-12,
                 "coherence at x = 1");
    assert_true(ds_road_track_coherence(l, 2.0) < 1e-6);
    /* Long waves: both tracks nearly equal; the tracks' power per line is kept on average. */
    double p1 = 0.0, p2 = 0.0;
    for (size_t k = 0; k < l->n; k++) {
        p1 += l->amp[k] * l->amp[k];
        p2 += l->amp2[k] * l->amp2[k];
    }
    ds_check_rel(p2, p1, 0.3, "second track's power");
    ds_road_lines_free(l);
    ds_road_lines *id = class_c(5, DS_TRACKS_IDENTICAL);
    assert_true(ds_road_track_coherence(id, 2.0) == 1.0);
    ds_road r;
    assert_int_equal(ds_road_random(&r, id, NULL), DS_OK);
    ds_road_jet a, b;
    ds_road_eval_track(&r, 0, 3.3, 0, &a);
    ds_road_eval_track(&r, 1, 3.3, 0, &b);
    assert_true(a.y == b.y);
    ds_road_lines_free(id);
}

static void test_bump_and_pothole(void **state)
{
    (void)state;
    ds_road r;
    assert_int_equal(ds_road_bump(&r, 0.05, 0.5, 10.0, 0.2, NULL), DS_OK);
    ds_road_jet j;
    ds_road_eval(&r, 0.2 + 0.025, &j); /* the crest: half-way over the 0.05 s bump */
    ds_check_rel(j.y, 0.05, 1e-15, "bump crest");
    ds_check_abs(j.ydot, 0.0, 1e-12, "bump crest rate");
    ds_road_eval(&r, 0.2 + 0.0125, &j);
    ds_check_rel(j.y, 0.025, 1e-14, "bump quarter");
    ds_check_rel(j.ydot, 0.025 * 2 * M_PI * 10.0 / 0.5, 1e-14, "bump quarter rate");
    double ev[4];
    assert_int_equal(ds_road_events(&r, 0.0, 1.0, ev, 4), 2);
    ds_check_rel(ev[1], 0.25, 1e-15, "bump end");
    assert_int_equal(ds_road_pothole(&r, 0.06, 0.3, 10.0, 0.1, NULL), DS_OK);
    ds_road_eval(&r, 0.11, &j);
    ds_check_rel(j.y, -0.06, 0.0, "pothole depth");
    ds_road_eval(&r, 0.13, &j);
    assert_true(j.y == 0.0);
    ds_road_eval_left(&r, 0.13, &j);
    ds_check_rel(j.y, -0.06, 0.0, "pothole left limit at its end");
    ds_error err;
    assert_int_equal(ds_road_bump(&r, 0.05, 0.5, 0.0, 0.0, &err), DS_EINVAL);
    assert_string_equal(err.param, "speed");
    assert_int_equal(ds_road_pothole(&r, -0.05, 0.5, 1.0, 0.0, &err), DS_EINVAL);
    assert_string_equal(err.param, "depth");
    ds_road_lines *l = NULL;
    assert_int_equal(ds_road_lines_alloc(1e-4, 2.0, 0.011, 2.83, -1.0, 0.0, 64, 1, DS_TRACKS_IDENTICAL, 1.0, &l, &err),
                     DS_EINVAL);
    assert_string_equal(err.param, "speed");
    assert_null(l);
    assert_int_equal(ds_road_lines_alloc(1e-4, 2.0, 0.5, 0.2, 1.0, 0.0, 64, 1, DS_TRACKS_IDENTICAL, 1.0, &l, &err),
                     DS_EINVAL);
    assert_string_equal(err.param, "n_hi");
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_class_table),       cmocka_unit_test(test_octave_bands_welch),
        cmocka_unit_test(test_same_seed_same_road), cmocka_unit_test(test_jets_are_derivatives),
        cmocka_unit_test(test_coherent_tracks),   cmocka_unit_test(test_bump_and_pothole),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
