/* test_number_text.c: the one strict number reader and the shortest round-trip writer (number_text.h),
 * and the "did you mean" rule (suggest.h): C decimals accepted and everything strtod alone would take
 * besides (hex, inf, nan, trailing text, blanks) refused; every written number reads back to the same
 * bits (checked over 100000 random doubles of every magnitude, read back by the C library's strtod as
 * well as by ds_number_parse); typos within a third of a name guessed, far words not.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include <dampspec/number_text.h>
#include <dampspec/suggest.h>

#include "ds_check.h"

static void c_decimals_are_read(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        double value;
    } ok[] = {{"0", 0.0},       {"-1.25e-3", -1.25e-3}, {"+7", 7.0},   {".5", 0.5},        {"5.", 5.0},
              {"2113.62", 2113.62}, {"1E3", 1000.0},     {"1e-320", 1e-320}, {"-0", -0.0}, {"1e+308", 1e308}};
    for (size_t k = 0; k < sizeof ok / sizeof ok[0]; k++) {
        double x = NAN;
        assert_int_equal(ds_number_parse(ok[k].text, &x), 1);
        assert_true(x == ok[k].value);
    }
    double x = 0.0;
    assert_int_equal(ds_number_parse("-0", &x), 1);
    assert_true(signbit(x));
    /* a field of a list: only its first len bytes */
    assert_int_equal(ds_number_parse_n("0.5,1,10", 3, &x), 1);
    assert_true(x == 0.5);
}

static void everything_else_is_refused(void **state)
{
    (void)state;
    static const char *const bad[] = {"",     " 1",   "1 ",   "0x10", "inf",  "nan", "-inf", "1e",  "e5",   ".",
                                      "1.2.3", "1,5", "1e999", "--5", "+-5",  "5kg", "1e5.5", "0x1p3", "infinity"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        double x = 42.0;
        assert_int_equal(ds_number_parse(bad[k], &x), 0);
        assert_true(x == 42.0); /* untouched */
    }
    double x = 0.0;
    assert_int_equal(ds_number_parse(NULL, &x), 0);
    assert_int_equal(ds_number_parse_n("0.5,1", 4, &x), 0); /* "0.5," */
}

static uint64_t bits(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static void written_numbers_read_back_exactly(void **state)
{
    (void)state;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 7);
    char buf[32];
    for (int k = 0; k < 100000; k++) {
        /* random bits: every exponent and mantissa, subnormals included; non-finite ones skipped */
        uint64_t u = ((uint64_t)gsl_rng_get(r) << 32) ^ (uint64_t)gsl_rng_get(r);
        double x;
        memcpy(&x, &u, sizeof x);
        if (!isfinite(x)) {
            continue;
        }
        ds_number_format(buf, sizeof buf, x);
        double y = NAN;
        assert_int_equal(ds_number_parse(buf, &y), 1);
        assert_true(bits(y) == bits(x));
        assert_true(bits(strtod(buf, NULL)) == bits(x));
    }
    gsl_rng_free(r);
    /* shortest: 15 digits where they round-trip, 17 where not */
    assert_string_equal(ds_number_format(buf, sizeof buf, 0.1), "0.1");
    assert_string_equal(ds_number_format(buf, sizeof buf, 2113.62), "2113.62");
    assert_string_equal(ds_number_format(buf, sizeof buf, 1.0 / 3.0), "0.33333333333333331");
    assert_string_equal(ds_number_format(buf, sizeof buf, NAN), "nan");
    assert_string_equal(ds_number_format(buf, sizeof buf, -INFINITY), "-inf");
}

static void typos_are_guessed_far_words_not(void **state)
{
    (void)state;
    static const char *const opts[] = {"fmin", "fmax", "points", "model", "knee", "duration"};
    const size_t n = sizeof opts / sizeof opts[0];
    assert_string_equal(ds_suggest("fmx", opts, n), "fmax");
    assert_string_equal(ds_suggest("modle", opts, n), "model"); /* a swap is one edit */
    assert_string_equal(ds_suggest("MODEL", opts, n), "model");
    assert_string_equal(ds_suggest("duraton", opts, n), "duration");
    assert_null(ds_suggest("response", opts, n));
    assert_null(ds_suggest("frequency", opts, n));
    assert_null(ds_suggest("x", opts, n)); /* a one-letter word is not a typo of anything */
    assert_int_equal(ds_edit_distance("kitten", "sitting"), 3);
    assert_int_equal(ds_edit_distance("ab", "ba"), 1);
    assert_int_equal(ds_edit_distance("", "abc"), 3);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(c_decimals_are_read),
        cmocka_unit_test(everything_else_is_refused),
        cmocka_unit_test(written_numbers_read_back_exactly),
        cmocka_unit_test(typos_are_guessed_far_words_not),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
