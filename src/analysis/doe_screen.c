/* doe_screen.c: screening reads of an unreplicated two-level factorial: Lenth's pseudo standard error
 * (which effects stand out of the noise the small ones make) and factors the runs never exercised
 * (a knee the damper never reaches at either level: the runs that differ in it are identical).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>

#include <dampspec/doe.h>

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of v[0..n), n >= 1, sorted in place. */
static double median(double v[], size_t n)
{
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

ds_status ds_doe_lenth_compute(const double effects[], size_t m, ds_doe_lenth *out, ds_error *err)
{
    if (m < 3 || m > DS_DOE_LENTH_MAX) {
        return ds_error_set(err, DS_EINVAL, "m", (double)m,
                            "m = %zu effects: Lenth's pseudo standard error needs 3 to %d", m, DS_DOE_LENTH_MAX);
    }
    double a[DS_DOE_LENTH_MAX], t[DS_DOE_LENTH_MAX];
    for (size_t j = 0; j < m; j++) {
        if (!isfinite(effects[j])) {
            return ds_error_set(err, DS_EINVAL, "effects", effects[j],
                                "effect %zu is not finite: Lenth's pseudo standard error needs every effect", j + 1);
        }
        a[j] = fabs(effects[j]);
    }
    memcpy(t, a, m * sizeof *a);
    const double s0 = 1.5 * median(t, m);
    size_t n = 0;
    for (size_t j = 0; j < m; j++) {
        if (a[j] < 2.5 * s0) {
            t[n++] = a[j];
        }
    }
    ds_doe_lenth r;
    r.df = (double)m / 3.0;
    r.pse = n > 0 ? 1.5 * median(t, n) : 0.0; /* s0 = 0 (most effects exactly 0): nothing to trim to */
    r.t_me = gsl_cdf_tdist_Pinv(0.975, r.df);
    r.t_sme = gsl_cdf_tdist_Pinv(0.5 * (1.0 + pow(0.95, 1.0 / (double)m)), r.df);
    if (!isfinite(r.t_me) || !isfinite(r.t_sme)) {
        return ds_error_set(err, DS_ENUMERIC, "m", (double)m, "Student t quantile for %g degrees of freedom failed",
                            r.df);
    }
    r.me = r.t_me * r.pse;
    r.sme = r.t_sme * r.pse;
    *out = r;
    return DS_OK;
}

/* 1 when some finite response differs between runs that differ only in factor i; 0 when none does;
 * -1 when no response is finite in every run. */
static int factor_moves(const ds_doe_result *r, size_t factor)
{
    const size_t bit = (size_t)1 << factor;
    int compared = 0;
    for (size_t j = 0; j < r->n_responses; j++) {
        double y_max = 0;
        int finite = 1;
        for (size_t run = 0; run < r->n_runs; run++) {
            double y = r->values[run * r->n_responses + j];
            finite = finite && isfinite(y);
            y_max = fmax(y_max, fabs(y));
        }
        if (!finite) {
            continue; /* an undefined response says nothing either way */
        }
        for (size_t run = 0; run < r->n_runs; run++) {
            if (run & bit) {
                continue;
            }
            double lo = r->values[run * r->n_responses + j], hi = r->values[(run | bit) * r->n_responses + j];
            if (fabs(hi - lo) > DS_DOE_ROUNDING_REL * y_max) {
                return 1;
            }
        }
        compared = 1;
    }
    return compared ? 0 : -1;
}

int ds_doe_factor_unexercised(const ds_doe_result *r, size_t factor)
{
    if (r == NULL || factor >= r->k || r->n_responses == 0 || factor_moves(r, factor) != 0) {
        return 0;
    }
    /* Responses that no factor moves (a static final value) are inert; that says nothing of the factor. */
    for (size_t i = 0; i < r->k; i++) {
        if (i != factor && factor_moves(r, i) == 1) {
            return 1;
        }
    }
    return 0;
}
