/* test_vary.c: parameter studies (vary.h): range parsing and spacing, the thesis trends of Figs. 4.4 and
 * 4.5, the over-damping point against the sign change of the characteristic quartic's discriminant
 * (found independently with a GSL bracketing solver), and the tyre-mode limit sqrt(k_t/(m_s+m_u)).
 * SPDX-License-Identifier: MIT */
#include "ds_check.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <dampspec/dampspec.h>
#include <dampspec/match.h>
#include <dampspec/vary.h>

/* Range arithmetic is one multiply-add (or pow) per point: a few ulps. */
#define TOL_SPACING (8.0 * DBL_EPSILON)
/* The 2dof match at each point (match.h): what the issue asks. */
#define TOL_MATCH 1e-10
/* Bisection stops at 1e-13 relative; near a coalescence the eigenvalues' imaginary part is
 * sqrt-sensitive to rounding (measured agreement 1e-15..4e-14): 1e-11 leaves margin for both. */
#define TOL_CROSSING 1e-11
/* Brent on the discriminant: converged far beyond the tolerance above. */
#define BRENT_EPSREL 1e-14
/* A symmetric half car's bounce does not see the anti-roll bar: equal up to eigen-solver rounding. */
#define TOL_DECOUPLED 1e-12

static const double M_S = 439.38, M_U = 42.27, K_S = 22589.2, K_T = 200000.0, C_T = 352.27, C_S = 2113.62;

static void check_ok(ds_status st, const ds_error *err)
{
    if (st != DS_OK) {
        fprintf(stderr, "unexpected failure: %s (%s)\n", err->msg, ds_status_str(st));
    }
    assert_int_equal(st, DS_OK);
}

static const ds_mode *find_osc(const ds_modes *m, const char *label)
{
    const ds_mode *x = ds_modes_find(m, label);
    return (x != NULL && x->oscillatory) ? x : NULL;
}

/* The usual study: the reference car of kind, a linear damper of slope c [N s/m], a spec of param over
 * from..to in points (linear spacing, no re-match; the caller changes what it needs), and its result. */
typedef struct study {
    ds_vehicle v;
    ds_damper d;
    ds_vary_spec s;
    ds_vary_result res;
    ds_error err;
} study;

static void study_setup(study *st, ds_model_kind kind, double c, const char *param, double from, double to,
                        size_t points)
{
    ds_vehicle_default(&st->v, kind);
    check_ok(ds_damper_linear(&st->d, c, &st->err), &st->err);
    memset(&st->s, 0, sizeof st->s);
    assert_true(strlen(param) < sizeof st->s.param);
    strcpy(st->s.param, param);
    st->s.from = from;
    st->s.to = to;
    st->s.points = points;
}

/* Run the study into pts[n], which must fail with code (the error is left in st->err). */
static void study_refused(study *st, ds_vary_point pts[], size_t n, ds_status code)
{
    ds_error_clear(&st->err);
    assert_int_equal(ds_vary_run(&st->v, &st->d, &st->s, pts, n, &st->res, &st->err), code);
}

/* Run the study into pts[n], which must succeed. */
static void study_run(study *st, ds_vary_point pts[], size_t n)
{
    check_ok(ds_vary_run(&st->v, &st->d, &st->s, pts, n, &st->res, &st->err), &st->err);
}

static void range_text_is_parsed_with_default_points(void **state)
{
    (void)state;
    ds_vary_spec s;
    ds_error err;
    memset(&s, 0, sizeof s);
    s.spacing = DS_VARY_LOG;
    s.keep_body = 1;
    check_ok(ds_vary_parse("cs=512.5:8000:41", &s, &err), &err);
    assert_string_equal(s.param, "cs");
    ds_check_rel(s.from, 512.5, 0.0, "from");
    ds_check_rel(s.to, 8000.0, 0.0, "to");
    assert_int_equal(s.points, 41);
    assert_int_equal(s.spacing, DS_VARY_LOG); /* left as it was */
    assert_int_equal(s.keep_body, 1);
    check_ok(ds_vary_parse("ms=300:900", &s, &err), &err);
    assert_string_equal(s.param, "ms");
    assert_int_equal(s.points, DS_VARY_DEFAULT_POINTS);
}

static void bad_ranges_name_the_problem(void **state)
{
    (void)state;
    ds_vary_spec s;
    ds_error err;
    memset(&s, 0, sizeof s);
    s.points = 7;
    static const struct {
        const char *text;
        ds_status code;
        const char *needle;
    } cases[] = {
        {"cs=8000:500", DS_EINVAL, "FROM must be < TO"},
        {"cs=500:500:3", DS_EINVAL, "FROM must be < TO"},
        {"cs=500:8000:1", DS_EINVAL, "POINTS = 1"},
        {"cs=500:8000:2.5", DS_EINVAL, "whole number"},
        {"cs", DS_EPARSE, "NAME=FROM:TO"},
        {"=1:2", DS_EPARSE, "NAME=FROM:TO"},
        {"cs=a:2", DS_EPARSE, "FROM"},
        {"cs=1:b", DS_EPARSE, "TO"},
        {"cs=1:2:x", DS_EPARSE, "POINTS"},
        {"averyveryverylongname=1:2", DS_EINVAL, "too long"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ds_error_clear(&err);
        ds_status st = ds_vary_parse(cases[i].text, &s, &err);
        if (st != cases[i].code || strstr(err.msg, cases[i].needle) == NULL) {
            fprintf(stderr, "'%s': status %d, message '%s'\n", cases[i].text, (int)st, err.msg);
        }
        assert_int_equal(st, cases[i].code);
        assert_non_null(strstr(err.msg, cases[i].needle));
        assert_int_equal(s.points, 7); /* untouched */
    }
}

static void linear_and_log_spacing_hit_both_ends(void **state)
{
    (void)state;
    ds_vary_spec s;
    memset(&s, 0, sizeof s);
    s.from = 317.3;
    s.to = 4519.9;
    s.points = 9;
    s.spacing = DS_VARY_LINEAR;
    ds_check_rel(ds_vary_value(&s, 0), 317.3, 0.0, "first point");
    ds_check_rel(ds_vary_value(&s, 8), 4519.9, 0.0, "last point");
    ds_check_rel(ds_vary_value(&s, 3), 317.3 + 3.0 * (4519.9 - 317.3) / 8.0, TOL_SPACING, "linear step");
    s.spacing = DS_VARY_LOG;
    ds_check_rel(ds_vary_value(&s, 8), 4519.9, 0.0, "last point (log)");
    double q = pow(4519.9 / 317.3, 1.0 / 8.0);
    for (size_t i = 1; i < 9; i++) {
        ds_check_rel(ds_vary_value(&s, i) / ds_vary_value(&s, i - 1), q, TOL_SPACING, "constant ratio %zu", i);
    }
}

static void unknown_parameter_and_bad_combinations_are_refused(void **state)
{
    (void)state;
    ds_vary_point pts[3];
    study st;
    /* ix: a half-car parameter, which quarter2 does not read. */
    study_setup(&st, DS_MODEL_QUARTER2, C_S, "ix", 1.0, 2.0, 3);
    study_refused(&st, pts, 3, DS_EINVAL);
    assert_non_null(strstr(st.err.msg, "'ix'"));
    assert_non_null(strstr(st.err.msg, "cs, ratio, ms, mu"));
    strcpy(st.s.param, "cs");
    st.s.keep_body = 1;
    study_refused(&st, pts, 3, DS_EINVAL);
    assert_string_equal(st.err.param, "keep_body");
    st.s.keep_body = 0;
    study_refused(&st, pts, 2, DS_EBADLEN);
    strcpy(st.s.param, "mu");
    st.s.from = -5.0;
    study_refused(&st, pts, 3, DS_EINVAL);
    assert_non_null(strstr(st.err.msg, "-5"));
    strcpy(st.s.param, "cs");
    st.s.from = -100.0;
    st.s.to = 100.0;
    study_refused(&st, pts, 3, DS_EINVAL);
    assert_string_equal(st.err.param, "cs");
    assert_non_null(strstr(st.err.msg, ">= 0"));
    st.s.spacing = DS_VARY_LOG;
    study_refused(&st, pts, 3, DS_EINVAL);
    assert_non_null(strstr(st.err.msg, "log spacing"));
    st.s.spacing = DS_VARY_LINEAR;
    st.s.from = 100.0;
    st.s.points = 1;
    study_refused(&st, pts, 1, DS_EINVAL);
    assert_string_equal(st.err.param, "points");
}

static void keep_body_names_the_point_it_cannot_match(void **state)
{
    (void)state;
    ds_vary_point pts[4];
    study st;
    study_setup(&st, DS_MODEL_QUARTER2, C_S, "ms", 200.0, 5000.0, 4);
    st.s.keep_body = 1;
    study_refused(&st, pts, 4, DS_EUNREACHABLE);
    assert_non_null(strstr(st.err.msg, "ms = 5000 kg"));
    /* Another parameter: the message says which value of it failed. */
    strcpy(st.s.param, "kt");
    st.s.from = 2000.0;
    st.s.to = 200000.0;
    study_refused(&st, pts, 4, DS_EUNREACHABLE);
    assert_non_null(strstr(st.err.msg, "kt = 2000"));
}

/* Thesis Fig. 4.4: sprung mass 0.6..2.5 times the reference with the body pole re-matched at every point:
 * the wheel-hop mode gets faster and more damped, monotonically. */
static void heavier_car_with_body_matched_raises_wheel_hop_frequency_and_damping(void **state)
{
    (void)state;
    enum { N = 12 };
    ds_vary_point pts[N];
    study st;
    study_setup(&st, DS_MODEL_QUARTER2, C_S, "ms", 0.6 * M_S, 2.5 * M_S, N);
    st.s.keep_body = 1;
    study_run(&st, pts, N);
    const ds_mode *b0 = find_osc(&pts[0].modes, "body");
    assert_non_null(b0);
    double prev_w = 0.0, prev_z = 0.0;
    for (size_t i = 0; i < N; i++) {
        const ds_mode *b = find_osc(&pts[i].modes, "body");
        const ds_mode *w = find_osc(&pts[i].modes, "wheel_hop");
        assert_non_null(b);
        ds_check_abs(pts[i].residual, 0.0, TOL_MATCH, "body matched at point %zu", i);
        ds_check_rel(b->omega_n, b0->omega_n, TOL_MATCH, "body omega_n constant at point %zu", i);
        if (w == NULL) {
            break; /* a very heavy car may over-damp its wheel (thesis 5: "numerically larger") */
        }
        if (i > 0) {
            assert_true(w->omega_n > prev_w);
            assert_true(w->zeta > prev_z);
        }
        prev_w = w->omega_n;
        prev_z = w->zeta;
    }
    printf("    ms %.4g -> %.4g kg: wheel hop %.4g Hz -> %.4g Hz, zeta %.4g -> %.4g\n", st.s.from, st.s.to,
           find_osc(&pts[0].modes, "wheel_hop")->f_n, prev_w / (2.0 * 3.141592653589793),
           find_osc(&pts[0].modes, "wheel_hop")->zeta, prev_z);
}

/* "ratio" is the sprung mass scaled by ds_match_scale_mass: the same cars as "ms" over the same masses. */
static void mass_ratio_study_equals_the_sprung_mass_study(void **state)
{
    (void)state;
    enum { N = 4 };
    ds_vary_point by_ratio[N], by_mass[N];
    study st;
    study_setup(&st, DS_MODEL_QUARTER2, C_S, "ratio", 0.75, 1.5, N);
    st.s.keep_body = 1;
    study_run(&st, by_ratio, N);
    strcpy(st.s.param, "ms");
    st.s.from = 0.75 * M_S;
    st.s.to = 1.5 * M_S;
    study_run(&st, by_mass, N);
    for (size_t i = 0; i < N; i++) {
        ds_check_rel(by_ratio[i].vehicle.m_s, by_mass[i].vehicle.m_s, TOL_SPACING, "m_s at point %zu", i);
        ds_check_rel(by_ratio[i].vehicle.k_s, by_mass[i].vehicle.k_s, TOL_MATCH, "k_s at point %zu", i);
        ds_check_rel(by_ratio[i].c_s, by_mass[i].c_s, TOL_MATCH, "c_s at point %zu", i);
    }
}

/* Coefficients (ascending) of det(M s^2 + C s + K) of the 2-DoF quarter car, by hand, with s = w0 z
 * and divided by m_s m_u w0^4 so all are O(1): sign and zeros of the discriminant are unchanged. */
static void scaled_quartic(double c, double a[5])
{
    const double w0 = sqrt(K_T / M_U);
    double r[5];
    r[4] = M_S * M_U;
    r[3] = M_S * (c + C_T) + M_U * c;
    r[2] = M_S * (K_S + K_T) + M_U * K_S + c * C_T;
    r[1] = c * K_T + K_S * C_T;
    r[0] = K_S * K_T;
    double p = 1.0;
    for (size_t i = 0; i < 5; i++) {
        a[i] = r[i] * p / (M_S * M_U * pow(w0, 4));
        p *= w0;
    }
}

/* Discriminant of a4 x^4 + a3 x^3 + a2 x^2 + a1 x + a0: > 0 for two complex pairs (or four real roots),
 * < 0 for one complex pair and two real roots. */
static double discriminant(double c, void *params)
{
    (void)params;
    double q[5];
    scaled_quartic(c, q);
    const double a = q[4], b = q[3], cc = q[2], d = q[1], e = q[0];
    return 256 * a * a * a * e * e * e - 192 * a * a * b * d * e * e - 128 * a * a * cc * cc * e * e +
           144 * a * a * cc * d * d * e - 27 * a * a * d * d * d * d + 144 * a * b * b * cc * e * e -
           6 * a * b * b * d * d * e - 80 * a * b * cc * cc * d * e + 18 * a * b * cc * d * d * d +
           16 * a * cc * cc * cc * cc * e - 4 * a * cc * cc * cc * d * d - 27 * b * b * b * b * e * e +
           18 * b * b * b * cc * d * e - 4 * b * b * b * d * d * d - 4 * b * b * cc * cc * cc * e +
           b * b * cc * cc * d * d;
}

static double discriminant_root(double lo, double hi)
{
    gsl_function fn = {discriminant, NULL};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    assert_non_null(s);
    assert_int_equal(gsl_root_fsolver_set(s, &fn, lo, hi), GSL_SUCCESS);
    double root = NAN;
    for (int it = 0; it < 200; it++) {
        assert_int_equal(gsl_root_fsolver_iterate(s), GSL_SUCCESS);
        root = gsl_root_fsolver_root(s);
        if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0.0, BRENT_EPSREL) ==
            GSL_SUCCESS) {
            break;
        }
    }
    gsl_root_fsolver_free(s);
    return root;
}

/* Every sign change of the discriminant over [lo, hi], from a dense log scan refined by Brent. */
static size_t discriminant_roots(double lo, double hi, double roots[], size_t cap)
{
    enum { SCAN = 20000 };
    size_t n = 0;
    double x0 = lo, d0 = discriminant(lo, NULL);
    for (size_t i = 1; i <= SCAN; i++) {
        double x1 = lo * pow(hi / lo, (double)i / SCAN), d1 = discriminant(x1, NULL);
        if ((d0 > 0.0) != (d1 > 0.0) && n < cap) {
            roots[n++] = discriminant_root(x0, x1);
        }
        x0 = x1;
        d0 = d1;
    }
    return n;
}

static size_t n_oscillatory(const ds_modes *m)
{
    size_t n = 0;
    for (size_t k = 0; k < m->n; k++) {
        n += m->mode[k].oscillatory != 0;
    }
    return n;
}

/* Thesis Fig. 4.5 and section 5: raising c_s raises the body frequency, lowers the wheel-hop frequency
 * and raises its damping until the wheel mode turns real; every over-damping point is where the
 * discriminant of the characteristic quartic changes sign. For this car there are three: the wheel hop
 * turns real, then the body pair too (all four poles real), then the two masses locked together on the
 * tyre form a new pair, the one oscillatory mode left. */
static void raising_cs_overdamps_the_wheel_where_the_discriminant_changes_sign(void **state)
{
    (void)state;
    enum { N = 61 };
    ds_vary_point pts[N];
    study st;
    study_setup(&st, DS_MODEL_QUARTER2, C_S, "cs", 300.0, 30000.0, N);
    st.s.spacing = DS_VARY_LOG;
    study_run(&st, pts, N);

    /* Independent: the discriminant's sign changes, by a dense scan and Brent. */
    double roots[8];
    size_t n_roots = discriminant_roots(st.s.from, st.s.to, roots, 8);
    assert_int_equal(n_roots, 3);
    assert_int_equal(st.res.n_crossings, n_roots);
    static const char *const label[3] = {"wheel_hop", "body", "body_and_wheel_on_tyre"};
    static const int above[3] = {1, 1, 0};
    for (size_t i = 0; i < 3; i++) {
        const ds_vary_crossing *x = &st.res.crossing[i];
        printf("    %s turns real %s c_s = %.15g N s/m (discriminant: %.15g, rel diff %.2g)\n", x->mode,
               x->overdamped_above ? "above" : "below", x->at, roots[i], fabs(x->at / roots[i] - 1.0));
        ds_check_rel(x->at, roots[i], TOL_CROSSING, "over-damping point %zu vs discriminant root", i);
        assert_string_equal(x->mode, label[i]);
        assert_int_equal(x->overdamped_above, above[i]);
    }
    const ds_mode *body = find_osc(&st.res.crossing[0].modes, "body");
    assert_non_null(body);
    printf("    body zeta where the wheel hop turns real: %.4f\n", body->zeta);

    /* Trends before the first point. */
    double prev_b = 0.0, prev_w = INFINITY, prev_z = 0.0;
    for (size_t i = 0; i < N && pts[i].value < st.res.crossing[0].at; i++) {
        const ds_mode *b = find_osc(&pts[i].modes, "body");
        const ds_mode *w = find_osc(&pts[i].modes, "wheel_hop");
        assert_non_null(b);
        assert_non_null(w);
        assert_true(b->omega_n > prev_b);
        assert_true(w->omega_n < prev_w);
        assert_true(w->zeta > prev_z);
        prev_b = b->omega_n;
        prev_w = w->omega_n;
        prev_z = w->zeta;
    }
    /* Between and past them: which pairs oscillate, at the middle of each window (the grid may have no
     * point inside the narrow all-real window). */
    ds_model model;
    check_ok(ds_model_build(&model, &st.v, &st.err), &st.err);
    const double probe[3] = {0.5 * (st.res.crossing[0].at + st.res.crossing[1].at),
                             0.5 * (st.res.crossing[1].at + st.res.crossing[2].at), 1.5 * st.res.crossing[2].at};
    static const size_t expect_osc[3] = {1, 0, 1};
    static const char *const expect_label[3] = {"body", NULL, "body_and_wheel_on_tyre"};
    for (size_t i = 0; i < 3; i++) {
        ds_modes m;
        const double c_mount[DS_MAX_MOUNTS] = {probe[i], probe[i]};
        check_ok(ds_modes_compute_linear(&model, c_mount, &m, &st.err), &st.err);
        assert_int_equal(n_oscillatory(&m), expect_osc[i]);
        if (expect_label[i] != NULL) {
            assert_non_null(find_osc(&m, expect_label[i]));
        }
    }
}

/* As c_s -> infinity the damper locks the masses together: one mass m_s + m_u on the tyre, whose poles
 * solve (m_s + m_u) s^2 + c_t s + k_t = 0, so omega_n -> sqrt(k_t / (m_s + m_u)); the gap shrinks ~1/c_s. */
static void past_over_damping_the_tyre_mode_tends_to_the_combined_mass_limit(void **state)
{
    (void)state;
    enum { N = 4 };
    ds_vary_point pts[N];
    study st;
    study_setup(&st, DS_MODEL_QUARTER2, C_S, "cs", 1e4, 1e7, N);
    st.s.spacing = DS_VARY_LOG;
    study_run(&st, pts, N);
    const double limit = sqrt(K_T / (M_S + M_U));
    double prev_gap = INFINITY;
    for (size_t i = 0; i < N; i++) {
        const ds_mode *m = find_osc(&pts[i].modes, "body_and_wheel_on_tyre");
        assert_non_null(m);
        assert_null(find_osc(&pts[i].modes, "body"));
        double gap = fabs(m->omega_n / limit - 1.0);
        printf("    c_s = %.3g N s/m: tyre mode %.10g rad/s, limit %.10g, gap %.3g\n", pts[i].value, m->omega_n, limit,
               gap);
        if (i > 0) {
            /* Tenfold c_s: the gap must shrink at least fivefold (it is O(1/c_s)). */
            assert_true(gap < prev_gap / 5.0);
        }
        prev_gap = gap;
    }
    /* At c_s = 1e7 N s/m the gap is O(1e-4) or less. */
    assert_true(prev_gap < 1e-3);
}

static void half_roll_tracks_all_four_modes(void **state)
{
    (void)state;
    enum { N = 5 };
    ds_vary_point pts[N];
    study st;
    study_setup(&st, DS_MODEL_HALF_ROLL, 1500.0, "kr", 0.0, 40000.0, N);
    study_run(&st, pts, N);
    static const char *const labels[] = {"bounce", "roll", "hop", "tramp"};
    double prev_roll = 0.0, bounce0 = find_osc(&pts[0].modes, "bounce")->omega_n;
    for (size_t i = 0; i < N; i++) {
        for (size_t k = 0; k < 4; k++) {
            assert_non_null(find_osc(&pts[i].modes, labels[k]));
        }
        /* An anti-roll bar stiffens roll only: roll gets faster, bounce is untouched (symmetric car). */
        double roll = find_osc(&pts[i].modes, "roll")->omega_n;
        assert_true(roll > prev_roll);
        prev_roll = roll;
        ds_check_rel(find_osc(&pts[i].modes, "bounce")->omega_n, bounce0, TOL_DECOUPLED, "bounce independent of k_r");
    }
}

/* A pair can turn real and oscillate again between two grid points whose ends show the same count (the
 * half-roll bounce pair is real only for cs in about 5872..6003 N s/m): a coarse grid must still find
 * every transition a fine grid finds, at the same values. */
static void a_coarse_grid_finds_every_transition_of_a_fine_grid(void **state)
{
    (void)state;
    enum { COARSE = 8, FINE = 400 };
    static ds_vary_point coarse_pts[COARSE], fine_pts[FINE];
    ds_vary_result coarse, fine;
    study st;
    study_setup(&st, DS_MODEL_HALF_ROLL, 1500.0, "cs", 500.0, 20000.0, FINE);
    check_ok(ds_vary_run(&st.v, &st.d, &st.s, fine_pts, FINE, &fine, &st.err), &st.err);
    st.s.points = COARSE;
    check_ok(ds_vary_run(&st.v, &st.d, &st.s, coarse_pts, COARSE, &coarse, &st.err), &st.err);
    /* hop, tramp, bounce turning real; bounce_on_tyres turning complex; roll; roll_on_tyres. */
    assert_int_equal(fine.n_crossings, 6);
    assert_int_equal(coarse.n_crossings, fine.n_crossings);
    for (size_t i = 0; i < fine.n_crossings; i++) {
        const ds_vary_crossing *a = &coarse.crossing[i], *b = &fine.crossing[i];
        printf("    %s %s cs = %.15g (fine grid %.15g)\n", a->mode, a->overdamped_above ? "real above" : "real below",
               a->at, b->at);
        assert_string_equal(a->mode, b->mode);
        assert_int_equal(a->overdamped_above, b->overdamped_above);
        ds_check_rel(a->at, b->at, TOL_CROSSING, "transition %zu, coarse vs fine grid", i);
    }
    /* Independent of the scan: in the middle of the bounce window the bounce pair is real, and just
     * outside it the count is what it is at both ends of the coarse interval holding it. */
    ds_model model;
    check_ok(ds_model_build(&model, &st.v, &st.err), &st.err);
    ds_modes in, before;
    const double c_in[DS_MAX_MOUNTS] = {5940.0, 5940.0}, c_before[DS_MAX_MOUNTS] = {5800.0, 5800.0};
    check_ok(ds_modes_compute_linear(&model, c_in, &in, &st.err), &st.err);
    check_ok(ds_modes_compute_linear(&model, c_before, &before, &st.err), &st.err);
    assert_int_equal(n_oscillatory(&before), 2);
    assert_int_equal(n_oscillatory(&in), 1);
    assert_null(find_osc(&in, "bounce"));
    assert_true(coarse.crossing[2].at > 5800.0 && coarse.crossing[2].at < 5940.0);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(range_text_is_parsed_with_default_points),
        cmocka_unit_test(bad_ranges_name_the_problem),
        cmocka_unit_test(linear_and_log_spacing_hit_both_ends),
        cmocka_unit_test(unknown_parameter_and_bad_combinations_are_refused),
        cmocka_unit_test(keep_body_names_the_point_it_cannot_match),
        cmocka_unit_test(mass_ratio_study_equals_the_sprung_mass_study),
        cmocka_unit_test(heavier_car_with_body_matched_raises_wheel_hop_frequency_and_damping),
        cmocka_unit_test(raising_cs_overdamps_the_wheel_where_the_discriminant_changes_sign),
        cmocka_unit_test(past_over_damping_the_tyre_mode_tends_to_the_combined_mass_limit),
        cmocka_unit_test(half_roll_tracks_all_four_modes),
        cmocka_unit_test(a_coarse_grid_finds_every_transition_of_a_fine_grid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
