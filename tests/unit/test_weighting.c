/* test_weighting.c: the ISO 2631-1 weightings Wk and Wd against an independent evaluation of the
 * standard's filter formulas (tests/ref/gen/weighting_iso2631.py, Python complex arithmetic on the filters
 * written as polynomial ratios) at every one-third-octave centre 0.5-80 Hz, to 1e-9; the weighted RMS of a
 * pure sine against |W(f)| A / sqrt 2; and the name parser.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/weighting.h>

#include "ds_check.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Both sides evaluate the same closed form in double precision: agreement to rounding (~1e-15), 1e-9 is the
 * issue's bar. */
#define MAG_RTOL 1e-9
/* The fast convolution is the analog filter's exact steady state for a sine, up to the impulse response's tail
 * that wraps in the padded record and the start transient left in the second half: measured 3e-12 (1 Hz Wk);
 * 1e-9 leaves margin and still fails for a weighting parameter off by 1e-6. */
#define SINE_RTOL 1e-9

static void test_magnitude_against_reference(void **state)
{
    (void)state;
    char path[512];
    snprintf(path, sizeof path, "%s/ref/weighting_iso2631.csv", DS_TEST_DATA_DIR);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[256];
    size_t rows = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        double fr, wk, wd;
        if (line[0] == '#' || sscanf(line, "%lf,%lf,%lf", &fr, &wk, &wd) != 3) {
            continue;
        }
        ds_check_rel(ds_weighting_mag(DS_WEIGHTING_WK, fr), wk, MAG_RTOL, "|Wk(%g Hz)|", fr);
        ds_check_rel(ds_weighting_mag(DS_WEIGHTING_WD, fr), wd, MAG_RTOL, "|Wd(%g Hz)|", fr);
        rows++;
    }
    fclose(f);
    assert_int_equal(rows, 23); /* 0.5 ... 80 Hz: 23 one-third-octave centres */
}

/* The standard's own table of rounded factors (ISO 2631-1 Table 3, x 1000), as a second check that the
 * parameters are the standard's: 1 Hz Wk 482, 5 Hz Wk 1039 (the table rounds the exact centres), 80 Hz Wk 132;
 * Wd 1 Hz 1011, 8 Hz 253; at the nominal frequencies, to the table's rounding. */
static void test_magnitude_against_standard_table(void **state)
{
    (void)state;
    ds_check_rel(ds_weighting_mag(DS_WEIGHTING_WK, 1.0), 0.482, 2e-3, "Wk 1 Hz");
    ds_check_rel(ds_weighting_mag(DS_WEIGHTING_WK, 10.0), 0.988, 2e-3, "Wk 10 Hz");
    ds_check_rel(ds_weighting_mag(DS_WEIGHTING_WK, 80.0), 0.132, 5e-3, "Wk 80 Hz");
    ds_check_rel(ds_weighting_mag(DS_WEIGHTING_WD, 1.0), 1.011, 2e-3, "Wd 1 Hz");
    ds_check_rel(ds_weighting_mag(DS_WEIGHTING_WD, 8.0), 0.253, 1e-2, "Wd 8 Hz");
}

static void test_sine_rms(void **state)
{
    (void)state;
    const double rate = 512.0, A = 0.7;
    const size_t n = 40 * 512; /* 40 s */
    double *a = malloc(n * sizeof *a), *w = malloc(n * sizeof *w);
    assert_non_null(a);
    assert_non_null(w);
    const double freqs[] = {1.0, 4.0, 12.5, 50.0};
    for (int kind = 0; kind < 2; kind++) {
        for (size_t q = 0; q < sizeof freqs / sizeof freqs[0]; q++) {
            const double f = freqs[q];
            for (size_t i = 0; i < n; i++) {
                a[i] = A * sin(2.0 * M_PI * f * (double)i / rate);
            }
            assert_int_equal(ds_weighting_apply((ds_weighting_kind)kind, a, n, rate, w, NULL), DS_OK);
            /* RMS over whole periods in the second half, after the start transient has rung out. */
            double s2 = 0.0;
            size_t m = 0;
            for (size_t i = n / 2; i < n - (size_t)(4 * rate); i++, m++) {
                s2 += w[i] * w[i];
            }
            double expect = ds_weighting_mag((ds_weighting_kind)kind, f) * A / sqrt(2.0);
            ds_check_rel(sqrt(s2 / (double)m), expect, SINE_RTOL, "%s sine %g Hz RMS",
                         ds_weighting_name((ds_weighting_kind)kind), f);
        }
    }
    free(a);
    free(w);
}

static void test_parse_and_errors(void **state)
{
    (void)state;
    ds_weighting_kind k;
    assert_int_equal(ds_weighting_parse("wk", &k, NULL), DS_OK);
    assert_int_equal(k, DS_WEIGHTING_WK);
    assert_int_equal(ds_weighting_parse("wd", &k, NULL), DS_OK);
    assert_int_equal(k, DS_WEIGHTING_WD);
    ds_error err;
    assert_int_equal(ds_weighting_parse("wb", &k, &err), DS_EINVAL);
    assert_string_equal(err.param, "weighting");
    double a[4] = {0}, out[4];
    assert_int_equal(ds_weighting_apply(DS_WEIGHTING_WK, a, 1, 100.0, out, &err), DS_EINVAL);
    assert_int_equal(ds_weighting_apply(DS_WEIGHTING_WK, a, 4, 0.0, out, &err), DS_EINVAL);
    assert_string_equal(err.param, "rate");
    assert_true(ds_weighting_mag(DS_WEIGHTING_WK, 0.0) == 0.0);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_magnitude_against_reference),
        cmocka_unit_test(test_magnitude_against_standard_table),
        cmocka_unit_test(test_sine_rms),
        cmocka_unit_test(test_parse_and_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
