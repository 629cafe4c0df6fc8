/* test_damper.c: damper curves against their definitions written out independently here: knee curve
 * closed form, continuity at breakpoints, slope = finite difference, regions, linearisation, scaling,
 * table interpolation and knee detection, and every error path naming its parameter.
 * SPDX-License-Identifier: MIT */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dampspec/damper.h>

#include "ds_check.h"

/* Forces are one multiply-add per piece: a few ulps of the force scale. */
#define FORCE_RTOL (8.0 * DBL_EPSILON)
/* A central difference of an exactly linear piece is exact up to rounding of F(v +- h): 4 eps |F| / h. */
#define FD_STEP 1e-6

/* High-entropy knee curve (not 1, 2, 3): compression knee 0.0731 m/s, rebound knee 0.1187 m/s. */
static const ds_damper_side REBOUND = {.ls = 3127.4, .hs = 842.9, .knee = 0.1187};
static const ds_damper_side COMPRESSION = {.ls = 1953.3, .hs = 511.7, .knee = 0.0731};

/* The header's knee curve, written out directly. */
static double knee_reference(double v)
{
    if (v >= 0.0) {
        return v <= REBOUND.knee ? REBOUND.ls * v : REBOUND.ls * REBOUND.knee + REBOUND.hs * (v - REBOUND.knee);
    }
    const double s = -v;
    const double mag = s <= COMPRESSION.knee ? COMPRESSION.ls * s
                                             : COMPRESSION.ls * COMPRESSION.knee + COMPRESSION.hs * (s - COMPRESSION.knee);
    return -mag;
}

static ds_damper make_knee(void)
{
    ds_damper d;
    ds_error err;
    assert_int_equal(ds_damper_knee(&d, &REBOUND, &COMPRESSION, &err), DS_OK);
    return d;
}

static void knee_force_matches_its_closed_form(void **state)
{
    (void)state;
    const ds_damper d = make_knee();
    assert_int_equal(d.n_bp, 3);
    for (double v = -0.9137; v <= 0.9137; v += 0.0031) {
        const double ref = knee_reference(v);
        ds_check_weighted(ds_damper_force(&d, v), ref, FORCE_RTOL, FORCE_RTOL * 1000.0, "F(%g)", v);
    }
    ds_check_rel(ds_damper_force(&d, REBOUND.knee), REBOUND.ls * REBOUND.knee, FORCE_RTOL, "F at rebound knee");
    ds_check_rel(ds_damper_force(&d, -COMPRESSION.knee), -COMPRESSION.ls * COMPRESSION.knee, FORCE_RTOL,
                 "F at compression knee");
    assert_true(ds_damper_force(&d, 0.0) == 0.0);
}

static void force_is_continuous_at_every_breakpoint(void **state)
{
    (void)state;
    const double v[] = {-1.21, -0.43, -0.071, 0.0, 0.052, 0.164, 0.87, 1.93};
    const double f[] = {-2904.1, -1650.3, -301.7, 0.0, 260.1, 701.9, 1504.2, 1811.0};
    ds_damper curves[3];
    curves[0] = make_knee();
    assert_int_equal(ds_damper_table(&curves[1], v, f, 8, NULL), DS_OK);
    assert_int_equal(ds_damper_asymmetric(&curves[2], 2741.5, 1212.8, NULL), DS_OK);
    for (size_t k = 0; k < 3; k++) {
        const ds_damper *d = &curves[k];
        assert_true(d->n_bp >= 1);
        for (size_t i = 0; i < d->n_bp; i++) {
            const double b = d->bp[i];
            /* The two lines meeting at a breakpoint agree there. */
            const double below = d->slope[i] * b + d->offset[i];
            const double above = d->slope[i + 1] * b + d->offset[i + 1];
            const double scale = fabs(below) + fabs(d->slope[i] * b) + fabs(d->offset[i]) + 1e-300;
            ds_check_abs(above, below, FORCE_RTOL * scale, "curve %zu breakpoint %g: lines meet", k, b);
            /* And the evaluated force has no jump: left and right of b it differs by at most slope x gap. */
            const double h = 1e-9;
            const double jump = ds_damper_force(d, b + h) - ds_damper_force(d, b - h);
            const double smax = fmax(d->slope[i], d->slope[i + 1]);
            assert_true(jump >= 0.0);
            assert_true(jump <= 2.0 * h * smax * (1.0 + 1e-6) + FORCE_RTOL * scale);
        }
    }
}

static void slope_equals_central_finite_difference(void **state)
{
    (void)state;
    const ds_damper d = make_knee();
    const double probes[] = {-0.5311, -0.0402, 0.0317, 0.0944, 0.3876};
    for (size_t i = 0; i < sizeof probes / sizeof probes[0]; i++) {
        const double v = probes[i];
        const double fd = (ds_damper_force(&d, v + FD_STEP) - ds_damper_force(&d, v - FD_STEP)) / (2.0 * FD_STEP);
        const double tol = 4.0 * DBL_EPSILON * fabs(ds_damper_force(&d, v)) / FD_STEP;
        ds_check_abs(ds_damper_slope(&d, v), fd, tol, "slope at %g", v);
    }
    /* At a breakpoint the slope is the piece above it. */
    ds_check_rel(ds_damper_slope(&d, REBOUND.knee), REBOUND.hs, 0.0, "slope at rebound knee");
    ds_check_rel(ds_damper_slope(&d, -COMPRESSION.knee), COMPRESSION.ls, 0.0, "slope at compression knee");
    ds_check_rel(ds_damper_slope(&d, 0.0), REBOUND.ls, 0.0, "slope at 0");
}

static void regions_follow_sign_and_knees(void **state)
{
    (void)state;
    const ds_damper d = make_knee();
    assert_int_equal(ds_damper_region(&d, 0.0), DS_REGION_LS_REBOUND);
    assert_int_equal(ds_damper_region(&d, 0.05), DS_REGION_LS_REBOUND);
    assert_int_equal(ds_damper_region(&d, REBOUND.knee), DS_REGION_HS_REBOUND);
    assert_int_equal(ds_damper_region(&d, 0.7), DS_REGION_HS_REBOUND);
    assert_int_equal(ds_damper_region(&d, -0.01), DS_REGION_LS_COMPRESSION);
    assert_int_equal(ds_damper_region(&d, -COMPRESSION.knee), DS_REGION_LS_COMPRESSION);
    assert_int_equal(ds_damper_region(&d, -0.2), DS_REGION_HS_COMPRESSION);
    assert_string_equal(ds_region_name(DS_REGION_HS_COMPRESSION), "hs_compression");
    assert_string_equal(ds_region_name(DS_REGION_LS_REBOUND), "ls_rebound");
    /* A linear curve has only LS regions. */
    ds_damper lin;
    assert_int_equal(ds_damper_linear(&lin, 1873.2, NULL), DS_OK);
    assert_int_equal(ds_damper_region(&lin, 1e6), DS_REGION_LS_REBOUND);
    assert_int_equal(ds_damper_region(&lin, -1e6), DS_REGION_LS_COMPRESSION);
}

static void linearisation_is_slope_at_zero_or_mean_of_both(void **state)
{
    (void)state;
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 2113.62, NULL), DS_OK);
    ds_check_rel(ds_damper_linearised(&d), 2113.62, 0.0, "linear");
    assert_true(ds_damper_is_linear(&d));
    assert_int_equal(d.n_bp, 0);

    assert_int_equal(ds_damper_asymmetric(&d, 2741.5, 1212.8, NULL), DS_OK);
    ds_check_rel(ds_damper_linearised(&d), 0.5 * (2741.5 + 1212.8), FORCE_RTOL, "asymmetric mean");
    assert_false(ds_damper_is_linear(&d));

    d = make_knee();
    ds_check_rel(ds_damper_linearised(&d), 0.5 * (REBOUND.ls + COMPRESSION.ls), FORCE_RTOL, "knee mean of LS");

    /* Equal LS slopes: v = 0 is no kink, its breakpoint is dropped and the slope is ls itself. */
    const ds_damper_side r = {.ls = 1500.5, .hs = 400.25, .knee = 0.1};
    const ds_damper_side c = {.ls = 1500.5, .hs = 700.75, .knee = 0.2};
    assert_int_equal(ds_damper_knee(&d, &r, &c, NULL), DS_OK);
    assert_int_equal(d.n_bp, 2);
    ds_check_rel(ds_damper_linearised(&d), 1500.5, 0.0, "knee with equal LS slopes");
}

static void equal_slopes_collapse_to_one_line(void **state)
{
    (void)state;
    ds_damper d;
    assert_int_equal(ds_damper_asymmetric(&d, 1873.2, 1873.2, NULL), DS_OK);
    assert_int_equal(d.kind, DS_DAMPER_ASYMMETRIC);
    assert_int_equal(d.n_bp, 0);
    assert_true(ds_damper_is_linear(&d));
    const ds_damper_side s = {.ls = 999.5, .hs = 999.5, .knee = 0.05};
    assert_int_equal(ds_damper_knee(&d, &s, &s, NULL), DS_OK);
    assert_int_equal(d.n_bp, 0);
    assert_true(ds_damper_is_linear(&d));
    /* Regions still use the knees that were given. */
    assert_int_equal(ds_damper_region(&d, 0.06), DS_REGION_HS_REBOUND);
}

static void scale_multiplies_every_force_and_keeps_knees(void **state)
{
    (void)state;
    const ds_damper d = make_knee();
    ds_damper s = d;
    const double gain = 1.3771;
    assert_int_equal(ds_damper_scale(&s, gain, NULL), DS_OK);
    for (double v = -0.7; v <= 0.7; v += 0.0137) {
        ds_check_weighted(ds_damper_force(&s, v), gain * ds_damper_force(&d, v), 2 * FORCE_RTOL, 1e-9, "F(%g)", v);
    }
    ds_check_rel(s.knee_rebound, d.knee_rebound, 0.0, "rebound knee kept");
    ds_check_rel(s.knee_compression, d.knee_compression, 0.0, "compression knee kept");
    ds_check_rel(s.rebound.hs, gain * REBOUND.hs, FORCE_RTOL, "side slope scaled");
}

static void table_interpolates_and_extrapolates_linearly(void **state)
{
    (void)state;
    const double v[] = {-1.21, -0.43, -0.071, 0.0, 0.052, 0.164, 0.87, 1.93};
    const double f[] = {-2904.1, -1650.3, -301.7, 0.0, 260.1, 701.9, 1504.2, 1811.0};
    ds_damper d;
    assert_int_equal(ds_damper_table(&d, v, f, 8, NULL), DS_OK);
    assert_int_equal(d.kind, DS_DAMPER_TABLE);
    assert_int_equal(d.n_bp, 6);
    for (size_t i = 0; i < 8; i++) {
        ds_check_weighted(ds_damper_force(&d, v[i]), f[i], FORCE_RTOL, 1e-9, "F at table point %zu", i);
    }
    /* Midpoint of segment 4..5 and the end pieces' extrapolation, written out. */
    const double vm = 0.5 * (v[4] + v[5]);
    ds_check_rel(ds_damper_force(&d, vm), 0.5 * (f[4] + f[5]), FORCE_RTOL, "midpoint");
    const double s_end = (f[7] - f[6]) / (v[7] - v[6]);
    ds_check_rel(ds_damper_force(&d, 2.5), f[7] + s_end * (2.5 - v[7]), FORCE_RTOL, "extrapolated rebound");
    const double s_beg = (f[1] - f[0]) / (v[1] - v[0]);
    ds_check_rel(ds_damper_force(&d, -2.0), f[0] + s_beg * (-2.0 - v[0]), FORCE_RTOL, "extrapolated compression");
    /* Knees: the largest slope drops. Rebound slopes 5001.9, 3944.6, 1136.4, 289.4: drops 1057 at 0.052,
     * 2808 at 0.164, 847 at 0.87 -> 0.164. Compression (outward) slopes 4249.3, 3756.5, 1607.4: drops 493
     * at -0.071, 2149 at -0.43 -> -0.43. */
    ds_check_rel(d.knee_rebound, 0.164, 0.0, "rebound knee");
    ds_check_rel(d.knee_compression, -0.43, 0.0, "compression knee");
    assert_int_equal(ds_damper_region(&d, 0.2), DS_REGION_HS_REBOUND);
    assert_int_equal(ds_damper_region(&d, -0.2), DS_REGION_LS_COMPRESSION);
    ds_check_rel(ds_damper_linearised(&d), 0.5 * (301.7 / 0.071 + 260.1 / 0.052), FORCE_RTOL, "table linearised");
    /* Sides: slope next to 0, outermost slope, detected knee magnitude. */
    ds_check_rel(d.rebound.ls, 260.1 / 0.052, FORCE_RTOL, "rebound ls");
    ds_check_rel(d.rebound.hs, (1811.0 - 1504.2) / (1.93 - 0.87), FORCE_RTOL, "rebound hs");
    ds_check_rel(d.compression.ls, 301.7 / 0.071, FORCE_RTOL, "compression ls");
    ds_check_rel(d.compression.hs, (2904.1 - 1650.3) / (1.21 - 0.43), FORCE_RTOL, "compression hs");
    ds_check_rel(d.compression.knee, 0.43, 0.0, "compression knee magnitude");
    /* Two points through the origin: one straight line. */
    const double v2[] = {-0.5, 0.5};
    const double f2[] = {-1056.81, 1056.81};
    assert_int_equal(ds_damper_table(&d, v2, f2, 2, NULL), DS_OK);
    assert_int_equal(d.n_bp, 0);
    assert_true(ds_damper_is_linear(&d));
    ds_check_rel(ds_damper_force(&d, 0.2), 0.2 * 2113.62, FORCE_RTOL, "two-point table slope");
}

static void table_with_rising_slopes_has_no_knee(void **state)
{
    (void)state;
    const double v[] = {-0.5, 0.0, 0.25, 0.5};
    const double f[] = {-400.0, 0.0, 300.0, 900.0};
    ds_damper d;
    assert_int_equal(ds_damper_table(&d, v, f, 4, NULL), DS_OK);
    assert_true(isinf(d.knee_rebound) && d.knee_rebound > 0);
    assert_true(isinf(d.knee_compression) && d.knee_compression < 0);
}

static void piece_search_agrees_with_a_linear_scan(void **state)
{
    (void)state;
    double v[DS_DAMPER_MAX_POINTS], f[DS_DAMPER_MAX_POINTS];
    const size_t n = DS_DAMPER_MAX_POINTS;
    for (size_t i = 0; i < n; i++) {
        v[i] = -1.5 + 3.0 * (double)i / (double)(n - 1) + 1e-4 * sin((double)i);
        f[i] = 1000.0 * v[i] + 300.0 * tanh(5.0 * v[i]); /* increasing, not odd in the sampled points */
    }
    /* Shift f so the interpolant passes through 0 at v = 0. */
    ds_damper d;
    size_t k0 = 0;
    while (v[k0 + 1] <= 0.0) {
        k0++;
    }
    const double f0 = f[k0] + (f[k0 + 1] - f[k0]) / (v[k0 + 1] - v[k0]) * (0.0 - v[k0]);
    for (size_t i = 0; i < n; i++) {
        f[i] -= f0;
    }
    assert_int_equal(ds_damper_table(&d, v, f, n, NULL), DS_OK);
    for (double x = -2.0; x <= 2.0; x += 0.00731) {
        size_t scan = 0;
        while (scan < d.n_bp && d.bp[scan] <= x) {
            scan++;
        }
        assert_int_equal(ds_damper_piece(&d, x), scan);
    }
    assert_int_equal(ds_damper_piece(&d, d.bp[17]), 18);
}

/* Run a constructor that must fail, and check code, parameter, value text and that d is untouched. */
static void expect_einval(ds_status s, const ds_error *err, const char *param, const char *needle)
{
    assert_int_equal(s, DS_EINVAL);
    assert_int_equal(err->code, DS_EINVAL);
    assert_string_equal(err->param, param);
    if (strstr(err->msg, needle) == NULL) {
        print_error("message '%s' lacks '%s'\n", err->msg, needle);
        fail();
    }
}

static void bad_curves_are_refused_naming_the_parameter(void **state)
{
    (void)state;
    ds_damper d, before;
    memset(&d, 0x5a, sizeof d);
    before = d;
    ds_error err;
    expect_einval(ds_damper_linear(&d, -12.5, &err), &err, "c", "-12.5");
    expect_einval(ds_damper_linear(&d, NAN, &err), &err, "c", "nan");
    expect_einval(ds_damper_asymmetric(&d, 100.0, -3.25, &err), &err, "c_compression", "-3.25");
    expect_einval(ds_damper_asymmetric(&d, INFINITY, 3.25, &err), &err, "c_rebound", "inf");
    ds_damper_side r = REBOUND, c = COMPRESSION;
    r.knee = 0.0;
    expect_einval(ds_damper_knee(&d, &r, &c, &err), &err, "rebound.knee", "0 m/s");
    r = REBOUND;
    c.hs = -7.5;
    expect_einval(ds_damper_knee(&d, &r, &c, &err), &err, "compression.hs", "-7.5");
    c = COMPRESSION;
    c.ls = NAN;
    expect_einval(ds_damper_knee(&d, &r, &c, &err), &err, "compression.ls", "nan");
    expect_einval(ds_damper_knee(&d, NULL, &c, &err), &err, "rebound", "NULL");
    expect_einval(ds_damper_linear(NULL, 1.0, &err), &err, "d", "NULL");
    assert_int_equal(memcmp(&d, &before, sizeof d), 0);

    ds_damper ok = make_knee();
    const ds_damper ok_before = ok;
    expect_einval(ds_damper_scale(&ok, 0.0, &err), &err, "gain", "0");
    expect_einval(ds_damper_scale(&ok, -1.5, &err), &err, "gain", "-1.5");
    assert_int_equal(memcmp(&ok, &ok_before, sizeof ok), 0);
    /* NULL err is allowed. */
    assert_int_equal(ds_damper_linear(&d, -1.0, NULL), DS_EINVAL);
}

static void bad_tables_name_the_row(void **state)
{
    (void)state;
    ds_damper d, before;
    memset(&d, 0x3c, sizeof d);
    before = d;
    ds_error err;
    size_t row = 999;
    {
        const double v[] = {-0.3, 0.0, 0.2, 0.1};
        const double f[] = {-100.0, 0.0, 100.0, 200.0};
        expect_einval(ds_damper_table_locate(&d, v, f, 4, &row, &err), &err, "v",
                      "row 4: velocity 0.1 m/s not above the previous 0.2 m/s");
        assert_int_equal(row, 3);
    }
    {
        const double v[] = {-0.3, 0.0, 0.2, 0.4};
        const double f[] = {-100.0, 0.0, 150.0, 149.5};
        expect_einval(ds_damper_table_locate(&d, v, f, 4, &row, &err), &err, "f", "row 4: force 149.5 N below");
        assert_int_equal(row, 3);
    }
    {
        const double v[] = {-0.3, 0.0, 0.2};
        const double f[] = {-100.0, 0.5, 150.0};
        expect_einval(ds_damper_table_locate(&d, v, f, 3, &row, &err), &err, "f", "force at v = 0 is 0.5 N");
        assert_int_equal(row, 3);
    }
    {
        const double v[] = {0.1, 0.2};
        const double f[] = {100.0, 150.0};
        /* Extrapolated to v = 0 the line gives 50 N. */
        expect_einval(ds_damper_table(&d, v, f, 2, &err), &err, "f", "50 N");
    }
    {
        const double v[] = {-0.3, NAN, 0.2};
        const double f[] = {-100.0, 0.0, 150.0};
        expect_einval(ds_damper_table_locate(&d, v, f, 3, &row, &err), &err, "v", "row 2: velocity nan");
        assert_int_equal(row, 1);
    }
    {
        const double v[] = {0.0};
        const double f[] = {0.0};
        expect_einval(ds_damper_table(&d, v, f, 1, &err), &err, "n", "1 points");
        expect_einval(ds_damper_table(&d, v, f, DS_DAMPER_MAX_POINTS + 1, &err), &err, "n", "257 points");
        expect_einval(ds_damper_table(&d, NULL, f, 2, &err), &err, "v", "NULL");
    }
    assert_int_equal(memcmp(&d, &before, sizeof d), 0);
}

static void kind_names_are_stable(void **state)
{
    (void)state;
    assert_string_equal(ds_damper_kind_name(DS_DAMPER_LINEAR), "linear");
    assert_string_equal(ds_damper_kind_name(DS_DAMPER_ASYMMETRIC), "asymmetric");
    assert_string_equal(ds_damper_kind_name(DS_DAMPER_KNEE), "knee");
    assert_string_equal(ds_damper_kind_name(DS_DAMPER_TABLE), "table");
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(knee_force_matches_its_closed_form),
        cmocka_unit_test(force_is_continuous_at_every_breakpoint),
        cmocka_unit_test(slope_equals_central_finite_difference),
        cmocka_unit_test(regions_follow_sign_and_knees),
        cmocka_unit_test(linearisation_is_slope_at_zero_or_mean_of_both),
        cmocka_unit_test(equal_slopes_collapse_to_one_line),
        cmocka_unit_test(scale_multiplies_every_force_and_keeps_knees),
        cmocka_unit_test(table_interpolates_and_extrapolates_linearly),
        cmocka_unit_test(table_with_rising_slopes_has_no_knee),
        cmocka_unit_test(piece_search_agrees_with_a_linear_scan),
        cmocka_unit_test(bad_curves_are_refused_naming_the_parameter),
        cmocka_unit_test(bad_tables_name_the_row),
        cmocka_unit_test(kind_names_are_stable),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
