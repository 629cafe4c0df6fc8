/* weighting.c: ISO 2631-1 frequency weightings Wk and Wd from the standard's filter definitions
 * (include/dampspec/weighting.h), as a complex transfer function and applied to a record by fast
 * convolution (GSL radix-2 FFT, zero-padded to at least twice the record so the weighting's impulse response does not
 * wrap around onto the start).
 * SPDX-License-Identifier: MIT */
#include <dampspec/weighting.h>

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_halfcomplex.h>
#include <gsl/gsl_fft_real.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The standard's parameters (ISO 2631-1, Annex A, table of weighting parameters); f5 = 0 means no step. */
typedef struct weighting_params {
    double f1, f2, f3, f4, q4, f5, q5, f6, q6;
} weighting_params;

static const weighting_params PARAMS[DS_WEIGHTING_COUNT] = {
    [DS_WEIGHTING_WK] = {0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91},
    [DS_WEIGHTING_WD] = {0.4, 100.0, 2.0, 2.0, 0.63, 0.0, 0.0, 0.0, 0.0},
};

const char *ds_weighting_name(ds_weighting_kind kind)
{
    switch (kind) {
    case DS_WEIGHTING_WK:
        return "wk";
    case DS_WEIGHTING_WD:
        return "wd";
    default:
        return "?";
    }
}

ds_status ds_weighting_parse(const char *text, ds_weighting_kind *kind, ds_error *err)
{
    if (text != NULL) {
        for (int k = 0; k < DS_WEIGHTING_COUNT; k++) {
            if (strcmp(text, ds_weighting_name((ds_weighting_kind)k)) == 0) {
                *kind = (ds_weighting_kind)k;
                return DS_OK;
            }
        }
    }
    return ds_error_set(err, DS_EINVAL, "weighting", NAN,
                        "weighting '%s': accepted wk (ISO 2631-1 vertical) or wd (horizontal)",
                        text ? text : "(null)");
}

static double complex weighting_at(ds_weighting_kind kind, double f_hz)
{
    if (!(f_hz > 0.0) || kind < 0 || kind >= DS_WEIGHTING_COUNT) {
        return 0.0;
    }
    const weighting_params *pp = &PARAMS[kind];
    const double complex p = I * 2.0 * M_PI * f_hz;
    const double w1 = 2.0 * M_PI * pp->f1, w2 = 2.0 * M_PI * pp->f2;
    const double w3 = 2.0 * M_PI * pp->f3, w4 = 2.0 * M_PI * pp->f4;
    /* Band limiting: Butterworth high pass (w1) and low pass (w2), both second order. */
    const double complex hh = 1.0 / (1.0 + M_SQRT2 * w1 / p + (w1 / p) * (w1 / p));
    const double complex hl = 1.0 / (1.0 + M_SQRT2 * p / w2 + (p / w2) * (p / w2));
    /* Acceleration-velocity transition: proportional to acceleration below f3, to velocity above f4. */
    const double complex ht = (1.0 + p / w3) / (1.0 + p / (pp->q4 * w4) + (p / w4) * (p / w4));
    double complex hs = 1.0;
    if (pp->f5 > 0.0) {
        /* Upward step, normalised to 1 at high frequency. */
        const double w5 = 2.0 * M_PI * pp->f5, w6 = 2.0 * M_PI * pp->f6;
        hs = (1.0 + p / (pp->q5 * w5) + (p / w5) * (p / w5)) / (1.0 + p / (pp->q6 * w6) + (p / w6) * (p / w6)) *
             ((w5 / w6) * (w5 / w6));
    }
    return hh * hl * ht * hs;
}

void ds_weighting_response(ds_weighting_kind kind, double f_hz, double *re, double *im)
{
    double complex w = weighting_at(kind, f_hz);
    if (re != NULL) {
        *re = creal(w);
    }
    if (im != NULL) {
        *im = cimag(w);
    }
}

double ds_weighting_mag(ds_weighting_kind kind, double f_hz)
{
    return cabs(weighting_at(kind, f_hz));
}

ds_status ds_weighting_apply(ds_weighting_kind kind, const double a[], size_t n, double rate, double out[],
                             ds_error *err)
{
    if (a == NULL || out == NULL || n < 2) {
        return ds_error_set(err, DS_EINVAL, "n", (double)n, "weighting needs a record of at least 2 samples (got %zu)",
                            n);
    }
    if (!(rate > 0.0) || !isfinite(rate)) {
        return ds_error_set(err, DS_EINVAL, "rate", rate, "rate = %g Hz: must be a finite number > 0", rate);
    }
    if (kind < 0 || kind >= DS_WEIGHTING_COUNT) {
        return ds_error_set(err, DS_EINVAL, "weighting", (double)kind, "weighting %d: unknown", (int)kind);
    }
    /* Padded length: a power of two >= 2 n, so the circular convolution is the linear one up to the part of
     * the impulse response beyond n samples (the 0.4 Hz high pass rings out in a few seconds). GSL's radix-2
     * real transform needs no planner, so this is safe from any thread. */
    size_t m = 2;
    while (m < 2 * n) {
        m *= 2;
    }
    double *buf = malloc(m * sizeof *buf);
    if (buf == NULL) {
        return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the weighting of %zu samples", n);
    }
    memcpy(buf, a, n * sizeof *buf);
    memset(buf + n, 0, (m - n) * sizeof *buf);
    int rc = gsl_fft_real_radix2_transform(buf, 1, m);
    if (rc != GSL_SUCCESS) {
        free(buf);
        return ds_error_set(err, DS_ENUMERIC, NULL, NAN, "FFT of %zu points failed (%s)", m, gsl_strerror(rc));
    }
    /* Half-complex layout: buf[0] = DC, buf[k] + i buf[m - k] for 0 < k < m/2, buf[m/2] = Nyquist. */
    buf[0] = 0.0; /* W(0) = 0 */
    for (size_t k = 1; k < m / 2; k++) {
        double complex w = weighting_at(kind, (double)k * rate / (double)m);
        double complex x = (buf[k] + I * buf[m - k]) * w;
        buf[k] = creal(x);
        buf[m - k] = cimag(x);
    }
    buf[m / 2] *= creal(weighting_at(kind, 0.5 * rate));
    rc = gsl_fft_halfcomplex_radix2_inverse(buf, 1, m);
    if (rc != GSL_SUCCESS) {
        free(buf);
        return ds_error_set(err, DS_ENUMERIC, NULL, NAN, "inverse FFT of %zu points failed (%s)", m,
                            gsl_strerror(rc));
    }
    memcpy(out, buf, n * sizeof *out);
    free(buf);
    return DS_OK;
}
