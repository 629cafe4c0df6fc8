/* test_damper_spec.c: the damper SPEC text (damper_spec.h): every form of the grammar gives the curve
 * its forces say (hand-computed from the slopes and knees), formatting reads back exactly, and every
 * malformed text is a DS_EPARSE naming "damper" that leaves the output untouched.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dampspec/damper.h>
#include <dampspec/damper_spec.h>

#include "ds_check.h"

/* Forces of a straight line or a knee curve are a product and a sum: a few ulps. */
#define FORCE_RTOL (8 * 2.220446049250313e-16)

static ds_damper parse_ok(const char *text)
{
    ds_damper d;
    ds_error err;
    ds_error_clear(&err);
    ds_status st = ds_damper_spec_parse(text, &d, &err);
    if (st != DS_OK) {
        fprintf(stderr, "parse '%s' failed: %s\n", text, err.msg);
    }
    assert_int_equal(st, DS_OK);
    return d;
}

static void bare_number_and_linear_prefix_give_a_linear_curve(void **state)
{
    (void)state;
    const char *forms[] = {"2113.62", "linear:2113.62", "  2113.62  ", "linear: 2113.62"};
    for (size_t i = 0; i < sizeof forms / sizeof forms[0]; i++) {
        ds_damper d = parse_ok(forms[i]);
        assert_int_equal(d.kind, DS_DAMPER_LINEAR);
        ds_check_rel(ds_damper_force(&d, 0.3127), 2113.62 * 0.3127, FORCE_RTOL, "F(0.3127) of '%s'", forms[i]);
        ds_check_rel(ds_damper_force(&d, -0.0419), 2113.62 * -0.0419, FORCE_RTOL, "F(-0.0419) of '%s'", forms[i]);
    }
}

static void both_sides_with_only_ls_give_an_asymmetric_curve(void **state)
{
    (void)state;
    ds_damper d = parse_ok("rebound:2800/compression:1400");
    assert_int_equal(d.kind, DS_DAMPER_ASYMMETRIC);
    ds_check_rel(ds_damper_force(&d, 0.137), 2800.0 * 0.137, FORCE_RTOL, "rebound force");
    ds_check_rel(ds_damper_force(&d, -0.137), -1400.0 * 0.137, FORCE_RTOL, "compression force");
}

static void a_side_with_hs_and_knee_gives_a_knee_curve(void **state)
{
    (void)state;
    ds_damper d = parse_ok("rebound:2800,1100,0.12/compression:1400,650,0.08");
    assert_int_equal(d.kind, DS_DAMPER_KNEE);
    /* Beyond the knee: LS * knee + HS * (v - knee), mirrored in compression. */
    ds_check_rel(ds_damper_force(&d, 0.2), 2800.0 * 0.12 + 1100.0 * (0.2 - 0.12), FORCE_RTOL, "rebound HS");
    ds_check_rel(ds_damper_force(&d, 0.05), 2800.0 * 0.05, FORCE_RTOL, "rebound LS");
    ds_check_rel(ds_damper_force(&d, -0.1), -(1400.0 * 0.08 + 650.0 * (0.1 - 0.08)), FORCE_RTOL, "compression HS");
    ds_check_rel(ds_damper_force(&d, -0.03), -1400.0 * 0.03, FORCE_RTOL, "compression LS");
}

static void sides_may_come_in_either_order(void **state)
{
    (void)state;
    ds_damper a = parse_ok("rebound:2800,1100,0.12/compression:1400,650,0.08");
    ds_damper b = parse_ok(" compression:1400,650,0.08 / rebound:2800,1100,0.12 ");
    for (double v = -0.5; v <= 0.5; v += 0.0371) {
        ds_check_rel(ds_damper_force(&b, v), ds_damper_force(&a, v), 0.0, "F(%g) independent of order", v);
    }
}

static void one_side_alone_is_the_same_curve_both_ways(void **state)
{
    (void)state;
    ds_damper d = parse_ok("rebound:2800,1100,0.12");
    for (double v = 0.013; v <= 0.5; v += 0.0371) {
        ds_check_rel(ds_damper_force(&d, -v), -ds_damper_force(&d, v), 0.0, "F(-v) = -F(v) at v = %g", v);
    }
    ds_damper c = parse_ok("compression:1733");
    assert_int_equal(c.kind, DS_DAMPER_LINEAR);
    ds_check_rel(ds_damper_force(&c, 0.21), 1733.0 * 0.21, FORCE_RTOL, "one LS alone is linear");
}

static void a_straight_side_next_to_a_knee_side_keeps_its_slope(void **state)
{
    (void)state;
    ds_damper d = parse_ok("rebound:2800/compression:1400,650,0.08");
    assert_int_equal(d.kind, DS_DAMPER_KNEE);
    ds_check_rel(ds_damper_force(&d, 0.5), 2800.0 * 0.5, FORCE_RTOL, "rebound stays a straight line past 0.08");
    ds_check_rel(ds_damper_force(&d, -0.5), -(1400.0 * 0.08 + 650.0 * 0.42), FORCE_RTOL, "compression knee");
}

static void table_form_reads_the_dyno_file(void **state)
{
    (void)state;
    char spec[512];
    snprintf(spec, sizeof spec, "table:%s/cli/cases/data/linear_dyno.csv", DS_TEST_DATA_DIR);
    ds_damper d = parse_ok(spec);
    assert_int_equal(d.kind, DS_DAMPER_TABLE);
    /* The file's points lie on F = 2113.62 v: interpolation between them stays on the line. */
    ds_check_rel(ds_damper_force(&d, 0.3719), 2113.62 * 0.3719, 1e-14, "F(0.3719) between table points");
    ds_check_rel(ds_damper_force(&d, -0.9), 2113.62 * -0.9, 1e-14, "F(-0.9) between table points");
}

static void format_reads_back_to_the_same_curve(void **state)
{
    (void)state;
    const char *texts[] = {"2113.62", "0.30000000000000004", "rebound:2800/compression:1400",
                           "rebound:2536.344,1014.5376,0.13/compression:1690.896,676.3584,0.0999",
                           "rebound:2800/compression:1400,650,0.08"};
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        ds_damper a = parse_ok(texts[i]);
        char buf[256];
        size_t n = ds_damper_spec_format(&a, buf, sizeof buf);
        assert_true(n < sizeof buf);
        assert_int_equal(n, strlen(buf));
        ds_damper b = parse_ok(buf);
        assert_int_equal(b.kind, a.kind);
        assert_int_equal(b.n_bp, a.n_bp);
        for (size_t k = 0; k < a.n_bp; k++) {
            ds_check_rel(b.bp[k], a.bp[k], 0.0, "breakpoint %zu of '%s' -> '%s'", k, texts[i], buf);
        }
        for (size_t k = 0; k <= a.n_bp; k++) {
            ds_check_rel(b.slope[k], a.slope[k], 0.0, "slope %zu of '%s' -> '%s'", k, texts[i], buf);
        }
    }
    ds_damper lin = parse_ok("2113.62");
    char buf[64];
    ds_damper_spec_format(&lin, buf, sizeof buf);
    assert_string_equal(buf, "2113.62");
}

static void format_reports_the_length_it_needs(void **state)
{
    (void)state;
    ds_damper d = parse_ok("rebound:2800,1100,0.12/compression:1400,650,0.08");
    char full[128];
    size_t n = ds_damper_spec_format(&d, full, sizeof full);
    assert_string_equal(full, "rebound:2800,1100,0.12/compression:1400,650,0.08");
    char small[8];
    memset(small, 'x', sizeof small);
    assert_int_equal(ds_damper_spec_format(&d, small, sizeof small), n);
    assert_int_equal(strlen(small), sizeof small - 1);
    assert_int_equal(ds_damper_spec_format(&d, NULL, 0), n);
}

static void a_table_is_written_as_its_pieces_slopes_and_kinks(void **state)
{
    (void)state;
    /* The acceptance review's dyno file: 5 rows, of which -1, -0.1 and 0 lie on one line of slope 1500,
     * so the curve has 3 pieces: 1500 below 0, (300 - 0)/0.1 = 3000 up to 0.1, (1380 - 300)/0.9 = 1200
     * beyond. The text must not read as the old "table:0=0;0.1=300" (a 2-point line). */
    const double v[5] = {-1.0, -0.1, 0.0, 0.1, 1.0};
    const double f[5] = {-1500.0, -150.0, 0.0, 300.0, 1380.0};
    ds_damper d;
    assert_int_equal(ds_damper_table(&d, v, f, 5, NULL), DS_OK);
    char full[256];
    size_t n = ds_damper_spec_format(&d, full, sizeof full);
    assert_int_equal(n, strlen(full));
    assert_string_equal(full, "table (3 pieces): slopes 1500 | 3000 | 1200 N s/m, kinks at 0 | 0.1 m/s (F 0 | 300 N)");
    /* A straight-line dyno file is one piece with no kinks. */
    char spec[512];
    snprintf(spec, sizeof spec, "table:%s/cli/cases/data/linear_dyno.csv", DS_TEST_DATA_DIR);
    ds_damper lin = parse_ok(spec);
    ds_damper_spec_format(&lin, full, sizeof full);
    assert_string_equal(full, "table (1 piece): slope 2113.62 N s/m");
}

static void a_long_table_keeps_its_ends_and_is_cut_only_between_words(void **state)
{
    (void)state;
    /* A digressive dyno curve, F = 3000 v / (1 + 4 |v|): its slope drops at every point, 39 kinks. */
    double v[41], f[41];
    for (size_t i = 0; i < 41; i++) {
        v[i] = -1.0 + 0.05 * (double)i;
        f[i] = 3000.0 * v[i] / (1.0 + 4.0 * fabs(v[i]));
    }
    ds_damper d;
    assert_int_equal(ds_damper_table(&d, v, f, 41, NULL), DS_OK);
    assert_int_equal(d.n_bp, 39);
    char full[256];
    size_t n = ds_damper_spec_format(&d, full, sizeof full);
    assert_true(n < sizeof full); /* one short line whatever the table's size */
    assert_int_equal(n, strlen(full));
    /* Outer slopes: (F(-0.95) - F(-1)) / 0.05 = (600 - 593.75) / 0.05 = 125; the kinks start at -0.95
     * and end at 0.95, where F = 3000 * 0.95 / 4.8 = 593.75 N. */
    assert_true(strncmp(full, "table (40 pieces): slopes 125 | ", 32) == 0);
    assert_non_null(strstr(full, " | ... | "));
    assert_non_null(strstr(full, "kinks at -0.95 | -0.9 | ... | 0.9 | 0.95 m/s"));
    assert_non_null(strstr(full, "| 593.75 N)"));
    char small[40];
    memset(small, 'x', sizeof small);
    assert_int_equal(ds_damper_spec_format(&d, small, sizeof small), n);
    size_t k = strlen(small);
    assert_true(k < sizeof small && k > 10);
    assert_string_equal(small + k - 3, "...");
    /* What was written is a prefix of the full text that ends where a word ends. */
    assert_true(strncmp(small, full, k - 3) == 0);
    assert_true(full[k - 3] == ' ');
    assert_int_equal(ds_damper_spec_format(&d, NULL, 0), n);
}

static void malformed_text_is_a_parse_error_naming_damper(void **state)
{
    (void)state;
    const char *bad[] = {"",
                         "   ",
                         "abc",
                         "rebound:",
                         "rebound:1,2",
                         "rebound:1,2,3,4",
                         "rebound:1/rebound:2",
                         "sideways:3",
                         "nan",
                         "inf",
                         "1e999",
                         "linear:",
                         "2113.62x",
                         "rebound:2800/compression:1,2",
                         "rebound:0x10"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ds_damper d, before;
        memset(&d, 0x5a, sizeof d);
        before = d;
        ds_error err;
        ds_error_clear(&err);
        ds_status st = ds_damper_spec_parse(bad[i], &d, &err);
        if (st != DS_EPARSE) {
            fprintf(stderr, "'%s' gave status %d: %s\n", bad[i], (int)st, err.msg);
        }
        assert_int_equal(st, DS_EPARSE);
        assert_string_equal(err.param, "damper");
        assert_non_null(strstr(err.msg, "accepted:"));
        assert_memory_equal(&d, &before, sizeof d);
    }
}

static void out_of_range_values_are_named_by_the_constructor(void **state)
{
    (void)state;
    static const struct {
        const char *text;
        const char *param;
    } cases[] = {{"-5", "c"},
                 {"rebound:-2800/compression:1400", "c_rebound"},
                 {"rebound:2800,1100,0/compression:1400", "rebound.knee"},
                 {"rebound:2800/compression:1400,-650,0.08", "compression.hs"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ds_damper d;
        ds_error err;
        ds_error_clear(&err);
        assert_int_equal(ds_damper_spec_parse(cases[i].text, &d, &err), DS_EINVAL);
        assert_string_equal(err.param, cases[i].param);
        assert_non_null(strstr(err.msg, cases[i].text));
    }
}

static void a_missing_table_file_is_an_io_error(void **state)
{
    (void)state;
    ds_damper d;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_damper_spec_parse("table:/nonexistent/dyno.csv", &d, &err), DS_EIO);
    assert_non_null(strstr(err.msg, "/nonexistent/dyno.csv"));
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bare_number_and_linear_prefix_give_a_linear_curve),
        cmocka_unit_test(both_sides_with_only_ls_give_an_asymmetric_curve),
        cmocka_unit_test(a_side_with_hs_and_knee_gives_a_knee_curve),
        cmocka_unit_test(sides_may_come_in_either_order),
        cmocka_unit_test(one_side_alone_is_the_same_curve_both_ways),
        cmocka_unit_test(a_straight_side_next_to_a_knee_side_keeps_its_slope),
        cmocka_unit_test(table_form_reads_the_dyno_file),
        cmocka_unit_test(format_reads_back_to_the_same_curve),
        cmocka_unit_test(format_reports_the_length_it_needs),
        cmocka_unit_test(a_table_is_written_as_its_pieces_slopes_and_kinks),
        cmocka_unit_test(a_long_table_keeps_its_ends_and_is_cut_only_between_words),
        cmocka_unit_test(malformed_text_is_a_parse_error_naming_damper),
        cmocka_unit_test(out_of_range_values_are_named_by_the_constructor),
        cmocka_unit_test(a_missing_table_file_is_an_io_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
