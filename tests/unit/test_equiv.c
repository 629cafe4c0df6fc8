/* test_equiv.c: equivalent damping against its definitions integrated numerically here (GSL QAGP with
 * the curve's kinks as break points): the harmonic c_eq(V) = 1/(pi V) int F(V sin th) sin th dth and the
 * Gaussian c_eq(sigma) = E[F(v) v] / sigma^2, for linear, asymmetric, knee and table curves at levels
 * below, at and beyond the knees; a linear curve's c_eq is its slope; limits; the equivalent modes
 * against ds_modes_compute_linear with the same coefficients; every error path.
 * SPDX-License-Identifier: MIT */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <dampspec/equiv.h>

#include "ds_check.h"

/* The bar for closed form vs quadrature. QAG is asked for 1e-13 relative on each smooth piece. */
#define QUAD_RTOL 1e-10
/* A linear curve's c_eq is a sum of a handful of antiderivative terms of size ~ slope: rounding only. */
#define LINEAR_RTOL (64.0 * DBL_EPSILON)
/* Modes from identical coefficients go through identical arithmetic. */
#define SAME_RTOL 0.0

static const double PI = 3.14159265358979323846;

static const ds_damper_side REB = {.ls = 3127.4, .hs = 842.9, .knee = 0.1187};
static const ds_damper_side COMP = {.ls = 1953.3, .hs = 511.7, .knee = 0.0731};

typedef struct curve_case {
    const char *name;
    ds_damper d;
} curve_case;

static void make_curves(curve_case c[4])
{
    ds_error err;
    c[0].name = "linear";
    assert_int_equal(ds_damper_linear(&c[0].d, 2113.62, &err), DS_OK);
    c[1].name = "asymmetric";
    assert_int_equal(ds_damper_asymmetric(&c[1].d, 2536.34, 1690.9, &err), DS_OK);
    c[2].name = "knee";
    assert_int_equal(ds_damper_knee(&c[2].d, &REB, &COMP, &err), DS_OK);
    /* A dyno table with a digressive rebound, a progressive bit in compression, no point at v = 0 on
     * one side's knee: seven interior kinks. */
    static const double v[] = {-1.213, -0.517, -0.2219, -0.0613, 0.0, 0.0473, 0.1391, 0.4112, 0.9733};
    static const double f[] = {-2311.0, -1402.7, -812.4, -151.3, 0.0, 169.8, 411.2, 902.6, 1417.9};
    c[3].name = "table";
    assert_int_equal(ds_damper_table(&c[3].d, v, f, sizeof v / sizeof v[0], &err), DS_OK);
}

typedef struct quad_params {
    const ds_damper *d;
    double level;
} quad_params;

static double harmonic_integrand(double th, void *p)
{
    const quad_params *q = p;
    return ds_damper_force(q->d, q->level * sin(th)) * sin(th);
}

static double gaussian_integrand(double v, void *p)
{
    const quad_params *q = p;
    const double s = q->level;
    return ds_damper_force(q->d, v) * v * exp(-0.5 * v * v / (s * s)) / (s * sqrt(2.0 * PI));
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The integral over [pts[0], pts[np-1]] as a sum of QAG (61-point Gauss-Kronrod) integrals over the
 * intervals between consecutive break points, on each of which the integrand is smooth. */
static double piecewise_quadrature(gsl_function *fn, const double pts[], size_t np, double epsabs)
{
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(2000);
    double sum = 0.0;
    for (size_t i = 0; i + 1 < np; i++) {
        if (!(pts[i + 1] > pts[i])) {
            continue;
        }
        double result = 0.0, abserr = 0.0;
        const int st = gsl_integration_qag(fn, pts[i], pts[i + 1], epsabs, 1e-13, 2000, GSL_INTEG_GAUSS61, w, &result,
                                           &abserr);
        if (st != GSL_SUCCESS) {
            gsl_integration_workspace_free(w);
            fail_msg("quadrature on [%g, %g]: GSL status %d (%s), abserr %g of %g", pts[i], pts[i + 1], st,
                     gsl_strerror(st), abserr, result);
        }
        sum += result;
    }
    gsl_integration_workspace_free(w);
    return sum;
}

/* The definitions by adaptive quadrature; the kinks of the integrand are given as break points. */
static double harmonic_quadrature(const ds_damper *d, double V)
{
    double pts[2 * DS_DAMPER_MAX_POINTS + 4];
    size_t np = 0;
    pts[np++] = 0.0;
    pts[np++] = PI;
    pts[np++] = 2.0 * PI;
    for (size_t i = 0; i < d->n_bp; i++) {
        const double b = d->bp[i];
        if (b != 0.0 && fabs(b) < V) {
            const double th = asin(fabs(b) / V);
            pts[np++] = b > 0.0 ? th : PI + th;
            pts[np++] = b > 0.0 ? PI - th : 2.0 * PI - th;
        }
    }
    qsort(pts, np, sizeof pts[0], cmp_double);
    quad_params q = {d, V};
    gsl_function fn = {harmonic_integrand, &q};
    return piecewise_quadrature(&fn, pts, np, 0.0) / (PI * V);
}

static double gaussian_quadrature(const ds_damper *d, double sigma)
{
    /* Beyond 15 sigma the density is below 1e-49 of its peak: the tails are far below the bar. */
    const double L = 15.0 * sigma;
    double pts[DS_DAMPER_MAX_POINTS + 2];
    size_t np = 0;
    pts[np++] = -L;
    for (size_t i = 0; i < d->n_bp; i++) {
        if (fabs(d->bp[i]) < L) {
            pts[np++] = d->bp[i];
        }
    }
    pts[np++] = L;
    quad_params q = {d, sigma};
    gsl_function fn = {gaussian_integrand, &q};
    /* An absolute floor of 1e-15 of the integral's size (largest slope times sigma^2) keeps QAG from
     * chasing rounding in the far tails. */
    double smax = 0.0;
    for (size_t i = 0; i <= d->n_bp; i++) {
        smax = fmax(smax, d->slope[i]);
    }
    return piecewise_quadrature(&fn, pts, np, 1e-15 * smax * sigma * sigma) / (sigma * sigma);
}

/* Levels well below, near, at and far beyond the knees (0.0731, 0.1187) and the table's points. */
static const double LEVELS[] = {0.00317, 0.0473, 0.0731, 0.09, 0.1187, 0.2219, 0.3, 0.517, 1.1, 3.7};

static void closed_forms_equal_quadrature_of_the_definition(void **state)
{
    (void)state;
    curve_case c[4];
    make_curves(c);
    for (size_t k = 0; k < 4; k++) {
        for (size_t i = 0; i < sizeof LEVELS / sizeof LEVELS[0]; i++) {
            double h = NAN, g = NAN;
            ds_error err;
            assert_int_equal(ds_damper_equivalent(&c[k].d, DS_EQUIV_HARMONIC, LEVELS[i], &h, &err), DS_OK);
            assert_int_equal(ds_damper_equivalent(&c[k].d, DS_EQUIV_GAUSSIAN, LEVELS[i], &g, &err), DS_OK);
            ds_check_rel(h, harmonic_quadrature(&c[k].d, LEVELS[i]), QUAD_RTOL, "%s harmonic at %g", c[k].name,
                         LEVELS[i]);
            ds_check_rel(g, gaussian_quadrature(&c[k].d, LEVELS[i]), QUAD_RTOL, "%s gaussian at %g", c[k].name,
                         LEVELS[i]);
        }
    }
}

static void linear_curve_equivalent_is_its_slope_at_every_level(void **state)
{
    (void)state;
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 2113.62, NULL), DS_OK);
    for (double level = 1e-6; level < 1e3; level *= 1.37) {
        double h = NAN, g = NAN;
        assert_int_equal(ds_damper_equivalent(&d, DS_EQUIV_HARMONIC, level, &h, NULL), DS_OK);
        assert_int_equal(ds_damper_equivalent(&d, DS_EQUIV_GAUSSIAN, level, &g, NULL), DS_OK);
        ds_check_rel(h, 2113.62, LINEAR_RTOL, "harmonic at %g", level);
        ds_check_rel(g, 2113.62, LINEAR_RTOL, "gaussian at %g", level);
    }
    /* An asymmetric curve spends half of each cycle (and half of the probability) on each slope. */
    assert_int_equal(ds_damper_asymmetric(&d, 2536.34, 1690.9, NULL), DS_OK);
    for (double level = 1e-6; level < 1e3; level *= 1.37) {
        double h = NAN, g = NAN;
        assert_int_equal(ds_damper_equivalent(&d, DS_EQUIV_HARMONIC, level, &h, NULL), DS_OK);
        assert_int_equal(ds_damper_equivalent(&d, DS_EQUIV_GAUSSIAN, level, &g, NULL), DS_OK);
        ds_check_rel(h, 0.5 * (2536.34 + 1690.9), LINEAR_RTOL, "asymmetric harmonic at %g", level);
        ds_check_rel(g, 0.5 * (2536.34 + 1690.9), LINEAR_RTOL, "asymmetric gaussian at %g", level);
    }
}

/* Below both knees a harmonic knee curve is the asymmetric low-speed curve exactly; the Gaussian one
 * only up to the tails beyond the knees (tiny at sigma = knee / 12). Far beyond, both tend to the
 * high-speed mean, with a closed-form first correction for the harmonic one:
 * c_eq = hs_mean + (2 / (pi V)) sum_dir (ls - hs) knee  + O(1/V^3). */
static void knee_equivalent_has_the_right_limits(void **state)
{
    (void)state;
    ds_damper d;
    assert_int_equal(ds_damper_knee(&d, &REB, &COMP, NULL), DS_OK);
    double h = NAN, g = NAN;
    assert_int_equal(ds_damper_equivalent(&d, DS_EQUIV_HARMONIC, 0.07, &h, NULL), DS_OK);
    ds_check_rel(h, 0.5 * (REB.ls + COMP.ls), LINEAR_RTOL, "harmonic below both knees");
    assert_int_equal(ds_damper_equivalent(&d, DS_EQUIV_GAUSSIAN, COMP.knee / 12.0, &g, NULL), DS_OK);
    ds_check_rel(g, 0.5 * (REB.ls + COMP.ls), 1e-25, "gaussian far below the knees");
    const double V = 731.9;
    assert_int_equal(ds_damper_equivalent(&d, DS_EQUIV_HARMONIC, V, &h, NULL), DS_OK);
    const double first = 0.5 * (REB.hs + COMP.hs) +
                         (2.0 / (PI * V)) * ((REB.ls - REB.hs) * REB.knee + (COMP.ls - COMP.hs) * COMP.knee);
    ds_check_rel(h, first, 1e-9, "harmonic far beyond the knees");
    /* c_eq falls monotonically for a digressive curve (hs < ls). */
    double prev = INFINITY;
    for (double level = 0.01; level < 5.0; level *= 1.1) {
        assert_int_equal(ds_damper_equivalent(&d, DS_EQUIV_HARMONIC, level, &h, NULL), DS_OK);
        assert_true(h <= prev * (1.0 + 4.0 * DBL_EPSILON));
        prev = h;
    }
}

static void equivalent_modes_are_the_modes_of_the_equivalent_coefficients(void **state)
{
    (void)state;
    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER2);
    ds_model m;
    assert_int_equal(ds_model_build(&m, &veh, NULL), DS_OK);
    ds_damper d;
    assert_int_equal(ds_damper_knee(&d, &REB, &COMP, NULL), DS_OK);
    const ds_equiv_kind kinds[] = {DS_EQUIV_HARMONIC, DS_EQUIV_GAUSSIAN};
    for (size_t k = 0; k < 2; k++) {
        ds_modes eq, ref;
        double c_used[DS_MAX_MOUNTS] = {0}, c = NAN;
        assert_int_equal(ds_modes_equivalent(&m, &d, 1, kinds[k], 0.3, &eq, c_used, NULL), DS_OK);
        assert_int_equal(ds_damper_equivalent(&d, kinds[k], 0.3, &c, NULL), DS_OK);
        ds_check_rel(c_used[0], c, SAME_RTOL, "c_eq used");
        assert_int_equal(ds_modes_compute_linear(&m, &c, &ref, NULL), DS_OK);
        assert_int_equal(eq.n, ref.n);
        assert_int_equal(eq.linearised, 0);
        for (size_t i = 0; i < eq.n; i++) {
            assert_string_equal(eq.mode[i].label, ref.mode[i].label);
            ds_check_rel(eq.mode[i].zeta, ref.mode[i].zeta, SAME_RTOL, "zeta of %s", eq.mode[i].label);
        }
        /* At 0.3 m/s the knee curve is softer than at v = 0: less body damping. */
        ds_modes lin;
        assert_int_equal(ds_modes_compute(&m, &d, 1, &lin, NULL), DS_OK);
        assert_true(ds_modes_find(&eq, "body")->zeta < ds_modes_find(&lin, "body")->zeta);
    }
    /* Half-roll: both mounts get their own equivalent (the same curve here, the same value). */
    ds_vehicle_default(&veh, DS_MODEL_HALF_ROLL);
    assert_int_equal(ds_model_build(&m, &veh, NULL), DS_OK);
    ds_damper two[2] = {d, d};
    ds_modes eq;
    double c2[DS_MAX_MOUNTS] = {0};
    assert_int_equal(ds_modes_equivalent(&m, two, 2, DS_EQUIV_HARMONIC, 0.2, &eq, c2, NULL), DS_OK);
    ds_check_rel(c2[1], c2[0], SAME_RTOL, "both mounts");
}

static void bad_inputs_name_their_parameter(void **state)
{
    (void)state;
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 2113.62, NULL), DS_OK);
    double c = 17.0;
    ds_error err;
    const double bad[] = {0.0, -0.3, NAN, INFINITY};
    for (size_t i = 0; i < 4; i++) {
        assert_int_equal(ds_damper_equivalent(&d, DS_EQUIV_HARMONIC, bad[i], &c, &err), DS_EINVAL);
        assert_string_equal(err.param, "level");
        assert_int_equal(ds_damper_equivalent(&d, DS_EQUIV_GAUSSIAN, bad[i], &c, &err), DS_EINVAL);
        assert_string_equal(err.param, "level");
        assert_true(c == 17.0);
    }
    assert_int_equal(ds_damper_equivalent(NULL, DS_EQUIV_HARMONIC, 0.1, &c, &err), DS_EINVAL);
    assert_int_equal(ds_damper_equivalent(&d, DS_EQUIV_HARMONIC, 0.1, NULL, &err), DS_EINVAL);
    assert_int_equal(ds_damper_equivalent(&d, (ds_equiv_kind)7, 0.1, &c, &err), DS_EINVAL);
    assert_string_equal(err.param, "kind");
    ds_equiv_kind kind = DS_EQUIV_GAUSSIAN;
    assert_int_equal(ds_equiv_kind_parse("harmonic", &kind, &err), DS_OK);
    assert_int_equal(kind, DS_EQUIV_HARMONIC);
    assert_int_equal(ds_equiv_kind_parse("gauss", &kind, &err), DS_EINVAL);
    assert_string_equal(err.param, "equivalent");
    assert_non_null(strstr(err.msg, "gauss"));
    assert_string_equal(ds_equiv_kind_name(DS_EQUIV_GAUSSIAN), "gaussian");

    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER2);
    ds_model m;
    assert_int_equal(ds_model_build(&m, &veh, NULL), DS_OK);
    ds_modes out;
    out.n = 99;
    assert_int_equal(ds_modes_equivalent(&m, &d, 2, DS_EQUIV_HARMONIC, 0.1, &out, NULL, &err), DS_EBADLEN);
    assert_int_equal(ds_modes_equivalent(&m, &d, 1, DS_EQUIV_HARMONIC, -1.0, &out, NULL, &err), DS_EINVAL);
    assert_string_equal(err.param, "level");
    assert_int_equal(out.n, 99);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(closed_forms_equal_quadrature_of_the_definition),
        cmocka_unit_test(linear_curve_equivalent_is_its_slope_at_every_level),
        cmocka_unit_test(knee_equivalent_has_the_right_limits),
        cmocka_unit_test(equivalent_modes_are_the_modes_of_the_equivalent_coefficients),
        cmocka_unit_test(bad_inputs_name_their_parameter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
