/* test_spectral.c: the transfer-function estimates against independent truths: the closed-form response
 * of a digital filter applied here, a straightforward Welch implementation (naive DFT per segment, GSL
 * least-squares detrend), Parseval's identity, a tone of known amplitude.
 * SPDX-License-Identifier: MIT */
#include <complex.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_fit.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <dampspec/damper.h>
#include <dampspec/freq.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/spectral.h>

#include "ds_check.h"

#define PI 3.14159265358979323846

/* Build with -DDS_SEE_FAIL=1 (e.g. cmake -DCMAKE_C_FLAGS=-DDS_SEE_FAIL=1) to move every expectation by
 * twice its tolerance: every check below must then fail, which shows none of them can pass vacuously. */
#ifndef DS_SEE_FAIL
#define DS_SEE_FAIL 0
#endif
#define MOVE(tol) (DS_SEE_FAIL * 2.0 * (tol))

/* The sweep estimate of a record that starts at rest and has rung out is exact algebra: only rounding in
 * the two FFTs (~ eps log2 N) divided by |U| relative to the record's size, and the IIR tail left in the
 * record (pole radius^tail = e^-40) remain. */
static const double TOL_SWEEP_EXACT = 1e-9;
/* Welch vs the naive implementation: the same sums in another order; rounding only. */
static const double TOL_WELCH_NAIVE = 1e-9;
/* Parseval: sum |X_k|^2 = N sum x_n^2 is an identity; rounding of N = 4096-point sums. */
static const double TOL_PARSEVAL = 1e-10;
/* A Hann-windowed tone: energy leaked beyond +-15 bins (sidelobes fall as k^-3) and the window's
 * residual weighting of sin^2 over whole segments, both below 1e-5 relative. */
static const double TOL_TONE_RMS = 1e-4;
/* Sine plus Gaussian noise of 2^17 samples: the noise power estimate scatters by ~ sigma^2 sqrt(2/N_eff),
 * about 0.15 % of the total here; 1 % is over 6 standard deviations. */
static const double TOL_NOISE_VARIANCE = 1e-2;
/* The bar of DESIGN 6 for the swept-sine estimate of a simulated linear car over 0.5-15 Hz. With the
 * road's jumps declared, the body displacement is off by 1.8e-5 (second-order sampling terms); the tyre
 * force by 1.0e-3 at 15 Hz, because the sweep's height jump at T drives an impulse c_t dy delta(t - T)
 * through the tyre damping that a sampled channel cannot hold (see the printed values). */
static const double TOL_SWEEP_VS_ANALYTIC = 2e-3;
/* The bar for Welch with 8192-point segments on the 200 s log sweep: the segments (8.2 s) are short next
 * to the time the sweep spends near the body resonance, which smears |H| there by a few per cent. */
static const double TOL_WELCH_VS_ANALYTIC = 5e-2;
/* With the jumps declared and the tyre-damping impulse added, what is left in every channel is the
 * second-order sampling error of the records, ~(w dt)^2 terms weighted by the input's share there:
 * measured <= 3.6e-5 (wheel acceleration); 1e-4 leaves room for the simulator's own error (its input polynomial). */
static const double TOL_SWEEP_IMPULSES = 1e-4;

/* A resonant second-order digital filter y = H(z) u, poles at radius 0.99, angle theta. */
typedef struct filter2 {
    double b0, b1, b2, a1, a2;
} filter2;

static filter2 make_filter(double theta)
{
    filter2 f = {0.0372, 0.0511, -0.0093, -2.0 * 0.99 * cos(theta), 0.99 * 0.99};
    return f;
}

static void apply_filter(const filter2 *f, const double u[], double y[], size_t n)
{
    double u1 = 0.0, u2 = 0.0, y1 = 0.0, y2 = 0.0;
    for (size_t i = 0; i < n; i++) {
        double v = f->b0 * u[i] + f->b1 * u1 + f->b2 * u2 - f->a1 * y1 - f->a2 * y2;
        u2 = u1;
        u1 = u[i];
        y2 = y1;
        y1 = v;
        y[i] = v;
    }
}

static double complex filter_response(const filter2 *f, double f_hz, double rate)
{
    double complex z1 = cexp(-I * 2.0 * PI * f_hz / rate); /* z^-1 */
    return (f->b0 + f->b1 * z1 + f->b2 * z1 * z1) / (1.0 + f->a1 * z1 + f->a2 * z1 * z1);
}

/* A linear chirp fa -> fb over n_chirp samples, then zeros (the ring-out tail). */
static void chirp_then_rest(double u[], size_t n, size_t n_chirp, double rate, double fa, double fb)
{
    double T = (double)n_chirp / rate;
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / rate;
        u[i] = i < n_chirp ? 0.83 * sin(2.0 * PI * (fa * t + 0.5 * (fb - fa) * t * t / T)) : 0.0;
    }
}

static void sweep_estimate_of_filter_equals_its_closed_form(void **state)
{
    (void)state;
    const double rate = 437.9;
    const size_t n_chirp = 6000, n = 10000; /* 4000-sample tail: 0.99^4000 = e^-40 */
    double *u = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n);
    chirp_then_rest(u, n, n_chirp, rate, 5.0, 150.0);
    filter2 f = make_filter(2.0 * PI * 41.3 / rate);
    apply_filter(&f, u, y, n);

    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.rate = rate;
    opt.fmin_hz = 10.0;
    opt.fmax_hz = 140.0;
    ds_error err;
    ds_spectral *sp = ds_spectral_alloc(n, &opt, &err);
    assert_non_null(sp);
    assert_true(ds_spectral_dft_length(sp) >= n);
    size_t nb = ds_spectral_bins(sp);
    assert_true(nb > 1000);
    double *fr = malloc(sizeof(double) * nb), *re = malloc(sizeof(double) * nb), *im = malloc(sizeof(double) * nb);
    assert_int_equal(ds_spectral_frequencies(sp, fr, nb, &err), DS_OK);
    assert_int_equal(ds_spectral_set_input(sp, u, n, &err), DS_OK);
    assert_int_equal(ds_spectral_estimate_complex(sp, y, n, re, im, nb, &err), DS_OK);
    ds_check_rel(fr[0], 10.0, 1e-2, "first bin at fmin");
    for (size_t k = 0; k < nb; k++) {
        double complex h = filter_response(&f, fr[k], rate);
        double e = cabs((re[k] + I * im[k]) - h) / cabs(h);
        ds_check_abs(e, MOVE(TOL_SWEEP_EXACT), TOL_SWEEP_EXACT, "relative complex error at %g Hz", fr[k]);
    }
    ds_spectral_free(sp);
    free(u);
    free(y);
    free(fr);
    free(re);
    free(im);
}

static void sweep_phase_of_a_delay_is_minus_360_f_d_over_rate(void **state)
{
    (void)state;
    const double rate = 1000.0;
    const size_t n = 3000, d = 7;
    double *u = calloc(n, sizeof(double)), *y = calloc(n, sizeof(double));
    chirp_then_rest(u, n, 2000, rate, 2.0, 100.0);
    for (size_t i = d; i < n; i++) {
        y[i] = u[i - d];
    }
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.rate = rate;
    opt.fmin_hz = 5.0;
    opt.fmax_hz = 95.0;
    ds_spectral *sp = ds_spectral_alloc(n, &opt, NULL);
    assert_non_null(sp);
    size_t nb = ds_spectral_bins(sp);
    double *fr = malloc(sizeof(double) * nb), *mag = malloc(sizeof(double) * nb);
    double *ph = malloc(sizeof(double) * nb), *coh = malloc(sizeof(double) * nb);
    assert_int_equal(ds_spectral_frequencies(sp, fr, nb, NULL), DS_OK);
    assert_int_equal(ds_spectral_set_input(sp, u, n, NULL), DS_OK);
    assert_int_equal(ds_spectral_estimate(sp, y, n, mag, ph, coh, nb, NULL), DS_OK);
    for (size_t k = 0; k < nb; k++) {
        double expect = -360.0 * fr[k] * (double)d / rate;
        expect = fmod(expect - 180.0, 360.0) + 180.0; /* wrap into (-180, 180] */
        if (expect <= -180.0) {
            expect += 360.0;
        }
        assert_true(ph[k] > -180.0 && ph[k] <= 180.0);
        double dph = fmod(ph[k] - expect + 540.0, 360.0) - 180.0;
        ds_check_abs(dph, MOVE(TOL_SWEEP_EXACT * 360.0), TOL_SWEEP_EXACT * 360.0, "phase at %g Hz", fr[k]);
        ds_check_rel(mag[k], 1.0 + MOVE(TOL_SWEEP_EXACT), TOL_SWEEP_EXACT, "delay gain at %g Hz", fr[k]);
        assert_true(isnan(coh[k])); /* the sweep estimate has no coherence */
    }
    ds_spectral_free(sp);
    free(u);
    free(y);
    free(fr);
    free(mag);
    free(ph);
    free(coh);
}

/* Exponentials switched on at t_J: u = e^{-b tau} jumps there, y = e^{-c tau} - e^{-b tau} (tau = t - t_J)
 * does not; their Fourier transforms give Y/U = (b - c)/(i w + c) exactly. The jump of u is the case the
 * trapezoidal jump weight is for. Returns the largest relative error over 1-30 Hz. */
static double exponential_ratio_error(double t_j, int declare_jump, double rate)
{
    const double b = 3.7, c = 5.3;
    const size_t n = (size_t)(25.0 * rate); /* 25 s: e^{-3.7 * 20} is far below rounding */
    double *u = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / rate;
        u[i] = t >= t_j ? exp(-b * (t - t_j)) : 0.0;
        y[i] = t >= t_j ? exp(-c * (t - t_j)) - exp(-b * (t - t_j)) : 0.0;
    }
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.rate = rate;
    opt.fmin_hz = 1.0;
    opt.fmax_hz = 30.0;
    ds_spectral *sp = ds_spectral_alloc(n, &opt, NULL);
    assert_non_null(sp);
    if (declare_jump) {
        assert_int_equal(ds_spectral_set_jumps(sp, &t_j, 1, NULL), DS_OK);
    }
    size_t nb = ds_spectral_bins(sp);
    double *f = malloc(sizeof(double) * nb), *re = malloc(sizeof(double) * nb), *im = malloc(sizeof(double) * nb);
    assert_int_equal(ds_spectral_frequencies(sp, f, nb, NULL), DS_OK);
    assert_int_equal(ds_spectral_set_input(sp, u, n, NULL), DS_OK);
    assert_int_equal(ds_spectral_estimate_complex(sp, y, n, re, im, nb, NULL), DS_OK);
    double worst = 0.0;
    for (size_t k = 0; k < nb; k++) {
        double complex s = I * 2.0 * PI * f[k];
        double complex h = (b - c) / (s + c);
        worst = fmax(worst, cabs(re[k] + I * im[k] - h) / cabs(h));
    }
    ds_spectral_free(sp);
    free(u);
    free(y);
    free(f);
    free(re);
    free(im);
    return worst;
}

static void declared_jumps_make_the_sweep_estimate_second_order_accurate(void **state)
{
    (void)state;
    /* A Riemann sum over a jump is off by w dt / 2 relative (0.09 at 30 Hz, 1 kHz); with the trapezoidal
     * jump weight what is left is second order, ~ (w dt)^2 / 6 = 6e-3 at 30 Hz: halving dt quarters it. */
    const double tol_first_order = 0.05, tol_second_order = 1e-2, tol_order = 0.15;
    double at_zero = exponential_ratio_error(0.0, 1, 1000.0), between = exponential_ratio_error(3.2174, 1, 1000.0);
    double plain = exponential_ratio_error(0.0, 0, 1000.0), fine = exponential_ratio_error(0.0, 1, 2000.0);
    print_message("jump at 0: error %.3g declared, %.3g not, %.3g at half the step; jump between samples: %.3g\n",
                  at_zero, plain, fine, between);
    ds_check_abs(at_zero, MOVE(tol_second_order), tol_second_order, "jump at a sample");
    ds_check_abs(between, MOVE(tol_second_order), tol_second_order, "jump between samples");
    ds_check_rel(log2(at_zero / fine), 2.0 + MOVE(tol_order * 2.0), tol_order, "convergence order");
    assert_true(plain > tol_first_order); /* the correction is what makes the difference */
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    ds_spectral *sp = ds_spectral_alloc(1000, &opt, NULL);
    ds_error err;
    double bad[2] = {0.5, 0.502};
    assert_int_equal(ds_spectral_set_jumps(sp, bad, 2, &err), DS_EINVAL);
    assert_string_equal(err.param, "jumps");
    bad[0] = 1.5;
    assert_int_equal(ds_spectral_set_jumps(sp, bad, 1, &err), DS_EINVAL);
    assert_string_equal(err.param, "jumps");
    ds_spectral_free(sp);
}

/* ---- Welch against a straightforward implementation ---------------------------------------------- */

/* The naive H1: segments as MATLAB counts them, optional GSL least-squares detrend, the window from its
 * textbook formula, a direct DFT sum per bin (twiddles by exact index k n mod N). */
static void naive_welch(const double u[], const double y[], size_t n, size_t nfft, double overlap, int hann,
                        int detrend_linear, size_t k_lo, size_t nb, double complex h[], double coh[])
{
    size_t nov = (size_t)floor(overlap * (double)nfft), step = nfft - nov;
    size_t nseg = (n - nov) / step;
    double *cs = malloc(sizeof(double) * nfft), *sn = malloc(sizeof(double) * nfft);
    double *w = malloc(sizeof(double) * nfft), *xs = malloc(sizeof(double) * nfft), *ys = malloc(sizeof(double) * nfft);
    double *idx = malloc(sizeof(double) * nfft);
    for (size_t m = 0; m < nfft; m++) {
        cs[m] = cos(2.0 * PI * (double)m / (double)nfft);
        sn[m] = sin(2.0 * PI * (double)m / (double)nfft);
        w[m] = hann ? 0.5 - 0.5 * cos(2.0 * PI * (double)m / (double)(nfft - 1)) : 1.0;
        idx[m] = (double)m;
    }
    double complex *pxy = calloc(nb, sizeof(double complex));
    double *pxx = calloc(nb, sizeof(double)), *pyy = calloc(nb, sizeof(double));
    for (size_t s = 0; s < nseg; s++) {
        memcpy(xs, u + s * step, sizeof(double) * nfft);
        memcpy(ys, y + s * step, sizeof(double) * nfft);
        if (detrend_linear) {
            double c0, c1, cov00, cov01, cov11, sumsq;
            gsl_fit_linear(idx, 1, xs, 1, nfft, &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
            for (size_t m = 0; m < nfft; m++) {
                xs[m] -= c0 + c1 * idx[m];
            }
            gsl_fit_linear(idx, 1, ys, 1, nfft, &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
            for (size_t m = 0; m < nfft; m++) {
                ys[m] -= c0 + c1 * idx[m];
            }
        }
        for (size_t b = 0; b < nb; b++) {
            size_t k = k_lo + b;
            double complex X = 0.0, Y = 0.0;
            for (size_t m = 0; m < nfft; m++) {
                size_t j = (k * m) % nfft;
                double complex e = cs[j] - I * sn[j];
                X += w[m] * xs[m] * e;
                Y += w[m] * ys[m] * e;
            }
            pxy[b] += conj(X) * Y;
            pxx[b] += creal(X * conj(X));
            pyy[b] += creal(Y * conj(Y));
        }
    }
    for (size_t b = 0; b < nb; b++) {
        h[b] = pxy[b] / pxx[b];
        coh[b] = creal(pxy[b] * conj(pxy[b])) / (pxx[b] * pyy[b]);
    }
    free(cs);
    free(sn);
    free(w);
    free(xs);
    free(ys);
    free(idx);
    free(pxy);
    free(pxx);
    free(pyy);
}

static void check_welch_against_naive(double overlap, ds_window_kind window, ds_detrend_kind detrend)
{
    const double rate = 437.9;
    const size_t n = 5003, nfft = 512;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 4391);
    double *u = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n);
    for (size_t i = 0; i < n; i++) {
        u[i] = gsl_ran_gaussian(rng, 0.61);
    }
    filter2 f = make_filter(2.0 * PI * 41.3 / rate);
    apply_filter(&f, u, y, n);
    for (size_t i = 0; i < n; i++) {
        /* measurement noise (coherence < 1) and, for the detrend case, an offset and a drift */
        y[i] += gsl_ran_gaussian(rng, 0.05) + (detrend == DS_DETREND_LINEAR ? 0.3 + 1e-4 * (double)i : 0.0);
        u[i] += detrend == DS_DETREND_LINEAR ? -0.2 + 3e-5 * (double)i : 0.0;
    }
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.method = DS_SPECTRAL_WELCH;
    opt.rate = rate;
    opt.nfft = nfft;
    opt.overlap = overlap;
    opt.window = window;
    opt.detrend = detrend;
    opt.fmin_hz = 3.0;
    opt.fmax_hz = 180.0;
    ds_error err;
    ds_spectral *sp = ds_spectral_alloc(n, &opt, &err);
    assert_non_null(sp);
    size_t nov = (size_t)floor(overlap * (double)nfft);
    assert_int_equal(ds_spectral_segments(sp), (n - nov) / (nfft - nov));
    size_t nb = ds_spectral_bins(sp);
    double *fr = malloc(sizeof(double) * nb), *re = malloc(sizeof(double) * nb), *im = malloc(sizeof(double) * nb);
    double *mag = malloc(sizeof(double) * nb), *coh = malloc(sizeof(double) * nb), *coh_n = malloc(sizeof(double) * nb);
    double complex *h_n = malloc(sizeof(double complex) * nb);
    assert_int_equal(ds_spectral_frequencies(sp, fr, nb, &err), DS_OK);
    assert_int_equal(ds_spectral_set_input(sp, u, n, &err), DS_OK);
    assert_int_equal(ds_spectral_estimate_complex(sp, y, n, re, im, nb, &err), DS_OK);
    assert_int_equal(ds_spectral_estimate(sp, y, n, mag, NULL, coh, nb, &err), DS_OK);
    size_t k_lo = (size_t)llround(fr[0] * (double)nfft / rate);
    naive_welch(u, y, n, nfft, overlap, window == DS_WINDOW_HANN, detrend == DS_DETREND_LINEAR, k_lo, nb, h_n, coh_n);
    for (size_t k = 0; k < nb; k++) {
        double e = cabs((re[k] + I * im[k]) - h_n[k]) / cabs(h_n[k]);
        ds_check_abs(e, MOVE(TOL_WELCH_NAIVE), TOL_WELCH_NAIVE, "H1 vs naive at %g Hz", fr[k]);
        ds_check_rel(mag[k], cabs(h_n[k]) * (1.0 + MOVE(TOL_WELCH_NAIVE)), TOL_WELCH_NAIVE, "|H1| vs naive at %g Hz",
                     fr[k]);
        ds_check_abs(coh[k], coh_n[k] + MOVE(TOL_WELCH_NAIVE), TOL_WELCH_NAIVE, "coherence vs naive at %g Hz", fr[k]);
        assert_true(coh[k] >= 0.0 && coh[k] <= 1.0);
    }
    ds_spectral_free(sp);
    gsl_rng_free(rng);
    free(u);
    free(y);
    free(fr);
    free(re);
    free(im);
    free(mag);
    free(coh);
    free(coh_n);
    free(h_n);
}

static void welch_equals_naive_implementation_hann_half_overlap(void **state)
{
    (void)state;
    check_welch_against_naive(0.5, DS_WINDOW_HANN, DS_DETREND_NONE);
}

static void welch_equals_naive_implementation_rect_odd_overlap_linear_detrend(void **state)
{
    (void)state;
    check_welch_against_naive(0.371, DS_WINDOW_RECT, DS_DETREND_LINEAR);
}

static void welch_coherence_is_one_for_a_pure_gain(void **state)
{
    (void)state;
    const size_t n = 8192;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 77);
    double *u = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n);
    for (size_t i = 0; i < n; i++) {
        u[i] = gsl_ran_gaussian(rng, 1.3);
        y[i] = -2.47 * u[i];
    }
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.method = DS_SPECTRAL_WELCH;
    opt.nfft = 1024;
    opt.fmin_hz = 1.0;
    ds_spectral *sp = ds_spectral_alloc(n, &opt, NULL);
    assert_non_null(sp);
    size_t nb = ds_spectral_bins(sp);
    double *mag = malloc(sizeof(double) * nb), *ph = malloc(sizeof(double) * nb), *coh = malloc(sizeof(double) * nb);
    assert_int_equal(ds_spectral_set_input(sp, u, n, NULL), DS_OK);
    assert_int_equal(ds_spectral_estimate(sp, y, n, mag, ph, coh, nb, NULL), DS_OK);
    for (size_t k = 0; k < nb; k++) {
        ds_check_rel(mag[k], 2.47 * (1.0 + MOVE(TOL_WELCH_NAIVE)), TOL_WELCH_NAIVE, "gain at bin %zu", k);
        ds_check_abs(fabs(ph[k]), 180.0 + MOVE(TOL_WELCH_NAIVE), TOL_WELCH_NAIVE, "phase of a negative gain at bin %zu",
                     k);
        ds_check_abs(coh[k], 1.0 + MOVE(TOL_WELCH_NAIVE), TOL_WELCH_NAIVE, "coherence at bin %zu", k);
    }
    ds_spectral_free(sp);
    gsl_rng_free(rng);
    free(u);
    free(y);
    free(mag);
    free(ph);
    free(coh);
}

/* ---- PSD: Parseval and a tone of known amplitude ---------------------------------------------------- */

static double integrate_psd(ds_spectral *sp, const double x[], size_t n, double rate)
{
    size_t nb = ds_spectral_bins(sp);
    double *psd = malloc(sizeof(double) * nb);
    assert_int_equal(ds_spectral_psd(sp, x, n, psd, nb, NULL), DS_OK);
    double s = 0.0;
    for (size_t k = 0; k < nb; k++) {
        s += psd[k];
    }
    free(psd);
    return s * rate / (double)ds_spectral_dft_length(sp);
}

static void welch_psd_integrates_to_the_signal_variance(void **state)
{
    (void)state;
    /* One rectangular segment over the whole record with the mean removed: Parseval makes the integrated
     * one-sided PSD the (1/N) variance of the record exactly. */
    const size_t n = 4096;
    const double rate = 512.3;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 2113);
    double *x = malloc(sizeof(double) * n);
    double mean = 0.0;
    for (size_t i = 0; i < n; i++) {
        x[i] = 0.7 * sin(2.0 * PI * 23.7 * (double)i / rate + 0.4) + gsl_ran_gaussian(rng, 0.3) + 1.9;
        mean += x[i];
    }
    mean /= (double)n;
    double var = 0.0;
    for (size_t i = 0; i < n; i++) {
        var += (x[i] - mean) * (x[i] - mean);
    }
    var /= (double)n;
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.method = DS_SPECTRAL_WELCH;
    opt.rate = rate;
    opt.nfft = n;
    opt.window = DS_WINDOW_RECT;
    opt.detrend = DS_DETREND_MEAN;
    ds_spectral *sp = ds_spectral_alloc(n, &opt, NULL);
    assert_non_null(sp);
    assert_int_equal(ds_spectral_bins(sp), n / 2 + 1);
    ds_check_rel(integrate_psd(sp, x, n, rate), var * (1.0 + MOVE(TOL_PARSEVAL)), TOL_PARSEVAL,
                 "integrated PSD vs variance");
    ds_spectral_free(sp);
    gsl_rng_free(rng);
    free(x);
}

static void hann_welch_psd_integrates_to_windowed_power_and_to_a2_over_2_plus_sigma2(void **state)
{
    (void)state;
    const size_t n = 1u << 17, nfft = 4096;
    const double rate = 1000.0, a = 0.7, sigma = 0.3;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 42);
    double *x = malloc(sizeof(double) * n);
    for (size_t i = 0; i < n; i++) {
        x[i] = a * sin(2.0 * PI * 61.3 * (double)i / rate) + gsl_ran_gaussian(rng, sigma);
    }
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.method = DS_SPECTRAL_WELCH;
    opt.nfft = nfft;
    ds_spectral *sp = ds_spectral_alloc(n, &opt, NULL);
    assert_non_null(sp);
    /* Time-domain side of Parseval: mean over segments of sum (w x)^2 / sum w^2. */
    size_t step = nfft / 2, nseg = (n - nfft / 2) / step;
    double wss = 0.0, acc = 0.0;
    for (size_t m = 0; m < nfft; m++) {
        double w = 0.5 - 0.5 * cos(2.0 * PI * (double)m / (double)(nfft - 1));
        wss += w * w;
    }
    for (size_t s = 0; s < nseg; s++) {
        for (size_t m = 0; m < nfft; m++) {
            double w = 0.5 - 0.5 * cos(2.0 * PI * (double)m / (double)(nfft - 1));
            double v = w * x[s * step + m];
            acc += v * v;
        }
    }
    double windowed_power = acc / (wss * (double)nseg);
    double integral = integrate_psd(sp, x, n, rate);
    ds_check_rel(integral, windowed_power * (1.0 + MOVE(TOL_PARSEVAL)), TOL_PARSEVAL,
                 "integrated PSD vs windowed power");
    ds_check_rel(integral, (0.5 * a * a + sigma * sigma) * (1.0 + MOVE(TOL_NOISE_VARIANCE)), TOL_NOISE_VARIANCE,
                 "integrated PSD vs A^2/2 + sigma^2");
    ds_spectral_free(sp);
    gsl_rng_free(rng);
    free(x);
}

static void tone_band_rms_from_psd_is_amplitude_over_sqrt2_inside_its_band(void **state)
{
    (void)state;
    const size_t n = 1u << 16;
    const double rate = 1000.0, a = 0.437;
    double *x = malloc(sizeof(double) * n);
    for (size_t i = 0; i < n; i++) {
        x[i] = a * sin(2.0 * PI * 37.3 * (double)i / rate + 1.1);
    }
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.method = DS_SPECTRAL_WELCH;
    opt.nfft = 4096;
    opt.fmin_hz = 30.0;
    opt.fmax_hz = 45.0; /* the tone's band: +-30 bins around it */
    ds_spectral *in_band = ds_spectral_alloc(n, &opt, NULL);
    opt.fmin_hz = 0.0;
    opt.fmax_hz = 20.0;
    ds_spectral *below = ds_spectral_alloc(n, &opt, NULL);
    assert_non_null(in_band);
    assert_non_null(below);
    ds_check_rel(sqrt(integrate_psd(in_band, x, n, rate)), a / sqrt(2.0) * (1.0 + MOVE(TOL_TONE_RMS)), TOL_TONE_RMS,
                 "tone band RMS");
    ds_check_abs(sqrt(integrate_psd(below, x, n, rate)), MOVE(TOL_TONE_RMS * a), TOL_TONE_RMS * a,
                 "RMS in a band without the tone");
    ds_spectral_free(in_band);
    ds_spectral_free(below);
    free(x);
}

/* ---- bad input -------------------------------------------------------------------------------------- */

static void expect_alloc_error(size_t n, const ds_spectral_options *opt, const char *param)
{
    ds_error err;
    ds_error_clear(&err);
    ds_spectral *sp = ds_spectral_alloc(n, opt, &err);
    assert_null(sp);
    assert_int_equal(err.code, DS_EINVAL);
    assert_string_equal(err.param, param);
    assert_non_null(strstr(err.msg, param));
}

static void alloc_rejects_bad_options_naming_them(void **state)
{
    (void)state;
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    expect_alloc_error(1, &opt, "n_record");
    opt.rate = -3.0;
    expect_alloc_error(1000, &opt, "rate");
    ds_spectral_options_default(&opt);
    opt.fmax_hz = 600.0;
    expect_alloc_error(1000, &opt, "fmax_hz");
    opt.fmax_hz = 0.0;
    opt.fmin_hz = -1.0;
    expect_alloc_error(1000, &opt, "fmin_hz");
    ds_spectral_options_default(&opt);
    opt.method = DS_SPECTRAL_WELCH;
    opt.nfft = 1000;
    expect_alloc_error(5000, &opt, "nfft");
    opt.nfft = 8192;
    expect_alloc_error(5000, &opt, "nfft");
    opt.nfft = 1024;
    opt.overlap = 1.0;
    expect_alloc_error(5000, &opt, "overlap");
    opt.overlap = -0.1;
    expect_alloc_error(5000, &opt, "overlap");
    opt.overlap = 0.5;
    opt.fmin_hz = 100.1;
    opt.fmax_hz = 100.2; /* between two bins 0.977 Hz apart */
    expect_alloc_error(5000, &opt, "bins");
    ds_spectral_free(NULL);
}

static void estimate_needs_an_input_and_matching_lengths(void **state)
{
    (void)state;
    const size_t n = 2048;
    double *u = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n);
    chirp_then_rest(u, n, 1500, 1000.0, 5.0, 100.0);
    memcpy(y, u, sizeof(double) * n);
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    ds_spectral *sp = ds_spectral_alloc(n, &opt, NULL);
    assert_non_null(sp);
    size_t nb = ds_spectral_bins(sp);
    double *mag = malloc(sizeof(double) * nb);
    mag[0] = 12.5;
    ds_error err;
    assert_int_equal(ds_spectral_estimate(sp, y, n, mag, NULL, NULL, nb, &err), DS_EINVAL);
    assert_string_equal(err.param, "input");
    ds_check_rel(mag[0], 12.5, 0.0, "output untouched on failure");
    double *zero = calloc(n, sizeof(double));
    assert_int_equal(ds_spectral_set_input(sp, zero, n, &err), DS_EINVAL);
    assert_string_equal(err.param, "input");
    assert_int_equal(ds_spectral_set_input(sp, u, n - 1, &err), DS_EBADLEN);
    assert_int_equal(ds_spectral_set_input(sp, u, n, &err), DS_OK);
    assert_int_equal(ds_spectral_estimate(sp, y, n, mag, NULL, NULL, nb - 1, &err), DS_EBADLEN);
    y[100] = NAN;
    assert_int_equal(ds_spectral_estimate(sp, y, n, mag, NULL, NULL, nb, &err), DS_EINVAL);
    assert_string_equal(err.param, "output");
    ds_check_rel(mag[0], 12.5, 0.0, "output untouched on failure");
    assert_int_equal(ds_spectral_psd(sp, u, n, mag, nb, &err), DS_EINVAL);
    assert_string_equal(err.param, "method");
    ds_spectral_method m;
    assert_int_equal(ds_spectral_method_parse("welch", &m, NULL), DS_OK);
    assert_int_equal(m, DS_SPECTRAL_WELCH);
    assert_int_equal(ds_spectral_method_parse("tfestimate", &m, &err), DS_EINVAL);
    assert_string_equal(err.param, "estimator");
    assert_string_equal(ds_spectral_method_name(DS_SPECTRAL_SWEEP), "sweep");
    ds_spectral_free(sp);
    free(u);
    free(y);
    free(zero);
    free(mag);
}

/* ---- threads: the DoE estimates runs in parallel ------------------------------------------------------ */

typedef struct thread_job {
    const double *u, *y;
    size_t n;
    ds_spectral_method method;
    double result[64]; /* first 64 magnitudes */
    int ok;
} thread_job;

static void *thread_estimate(void *arg)
{
    thread_job *job = arg;
    for (int round = 0; round < 5; round++) { /* allocate and free repeatedly: planner calls overlap */
        ds_spectral_options opt;
        ds_spectral_options_default(&opt);
        opt.method = job->method;
        opt.nfft = 1024;
        opt.fmin_hz = 5.0;
        opt.fmax_hz = 200.0;
        ds_spectral *sp = ds_spectral_alloc(job->n, &opt, NULL);
        if (sp == NULL) {
            return NULL;
        }
        size_t nb = ds_spectral_bins(sp);
        double *mag = malloc(sizeof(double) * nb);
        job->ok = nb >= 64 && ds_spectral_set_input(sp, job->u, job->n, NULL) == DS_OK &&
                  ds_spectral_estimate(sp, job->y, job->n, mag, NULL, NULL, nb, NULL) == DS_OK;
        if (job->ok) {
            memcpy(job->result, mag, sizeof job->result);
        }
        free(mag);
        ds_spectral_free(sp);
    }
    return NULL;
}

static void workspaces_in_parallel_threads_give_the_serial_result(void **state)
{
    (void)state;
    const size_t n = 20011;
    double *u = malloc(sizeof(double) * n), *y = malloc(sizeof(double) * n);
    chirp_then_rest(u, n, 15000, 1000.0, 2.0, 250.0);
    filter2 f = make_filter(2.0 * PI * 41.3 / 1000.0);
    apply_filter(&f, u, y, n);
    thread_job serial[2], jobs[8];
    for (size_t k = 0; k < 2; k++) {
        serial[k] = (thread_job){u, y, n, k ? DS_SPECTRAL_WELCH : DS_SPECTRAL_SWEEP, {0}, 0};
        thread_estimate(&serial[k]);
        assert_true(serial[k].ok);
    }
    pthread_t tid[8];
    for (size_t k = 0; k < 8; k++) {
        jobs[k] = (thread_job){u, y, n, (k % 2) ? DS_SPECTRAL_WELCH : DS_SPECTRAL_SWEEP, {0}, 0};
        assert_int_equal(pthread_create(&tid[k], NULL, thread_estimate, &jobs[k]), 0);
    }
    for (size_t k = 0; k < 8; k++) {
        pthread_join(tid[k], NULL);
        assert_true(jobs[k].ok);
        for (size_t b = 0; b < 64; b++) {
            /* same plan kind, same data, same arithmetic: identical to the last bit */
            ds_check_rel(jobs[k].result[b], serial[k % 2].result[b], 0.0, "thread %zu bin %zu", k, b);
        }
    }
    free(u);
    free(y);
}

/* ---- end to end: a simulated linear quarter car ------------------------------------------------------ */

/* The 2-DoF base-excited quarter car in closed form (thesis eqs. 2.2-2.3), solved here by Cramer's rule:
 * [ms s^2 + cs s + ks, -(cs s + ks); -(cs s + ks), mu s^2 + (cs + ct) s + ks + kt] [Xs; Xu] = [0; (ct s + kt) Y],
 * tyre force variation (kt + ct s)(Y - Xu). */
static double complex quarter2_closed_form(const ds_vehicle *v, double c_s, double f_hz, const char *channel)
{
    double complex s = I * 2.0 * PI * f_hz;
    double complex a11 = v->m_s * s * s + c_s * s + v->k_s, a12 = -(c_s * s + v->k_s);
    double complex a22 = v->m_u * s * s + (c_s + v->c_t) * s + v->k_s + v->k_t;
    double complex b2 = v->c_t * s + v->k_t;
    double complex det = a11 * a22 - a12 * a12;
    double complex xs = -a12 * b2 / det, xu = a11 * b2 / det;
    if (strcmp(channel, "body_displacement") == 0) {
        return xs;
    }
    if (strcmp(channel, "body_acceleration") == 0) {
        return s * s * xs;
    }
    if (strcmp(channel, "wheel_displacement") == 0) {
        return xu;
    }
    if (strcmp(channel, "wheel_acceleration") == 0) {
        return s * s * xu;
    }
    if (strcmp(channel, "travel") == 0) {
        return xs - xu;
    }
    return b2 * (1.0 - xu); /* tyre_force */
}

typedef struct linear_run {
    ds_vehicle vehicle;
    ds_model model;
    ds_road road;
    ds_damper damper;
    double c_s;
    ds_channels *ch;
} linear_run;

/* The run the issue asks for: reference quarter car, linear c_s, 200 s log sweep 0.1-20 Hz at constant
 * velocity 0.1 m/s, recorded at 1 kHz for 210 s: a 10 s ring-out tail, over which the body mode
 * (zeta omega_n ~ 2.4 /s) decays by e^-24, far below the sweep's precision. */
static int linear_run_setup(void **state)
{
    linear_run *r = calloc(1, sizeof *r);
    ds_vehicle_default(&r->vehicle, DS_MODEL_QUARTER2);
    r->c_s = 2113.62;
    ds_sim_options opt;
    ds_error err;
    if (ds_model_build(&r->model, &r->vehicle, &err) != DS_OK || ds_damper_linear(&r->damper, r->c_s, &err) != DS_OK ||
        ds_road_sweep(&r->road, 0.1, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.1, &err) != DS_OK) {
        free(r);
        return -1;
    }
    ds_sim_options_default(&opt);
    opt.duration = 210.0;
    opt.rate = 1000.0;
    if (ds_simulate(&r->model, &r->damper, 1, &r->road, &opt, &r->ch, &err) != DS_OK) {
        print_error("simulation failed: %s\n", err.msg);
        free(r);
        return -1;
    }
    *state = r;
    return 0;
}

static int linear_run_teardown(void **state)
{
    linear_run *r = *state;
    ds_channels_free(r->ch);
    free(r);
    return 0;
}

/* Largest relative deviation of the estimate of a channel from the closed form over fmin-15 Hz:
 * complex (|H - H_ref| / |H_ref|) and of the magnitude alone; with_impulses adds the channel's impulses
 * (ds_spectral_run_impulses) to the sweep estimate. */
static void compare_with_closed_form(const linear_run *r, ds_spectral_method method, const char *channel,
                                     double fmin_hz, int with_impulses, double *max_complex, double *max_mag)
{
    const double *u = ds_channels_get(r->ch, "road"), *y = ds_channels_get(r->ch, channel);
    assert_non_null(u);
    assert_non_null(y);
    size_t n = r->ch->n;
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.method = method;
    opt.rate = r->ch->rate;
    opt.fmin_hz = fmin_hz;
    opt.fmax_hz = 15.0;
    opt.nfft = 8192;
    ds_error err;
    ds_spectral *sp = ds_spectral_alloc(n, &opt, &err);
    assert_non_null(sp);
    size_t nb = ds_spectral_bins(sp);
    double *f = malloc(sizeof(double) * nb), *re = malloc(sizeof(double) * nb), *im = malloc(sizeof(double) * nb);
    assert_int_equal(ds_spectral_frequencies(sp, f, nb, &err), DS_OK);
    double t_jump[8];
    size_t n_jump = ds_spectral_run_jumps(&r->model, &r->road, 210.0, t_jump, 8);
    assert_int_equal(n_jump, 2); /* the sweep's start (rate jump) and end (height jump) */
    assert_int_equal(ds_spectral_set_jumps(sp, t_jump, n_jump, &err), DS_OK);
    assert_int_equal(ds_spectral_set_input(sp, u, n, &err), DS_OK);
    double *mag = malloc(sizeof(double) * nb), *ph = malloc(sizeof(double) * nb);
    ds_impulse imp[8];
    size_t n_imp =
        with_impulses ? ds_spectral_run_impulses(&r->model, &r->damper, &r->road, 210.0, channel, imp, 8) : 0;
    assert_true(n_imp <= 8);
    assert_int_equal(ds_spectral_estimate_impulsive(sp, y, n, imp, n_imp, mag, ph, NULL, nb, &err), DS_OK);
    for (size_t k = 0; k < nb; k++) {
        re[k] = mag[k] * cos(ph[k] * PI / 180.0);
        im[k] = mag[k] * sin(ph[k] * PI / 180.0);
    }
    free(mag);
    free(ph);
    *max_complex = 0.0;
    *max_mag = 0.0;
    for (size_t k = 0; k < nb; k++) {
        double complex ref = quarter2_closed_form(&r->vehicle, r->c_s, f[k], channel);
        double complex h = re[k] + I * im[k];
        *max_complex = fmax(*max_complex, cabs(h - ref) / cabs(ref));
        *max_mag = fmax(*max_mag, fabs(cabs(h) - cabs(ref)) / cabs(ref));
    }
    ds_spectral_free(sp);
    free(f);
    free(re);
    free(im);
}

static void sweep_estimate_of_linear_car_matches_closed_form_within_0p2_percent(void **state)
{
    const linear_run *r = *state;
    static const char *const channels[] = {"body_displacement", "tyre_force"};
    for (size_t c = 0; c < 2; c++) {
        double ec, em;
        compare_with_closed_form(r, DS_SPECTRAL_SWEEP, channels[c], 0.5, 0, &ec, &em);
        print_message("sweep estimate of %s, 0.5-15 Hz: max complex rel. error %.3g, magnitude %.3g\n", channels[c], ec,
                      em);
        ds_check_abs(ec, MOVE(TOL_SWEEP_VS_ANALYTIC), TOL_SWEEP_VS_ANALYTIC, "sweep %s complex error", channels[c]);
    }
}

static void sweep_estimate_with_run_impulses_matches_closed_form_in_every_channel_to_1e_4(void **state)
{
    const linear_run *r = *state;
    static const char *const channels[] = {
        "body_displacement", "body_acceleration", "wheel_displacement", "wheel_acceleration", "travel", "tyre_force"};
    for (size_t c = 0; c < 6; c++) {
        double ec, em;
        compare_with_closed_form(r, DS_SPECTRAL_SWEEP, channels[c], 0.5, 1, &ec, &em);
        print_message("sweep estimate with impulses of %s, 0.5-15 Hz: max complex rel. error %.3g\n", channels[c], ec);
        ds_check_abs(ec, MOVE(TOL_SWEEP_IMPULSES), TOL_SWEEP_IMPULSES, "sweep %s complex error", channels[c]);
    }
    ds_impulse imp[4];
    assert_int_equal(ds_spectral_run_impulses(&r->model, &r->damper, &r->road, 210.0, "body_displacement", imp, 4), 0);
    assert_int_equal(ds_spectral_run_impulses(&r->model, &r->damper, &r->road, 210.0, "tyre_force", imp, 4), 1);
    ds_road_jet left;
    ds_road_eval_left(&r->road, 200.0, &left);
    ds_check_rel(imp[0].t, 200.0, 0.0, "the impulse sits at the sweep's end");
    ds_check_rel(imp[0].weight, -r->vehicle.c_t * left.y, 1e-15, "c_t times the height jump");
}

/* Largest complex relative deviation of the sweep estimate (jumps and impulses included) of each named
 * channel of a run from ds_frf_compute over fmin-fmax; the reference picks coordinate, tyre or travel. */
typedef enum frf_pick { PICK_Q, PICK_TYRE, PICK_TRAVEL } frf_pick;

static double sweep_vs_frf(const ds_model *model, const ds_damper dampers[], const ds_road *road, double duration,
                           const ds_channels *ch, const char *input, const char *channel, frf_pick pick,
                           size_t index, double fmin_hz, double fmax_hz)
{
    size_t n = ch->n;
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.rate = ch->rate;
    opt.fmin_hz = fmin_hz;
    opt.fmax_hz = fmax_hz;
    ds_error err;
    ds_spectral *sp = ds_spectral_alloc(n, &opt, &err);
    assert_non_null(sp);
    size_t nb = ds_spectral_bins(sp);
    double *f = malloc(sizeof(double) * nb), *mag = malloc(sizeof(double) * nb), *ph = malloc(sizeof(double) * nb);
    ds_frf_point *pts = malloc(sizeof(ds_frf_point) * nb);
    double t_jump[DS_SPECTRAL_MAX_JUMPS];
    size_t n_jump = ds_spectral_run_jumps(model, road, duration, t_jump, DS_SPECTRAL_MAX_JUMPS);
    ds_impulse imp[DS_SPECTRAL_MAX_JUMPS];
    size_t n_imp = ds_spectral_run_impulses(model, dampers, road, duration, channel, imp, DS_SPECTRAL_MAX_JUMPS);
    assert_int_equal(ds_spectral_frequencies(sp, f, nb, &err), DS_OK);
    assert_int_equal(ds_spectral_set_jumps(sp, t_jump, n_jump, &err), DS_OK);
    assert_int_equal(ds_spectral_set_input(sp, ds_channels_get(ch, input), n, &err), DS_OK);
    const double *y = ds_channels_get(ch, channel);
    assert_non_null(y);
    assert_int_equal(ds_spectral_estimate_impulsive(sp, y, n, imp, n_imp, mag, ph, NULL, nb, &err), DS_OK);
    assert_int_equal(
        ds_frf_compute(model, dampers, model->n_mounts, road->anti_phase, f, nb, pts, NULL, &err), DS_OK);
    double worst = 0.0;
    for (size_t k = 0; k < nb; k++) {
        const ds_frf_point *p = &pts[k];
        double complex ref = pick == PICK_Q      ? p->q_re[index] + I * p->q_im[index]
                             : pick == PICK_TYRE ? p->tyre_re[index] + I * p->tyre_im[index]
                                                 : p->travel_re[index] + I * p->travel_im[index];
        double complex h = mag[k] * cexp(I * ph[k] * PI / 180.0);
        worst = fmax(worst, cabs(h - ref) / cabs(ref));
    }
    ds_spectral_free(sp);
    free(f);
    free(mag);
    free(ph);
    free(pts);
    return worst;
}

static void sweep_estimate_of_linear_quarter_car_matches_ds_frf_compute(void **state)
{
    const linear_run *r = *state;
    double body = sweep_vs_frf(&r->model, &r->damper, &r->road, 210.0, r->ch, "road", "body_displacement", PICK_Q, 0,
                               0.5, 15.0);
    double tyre =
        sweep_vs_frf(&r->model, &r->damper, &r->road, 210.0, r->ch, "road", "tyre_force", PICK_TYRE, 0, 0.5, 15.0);
    double travel =
        sweep_vs_frf(&r->model, &r->damper, &r->road, 210.0, r->ch, "road", "travel", PICK_TRAVEL, 0, 0.5, 15.0);
    print_message("sweep vs ds_frf_compute, 0.5-15 Hz: body %.3g, tyre force %.3g, travel %.3g\n", body, tyre,
                  travel);
    ds_check_abs(body, MOVE(TOL_SWEEP_IMPULSES), TOL_SWEEP_IMPULSES, "body displacement vs ds_frf_compute");
    ds_check_abs(tyre, MOVE(TOL_SWEEP_IMPULSES), TOL_SWEEP_IMPULSES, "tyre force vs ds_frf_compute");
    ds_check_abs(travel, MOVE(TOL_SWEEP_IMPULSES), TOL_SWEEP_IMPULSES, "travel vs ds_frf_compute");
}

static void sweep_estimate_of_half_roll_anti_phase_matches_ds_frf_compute(void **state)
{
    (void)state;
    /* Thesis section 3.6 load case: wheels in anti-phase excite roll; linear dampers, 60 s log sweep
     * 0.5-15 Hz at 0.1 m/s, 20 s tail (the roll mode decays by e^-40 or faster over it). */
    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_HALF_ROLL);
    ds_model model;
    ds_damper d[2];
    ds_road road;
    ds_error err;
    assert_int_equal(ds_model_build(&model, &veh, &err), DS_OK);
    assert_int_equal(ds_damper_linear(&d[0], 2113.62, &err), DS_OK);
    d[1] = d[0];
    assert_int_equal(ds_road_sweep(&road, 0.5, 15.0, 60.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.1, &err), DS_OK);
    road.anti_phase = 1;
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 80.0;
    ds_channels *ch = NULL;
    assert_int_equal(ds_simulate(&model, d, 2, &road, &opt, &ch, &err), DS_OK);
    static const struct {
        const char *channel;
        frf_pick pick;
        size_t index;
    } cases[] = {{"roll", PICK_Q, 1},
                 {"left_wheel_displacement", PICK_Q, 2},
                 {"right_wheel_displacement", PICK_Q, 3},
                 {"left_tyre_force", PICK_TYRE, 0},
                 {"right_travel", PICK_TRAVEL, 1}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        double e = sweep_vs_frf(&model, d, &road, 80.0, ch, "left_road", cases[k].channel, cases[k].pick,
                                cases[k].index, 1.0, 14.0);
        print_message("half-roll anti-phase sweep vs ds_frf_compute, 1-14 Hz: %s %.3g\n", cases[k].channel, e);
        ds_check_abs(e, MOVE(TOL_SWEEP_IMPULSES), TOL_SWEEP_IMPULSES, "%s vs ds_frf_compute", cases[k].channel);
    }
    ds_channels_free(ch);
}

static void welch_estimate_of_linear_car_is_within_5_percent_of_closed_form_body_and_tyre_above_1p3_hz(void **state)
{
    const linear_run *r = *state;
    /* The tyre force rises like f^2 into the body resonance, and Welch's smearing over the Hann main lobe
     * (+-0.24 Hz) biases it there by more than the bar: 7.2 % at 0.61 Hz. The bar holds for the tyre force
     * from 1.3 Hz, for the body displacement over the whole 0.5-15 Hz. */
    static const char *const channels[] = {"body_displacement", "tyre_force"};
    static const double fmin[] = {0.5, 1.3};
    for (size_t c = 0; c < 2; c++) {
        double ec, em, em_all, ec_all;
        compare_with_closed_form(r, DS_SPECTRAL_WELCH, channels[c], fmin[c], 0, &ec, &em);
        compare_with_closed_form(r, DS_SPECTRAL_WELCH, channels[c], 0.5, 0, &ec_all, &em_all);
        print_message("welch estimate (nfft 8192) of %s: max magnitude rel. error %.3g over %g-15 Hz, %.3g over "
                      "0.5-15 Hz (complex %.3g)\n",
                      channels[c], em, fmin[c], em_all, ec_all);
        ds_check_abs(em, MOVE(TOL_WELCH_VS_ANALYTIC), TOL_WELCH_VS_ANALYTIC, "welch %s magnitude error", channels[c]);
    }
}

static void welch_estimate_of_simulated_run_equals_naive_implementation(void **state)
{
    const linear_run *r = *state;
    const double *u = ds_channels_get(r->ch, "road"), *y = ds_channels_get(r->ch, "body_displacement");
    size_t n = r->ch->n;
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.method = DS_SPECTRAL_WELCH;
    opt.fmin_hz = 0.5;
    opt.fmax_hz = 15.0;
    ds_spectral *sp = ds_spectral_alloc(n, &opt, NULL);
    assert_non_null(sp);
    size_t nb = ds_spectral_bins(sp);
    double *f = malloc(sizeof(double) * nb), *re = malloc(sizeof(double) * nb), *im = malloc(sizeof(double) * nb);
    double *coh = malloc(sizeof(double) * nb), *coh_n = malloc(sizeof(double) * nb);
    double complex *h_n = malloc(sizeof(double complex) * nb);
    assert_int_equal(ds_spectral_frequencies(sp, f, nb, NULL), DS_OK);
    assert_int_equal(ds_spectral_set_input(sp, u, n, NULL), DS_OK);
    assert_int_equal(ds_spectral_estimate_complex(sp, y, n, re, im, nb, NULL), DS_OK);
    assert_int_equal(ds_spectral_estimate(sp, y, n, NULL, NULL, coh, nb, NULL), DS_OK);
    size_t k_lo = (size_t)llround(f[0] * 8192.0 / r->ch->rate);
    naive_welch(u, y, n, 8192, 0.5, 1, 0, k_lo, nb, h_n, coh_n);
    double worst = 0.0;
    for (size_t k = 0; k < nb; k++) {
        double e = cabs((re[k] + I * im[k]) - h_n[k]) / cabs(h_n[k]);
        worst = fmax(worst, e);
        ds_check_abs(e, MOVE(TOL_WELCH_NAIVE), TOL_WELCH_NAIVE, "H1 vs naive at %g Hz", f[k]);
        ds_check_abs(coh[k], coh_n[k] + MOVE(TOL_WELCH_NAIVE), TOL_WELCH_NAIVE, "coherence vs naive at %g Hz", f[k]);
    }
    print_message("welch vs naive on the simulated run: max rel. difference %.3g over %zu bins\n", worst, nb);
    ds_spectral_free(sp);
    free(f);
    free(re);
    free(im);
    free(coh);
    free(coh_n);
    free(h_n);
}

/* A missing record (a channel the run does not have) is an error naming it, not a crash. */
static void missing_input_or_output_is_named(void **state)
{
    (void)state;
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    ds_error err;
    ds_spectral *sp = ds_spectral_alloc(1024, &opt, &err);
    assert_non_null(sp);
    assert_int_equal(ds_spectral_set_input(sp, NULL, 1024, &err), DS_EINVAL);
    assert_string_equal(err.param, "input");
    ds_spectral_free(sp);
}

/* The run-level calls equal the corrections wired by hand (jumps on the input, impulses on the output),
 * bit for bit, and name a channel the run lacks. */
static void run_level_estimate_equals_the_hand_wired_corrections(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model m;
    ds_error err;
    assert_int_equal(ds_model_build(&m, &v, &err), DS_OK);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 2113.62, &err), DS_OK);
    ds_road r;
    assert_int_equal(ds_road_sweep(&r, 0.5, 10.0, 20.0, DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT, 0.01, &err), DS_OK);
    ds_sim_options o;
    ds_sim_options_default(&o);
    o.duration = 30.0;
    o.rate = 200.0;
    ds_channels *ch = NULL;
    assert_int_equal(ds_simulate(&m, &d, 1, &r, &o, &ch, &err), DS_OK);
    ds_spectral_options so;
    ds_spectral_options_default(&so);
    so.rate = o.rate;
    ds_spectral *a = ds_spectral_alloc(ch->n, &so, &err), *b = ds_spectral_alloc(ch->n, &so, &err);
    assert_non_null(a);
    assert_non_null(b);
    size_t nb = ds_spectral_bins(a);
    double *ha = malloc(2 * nb * sizeof *ha), *hb = ha + nb;
    double t_jump[DS_SPECTRAL_MAX_JUMPS];
    size_t n_jump = ds_spectral_run_jumps(&m, &r, o.duration, t_jump, DS_SPECTRAL_MAX_JUMPS);
    ds_impulse imp[DS_SPECTRAL_MAX_JUMPS];
    size_t n_imp = ds_spectral_run_impulses(&m, &d, &r, o.duration, "tyre_force", imp, DS_SPECTRAL_MAX_JUMPS);
    assert_true(n_imp > 0); /* the sweep's end jump goes through the tyre damping */
    assert_int_equal(ds_spectral_set_jumps(a, t_jump, n_jump, &err), DS_OK);
    assert_int_equal(ds_spectral_set_input(a, ds_channels_get(ch, "road"), ch->n, &err), DS_OK);
    assert_int_equal(ds_spectral_estimate_impulsive(a, ds_channels_get(ch, "tyre_force"), ch->n, imp, n_imp, ha, NULL,
                                                    NULL, nb, &err),
                     DS_OK);
    assert_int_equal(ds_spectral_set_run_input(b, &m, &r, ch, "road", &err), DS_OK);
    assert_int_equal(ds_spectral_estimate_run(b, &m, &d, &r, ch, "tyre_force", hb, NULL, NULL, nb, &err), DS_OK);
    assert_memory_equal(ha, hb, nb * sizeof *ha);
    assert_int_equal(ds_spectral_estimate_run(b, &m, &d, &r, ch, "no_such_channel", hb, NULL, NULL, nb, &err),
                     DS_EINVAL);
    assert_string_equal(err.param, "output");
    free(ha);
    ds_spectral_free(a);
    ds_spectral_free(b);
    ds_channels_free(ch);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(missing_input_or_output_is_named),
        cmocka_unit_test(run_level_estimate_equals_the_hand_wired_corrections),
        cmocka_unit_test(sweep_estimate_of_filter_equals_its_closed_form),
        cmocka_unit_test(sweep_phase_of_a_delay_is_minus_360_f_d_over_rate),
        cmocka_unit_test(declared_jumps_make_the_sweep_estimate_second_order_accurate),
        cmocka_unit_test(welch_equals_naive_implementation_hann_half_overlap),
        cmocka_unit_test(welch_equals_naive_implementation_rect_odd_overlap_linear_detrend),
        cmocka_unit_test(welch_coherence_is_one_for_a_pure_gain),
        cmocka_unit_test(welch_psd_integrates_to_the_signal_variance),
        cmocka_unit_test(hann_welch_psd_integrates_to_windowed_power_and_to_a2_over_2_plus_sigma2),
        cmocka_unit_test(tone_band_rms_from_psd_is_amplitude_over_sqrt2_inside_its_band),
        cmocka_unit_test(alloc_rejects_bad_options_naming_them),
        cmocka_unit_test(estimate_needs_an_input_and_matching_lengths),
        cmocka_unit_test(workspaces_in_parallel_threads_give_the_serial_result),
    };
    const struct CMUnitTest simulated[] = {
        cmocka_unit_test(sweep_estimate_of_linear_car_matches_closed_form_within_0p2_percent),
        cmocka_unit_test(sweep_estimate_with_run_impulses_matches_closed_form_in_every_channel_to_1e_4),
        cmocka_unit_test(sweep_estimate_of_linear_quarter_car_matches_ds_frf_compute),
        cmocka_unit_test(sweep_estimate_of_half_roll_anti_phase_matches_ds_frf_compute),
        cmocka_unit_test(welch_estimate_of_linear_car_is_within_5_percent_of_closed_form_body_and_tyre_above_1p3_hz),
        cmocka_unit_test(welch_estimate_of_simulated_run_equals_naive_implementation),
    };
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    failed +=
        cmocka_run_group_tests_name("simulated_linear_quarter_car", simulated, linear_run_setup, linear_run_teardown);
    return failed;
}
