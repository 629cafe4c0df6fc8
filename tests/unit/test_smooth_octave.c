/* test_smooth_octave.c: fractional-octave smoothing against a direct (quadratic-time) computation of its
 * definition, a flat spectrum kept flat, the 0 Hz bin, non-finite bins and bad input.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>

#include <dampspec/spectral.h>

#include "ds_check.h"

/* Sums of up to ~2000 squares in the same order as the direct computation, but the window may start at a
 * different bin order: 1e-12 relative bounds the rounding. A running (slid) sum fails this after the spike. */
#define SLIDE_RTOL 1e-12

enum { N = 2001 };

static void direct(const double f[], const double m[], size_t n, double fraction, double out[])
{
    const double h = pow(2.0, 0.5 * fraction);
    for (size_t k = 0; k < n; k++) {
        if (!(f[k] > 0)) {
            out[k] = m[k];
            continue;
        }
        double sum = 0;
        size_t cnt = 0;
        for (size_t j = 0; j < n; j++) {
            if (f[j] > 0 && f[j] >= f[k] / h && f[j] <= f[k] * h && isfinite(m[j])) {
                sum += m[j] * m[j];
                cnt++;
            }
        }
        out[k] = cnt ? sqrt(sum / (double)cnt) : NAN;
    }
}

static void smoothing_equals_its_definition(void **state)
{
    (void)state;
    static double f[N], m[N], got[N], want[N];
    unsigned long x = 12345;
    for (size_t k = 0; k < N; k++) {
        f[k] = 0.05 * (double)k; /* 0 .. 100 Hz, a 0 Hz bin first */
        x = x * 6364136223846793005ul + 1442695040888963407ul;
        m[k] = 1e-3 * (double)(x >> 40) / (double)(1ul << 24) + (k == 400 ? 5.0 : 0.0); /* noise, one spike */
    }
    m[1000] = NAN;
    const double fractions[3] = {1.0 / 6.0, 1.0 / 3.0, 1.0};
    for (int q = 0; q < 3; q++) {
        assert_int_equal(ds_spectral_smooth_octave(f, m, N, fractions[q], got, NULL), DS_OK);
        direct(f, m, N, fractions[q], want);
        for (size_t k = 0; k < N; k++) {
            ds_check_rel(got[k], want[k], SLIDE_RTOL, "bin %zu, 1/%g octave", k, 1.0 / fractions[q]);
        }
    }
    assert_true(got[0] == m[0]);
}

static void a_flat_spectrum_stays_flat(void **state)
{
    (void)state;
    static double f[N], m[N], out[N];
    for (size_t k = 0; k < N; k++) {
        f[k] = 0.1 * pow(1.003, (double)k); /* log-spaced */
        m[k] = 0.75;
    }
    assert_int_equal(ds_spectral_smooth_octave(f, m, N, 1.0 / 3.0, out, NULL), DS_OK);
    for (size_t k = 0; k < N; k++) {
        ds_check_rel(out[k], 0.75, SLIDE_RTOL, "bin %zu", k);
    }
}

static void bad_input_is_refused(void **state)
{
    (void)state;
    double f[3] = {1, 2, 2}, m[3] = {1, 1, 1}, out[3];
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_spectral_smooth_octave(f, m, 3, 1.0 / 3.0, out, &err), DS_EINVAL);
    assert_string_equal(err.param, "f_hz");
    f[2] = 3;
    assert_int_equal(ds_spectral_smooth_octave(f, m, 3, 0.0, out, &err), DS_EINVAL);
    assert_string_equal(err.param, "fraction");
    assert_int_equal(ds_spectral_smooth_octave(f, m, 3, NAN, out, &err), DS_EINVAL);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(smoothing_equals_its_definition),
        cmocka_unit_test(a_flat_spectrum_stays_flat),
        cmocka_unit_test(bad_input_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
