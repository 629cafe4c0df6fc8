/* test_match.c: response matching (match.h) against independent truths: the 1-DoF closed form (eq. 4.1),
 * the 2-DoF characteristic quartic solved with gsl_poly_complex_solve, and its pole condition solved in
 * closed form for (k', c'); verification runs bound body and wheel differences.
 * SPDX-License-Identifier: MIT */
#include "ds_check.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_poly.h>

#include <dampspec/dampspec.h>
#include <dampspec/match.h>

/* The 1dof rule is two multiplications: a few ulps. */
#define TOL_CLOSED_FORM (4.0 * DBL_EPSILON)
/* Eigenvalues of an 8x8 state matrix whose norm is ~1e4 rad/s against poles ~7 rad/s: rounding reaches
 * ~1e-13 relative in the body pole. */
#define TOL_EIGEN 1e-12
/* What the issue asks of the 2dof match. */
#define TOL_MATCH 1e-10
/* The closed-form (k', c') of the quartic vs the root finder's: both ride on pole accuracy ~1e-13, and
 * the map pole -> (k, c) amplifies by the conditioning of the 2x2 system (~1e2). */
#define TOL_KC 1e-9
/* The exact integrator reproduces a linear response to rounding; both cars are simulated alike. */
#define TOL_STEP_1DOF 1e-9

static const double M_S = 439.38, M_U = 42.27, K_S = 22589.2, K_T = 200000.0, C_T = 352.27, C_S = 2113.62;

static void quarter(ds_vehicle *v, ds_model_kind kind)
{
    ds_vehicle_default(v, kind);
}

static void check_ok(ds_status st, const ds_error *err)
{
    if (st != DS_OK) {
        fprintf(stderr, "unexpected failure: %s (%s)\n", err->msg, ds_status_str(st));
    }
    assert_int_equal(st, DS_OK);
}

/* Coefficients (ascending) of det(M s^2 + C s + K) of the 2-DoF quarter car, derived by hand:
 * (m_s s^2 + c s + k)(m_u s^2 + (c + c_t) s + k + k_t) - (c s + k)^2. */
static void quartic(double ms, double mu, double k, double c, double kt, double ct, double a[5])
{
    a[4] = ms * mu;
    a[3] = ms * (c + ct) + mu * c;
    a[2] = ms * (k + kt) + mu * k + c * ct;
    a[1] = c * kt + k * ct;
    a[0] = k * kt;
}

/* The body pole (the slow complex pair, im > 0) of a quarter2 car from its quartic. */
static void body_pole_quartic(double ms, double mu, double k, double c, double kt, double ct, double *re, double *im)
{
    double a[5], z[8];
    quartic(ms, mu, k, c, kt, ct, a);
    gsl_poly_complex_workspace *w = gsl_poly_complex_workspace_alloc(5);
    assert_non_null(w);
    assert_int_equal(gsl_poly_complex_solve(a, 5, w, z), 0);
    gsl_poly_complex_workspace_free(w);
    double best = INFINITY;
    for (size_t i = 0; i < 4; i++) {
        double zr = z[2 * i], zi = z[2 * i + 1];
        if (zi > 0.0 && hypot(zr, zi) < best) {
            best = hypot(zr, zi);
            *re = zr;
            *im = zi;
        }
    }
    assert_true(isfinite(best));
}

/* The pole condition solved for (k, c): with s the target pole, T = m_u s^2 + c_t s + k_t, the quartic
 * vanishes iff P = c s + k = -m_s s^2 T / (m_s s^2 + T); P is linear in (k, c), so
 * c = Im P / Im s, k = Re P - c Re s. An independent closed form the root finder never sees. */
static void pole_placement(double ms, double mu, double kt, double ct, double sre, double sim, double *k, double *c)
{
    double s2r = sre * sre - sim * sim, s2i = 2.0 * sre * sim; /* s^2 */
    double tr = mu * s2r + ct * sre + kt, ti = mu * s2i + ct * sim;
    double nr = -ms * (s2r * tr - s2i * ti), ni = -ms * (s2r * ti + s2i * tr); /* -m_s s^2 T */
    double dr = ms * s2r + tr, di = ms * s2i + ti;                             /* m_s s^2 + T */
    double den = dr * dr + di * di;
    double pr = (nr * dr + ni * di) / den, pim = (ni * dr - nr * di) / den;
    *c = pim / sim;
    *k = pr - *c * sre;
}

/* One match as most tests set it up: the reference car of a kind, a damper, the car ratio times as heavy
 * (ds_match_scale_mass) and the result of matching them. */
typedef struct match_case {
    ds_vehicle ref, target;
    ds_damper d;
    ds_match_result r;
    ds_error err;
} match_case;

/* Options for method (the defaults otherwise). */
static ds_match_options options_for(ds_match_method method)
{
    ds_match_options opt;
    ds_match_options_default(&opt);
    opt.method = method;
    return opt;
}

/* Match the reference car of kind with damper d (already in mc->d) to the car ratio times as heavy. */
static void match_damper(match_case *mc, ds_model_kind kind, double ratio, ds_match_method method)
{
    quarter(&mc->ref, kind);
    check_ok(ds_match_scale_mass(&mc->ref, ratio, &mc->target, &mc->err), &mc->err);
    /* 2dof goes through NULL options (the library's defaults), as most callers ask for it. */
    const ds_match_options opt = options_for(method);
    const ds_match_options *o = method == DS_MATCH_2DOF ? NULL : &opt;
    check_ok(ds_match_compute(&mc->ref, &mc->d, &mc->target, o, &mc->r, &mc->err), &mc->err);
}

/* The same with the thesis's linear damper C_S. */
static void match_linear(match_case *mc, ds_model_kind kind, double ratio, ds_match_method method)
{
    check_ok(ds_damper_linear(&mc->d, C_S, &mc->err), &mc->err);
    match_damper(mc, kind, ratio, method);
}

/* A 0.05 m road step and default simulation options (duration > 0 replaces the default). */
static void step_case(ds_road *road, ds_sim_options *so, double duration)
{
    ds_error err;
    check_ok(ds_road_step(road, 0.05, 0.0, &err), &err);
    ds_sim_options_default(so);
    if (duration > 0.0) {
        so->duration = duration;
    }
}

/* Both cars of a match on a 0.05 m step (duration > 0 replaces the default). */
static void verify_step(const ds_match_result *r, double duration, ds_match_verification *v)
{
    ds_road road;
    ds_sim_options so;
    ds_error err;
    step_case(&road, &so, duration);
    check_ok(ds_match_verify(r, &road, &so, v, &err), &err);
}

static void one_dof_rule_reproduces_closed_form_exactly(void **state)
{
    (void)state;
    match_case mc;
    const double ratio = 1.3717;
    match_linear(&mc, DS_MODEL_QUARTER1, ratio, DS_MATCH_1DOF);
    const ds_match_result r = mc.r;
    ds_check_rel(r.vehicle.m_s, M_S * ratio, TOL_CLOSED_FORM, "new m_s");
    ds_check_rel(r.k_new, K_S * ratio, TOL_CLOSED_FORM, "k' = k m'/m");
    ds_check_rel(r.c_new, C_S * ratio, TOL_CLOSED_FORM, "c' = c m'/m (eq. 4.1)");
    ds_check_rel(r.damper.slope[0], C_S * ratio, TOL_CLOSED_FORM, "damper slope");
    /* Poles of m s^2 + c s + k: -c/2m +- i sqrt(k/m - (c/2m)^2); the ratio cancels. */
    double sigma = C_S / (2.0 * M_S), wd = sqrt(K_S / M_S - sigma * sigma);
    ds_check_rel(r.target_re, -sigma, TOL_EIGEN, "reference body pole re");
    ds_check_rel(r.target_im, wd, TOL_EIGEN, "reference body pole im");
    ds_check_rel(r.pole_re, -sigma, TOL_EIGEN, "new body pole re");
    ds_check_rel(r.pole_im, wd, TOL_EIGEN, "new body pole im");
    assert_true(r.residual <= TOL_EIGEN);
    assert_int_equal(r.iterations, 0);
}

static void one_dof_step_response_of_new_car_equals_reference(void **state)
{
    (void)state;
    match_case mc;
    ds_match_verification v;
    match_linear(&mc, DS_MODEL_QUARTER1, 0.6183, DS_MATCH_1DOF);
    verify_step(&mc.r, 4.0, &v);
    assert_int_equal(v.has_wheel, 0);
    printf("    quarter1 ratio 0.6183 step: max |x' - x| = %.3g m (rel %.3g), RMS rel %.3g\n", v.body.peak_diff,
           v.body.peak_rel, v.body.rms_rel);
    assert_true(v.body.peak_ref > 0.05);
    ds_check_abs(v.body.peak_diff / v.body.peak_ref, 0.0, TOL_STEP_1DOF, "1dof step: max |x' - x| / max |x|");
    ds_check_abs(v.body.rms_rel, 0.0, TOL_STEP_1DOF, "1dof step: RMS relative difference");
}

static void two_dof_body_pole_matches_target_to_1e10(void **state)
{
    (void)state;
    match_case mc;
    const double ratio = 1.2;
    match_linear(&mc, DS_MODEL_QUARTER2, ratio, DS_MATCH_2DOF);
    const ds_match_result r = mc.r;
    assert_int_equal(r.method, DS_MATCH_2DOF);
    assert_string_equal(r.body_label, "body");

    /* Target from the quartic, independently of the eigen-solver. */
    double tre = 0.0, tim = 0.0;
    body_pole_quartic(M_S, M_U, K_S, C_S, K_T, C_T, &tre, &tim);
    ds_check_rel(r.target_re, tre, TOL_EIGEN, "target re vs quartic");
    ds_check_rel(r.target_im, tim, TOL_EIGEN, "target im vs quartic");

    /* The new car's body pole, again from its quartic. */
    double nre = 0.0, nim = 0.0;
    body_pole_quartic(M_S * ratio, M_U, r.k_new, r.c_new, K_T, C_T, &nre, &nim);
    double rel = hypot(nre - tre, nim - tim) / hypot(tre, tim);
    printf("    2dof ratio 1.2: k' = %.10g N/m, c' = %.10g N s/m, %zu iterations, residual %.3g, quartic %.3g\n",
           r.k_new, r.c_new, r.iterations, r.residual, rel);
    ds_check_abs(rel, 0.0, TOL_MATCH, "new body pole from the quartic vs target (relative)");
    ds_check_abs(r.residual, 0.0, TOL_MATCH, "reported residual");
    assert_true(r.iterations >= 1 && r.iterations <= 50);

    /* And (k', c') themselves from the closed-form pole placement. */
    double k = 0.0, c = 0.0;
    pole_placement(M_S * ratio, M_U, K_T, C_T, tre, tim, &k, &c);
    ds_check_rel(r.k_new, k, TOL_KC, "k' vs closed-form pole placement");
    ds_check_rel(r.c_new, c, TOL_KC, "c' vs closed-form pole placement");
    /* The 2dof answer differs from the 1dof rule: the wheel carries part of the spring. */
    assert_true(fabs(r.k_new / (K_S * ratio) - 1.0) > 1e-4);
}

/* Review of issue 9: with stiff tyres the eigen-solver's rounding in the body pole (relative about
 * eps (|p_hop| / |p_body|)^2 / 2: 2e-12 at k_t 1e8, 1e-10 at 1e9 N/m) is above the default epsrel 1e-12,
 * and `match --method 2dof --kt 1e8` said "unreachable" while its closest pair was the target. Each must
 * now converge, and (k', c') must equal the closed-form pole placement (an independent formula that never
 * calls the eigen-solver) within what that rounding allows: TOL_STIFF_KC, the pole error times the 2x2
 * system's conditioning (~1e2) with a margin. */
#define TOL_STIFF_KC 1e-7
static void two_dof_match_converges_with_stiff_tyres(void **state)
{
    (void)state;
    const double kts[] = {1e8, 5e8, 1e9};
    for (size_t i = 0; i < sizeof kts / sizeof kts[0]; i++) {
        ds_vehicle ref, target;
        ds_damper d;
        ds_error err;
        quarter(&ref, DS_MODEL_QUARTER2);
        check_ok(ds_vehicle_set(&ref, "kt", kts[i], &err), &err);
        check_ok(ds_damper_linear(&d, C_S, &err), &err);
        const double ratio = 500.0 / M_S;
        check_ok(ds_match_scale_mass(&ref, ratio, &target, &err), &err);
        ds_match_result r;
        ds_status st = ds_match_compute(&ref, &d, &target, NULL, &r, &err);
        if (st != DS_OK) {
            print_error("k_t = %g N/m: %s\n", kts[i], err.msg);
        }
        assert_int_equal(st, DS_OK);
        double k = 0.0, c = 0.0;
        pole_placement(M_S * ratio, M_U, kts[i], C_T, r.target_re, r.target_im, &k, &c);
        printf("    k_t %g: k' = %.10g (closed form %.10g), c' = %.10g (%.10g), residual %.3g\n", kts[i], r.k_new, k,
               r.c_new, c, r.residual);
        ds_check_rel(r.k_new, k, TOL_STIFF_KC, "k' vs closed-form pole placement, k_t %g", kts[i]);
        ds_check_rel(r.c_new, c, TOL_STIFF_KC, "c' vs closed-form pole placement, k_t %g", kts[i]);
        ds_check_abs(r.residual, 0.0, 1e-8, "residual, k_t %g", kts[i]);
    }
}

static void two_dof_matching_moves_the_wheel_hop_mode(void **state)
{
    (void)state;
    match_case mc;
    match_linear(&mc, DS_MODEL_QUARTER2, 1.5, DS_MATCH_2DOF);
    const ds_match_result r = mc.r;
    assert_string_equal(r.wheel_label, "wheel_hop");
    const ds_mode *w0 = ds_modes_find(&r.reference_modes, "wheel_hop");
    const ds_mode *w1 = ds_modes_find(&r.new_modes, "wheel_hop");
    assert_non_null(w0);
    assert_non_null(w1);
    ds_check_rel(r.wheel_domega_n, w1->omega_n - w0->omega_n, TOL_CLOSED_FORM, "reported wheel shift");
    /* Thesis Fig. 4.4: heavier car, body matched: wheel hop faster and more damped. */
    assert_true(r.wheel_domega_n > 0.0);
    assert_true(r.wheel_dzeta > 0.0);
}

static void one_dof_rule_on_a_two_dof_car_misses_the_pole(void **state)
{
    (void)state;
    match_case m1, m2;
    match_linear(&m1, DS_MODEL_QUARTER2, 1.2, DS_MATCH_1DOF);
    match_linear(&m2, DS_MODEL_QUARTER2, 1.2, DS_MATCH_2DOF);
    const ds_match_result r1 = m1.r, r2 = m2.r;
    printf("    quarter2 ratio 1.2: 1dof residual %.3g, 2dof residual %.3g\n", r1.residual, r2.residual);
    /* The 1dof rule is a close first guess on the 2-DoF car (thesis 4.1.2: dominant poles lie near the
     * 1-DoF poles), not an exact match. */
    assert_true(r1.residual > 1e-4 && r1.residual < 0.1);
    assert_true(r2.residual < TOL_MATCH);
}

static void unreachable_target_names_the_closest_pair(void **state)
{
    (void)state;
    ds_vehicle ref, target;
    ds_damper d;
    ds_match_result r;
    ds_error err;
    quarter(&ref, DS_MODEL_QUARTER2);
    check_ok(ds_damper_linear(&d, C_S, &err), &err);
    /* A car ten times heavier cannot bounce at 1.14 Hz on a 200 kN/m tyre: even a rigid suspension gives
     * sqrt(k_t / m_s') = 2.1 rad/s. The closed form confirms no positive (k, c) exists. */
    const double ratio = 10.0;
    double tre = 0.0, tim = 0.0, k = 0.0, c = 0.0;
    body_pole_quartic(M_S, M_U, K_S, C_S, K_T, C_T, &tre, &tim);
    pole_placement(M_S * ratio, M_U, K_T, C_T, tre, tim, &k, &c);
    assert_true(k <= 0.0 || c < 0.0);
    check_ok(ds_match_scale_mass(&ref, ratio, &target, &err), &err);
    ds_error_clear(&err);
    ds_status st = ds_match_compute(&ref, &d, &target, NULL, &r, &err);
    printf("    %s\n", err.msg);
    assert_int_equal(st, DS_EUNREACHABLE);
    assert_string_equal(err.param, "ms");
    assert_non_null(strstr(err.msg, "closest"));
    assert_non_null(strstr(err.msg, "4393.8"));
    /* The closest car is filled in, and it is not the target. */
    assert_true(r.residual > 1e-3);
    assert_true(r.k_new > 0.0 && r.c_new >= 0.0);
}

/* Where reach ends: the closed-form k'(r) of the pole condition crosses zero at r*; just below, the root
 * finder must find the (soft-sprung) car, just above it must report DS_EUNREACHABLE. */
#define REACH_EDGE_MARGIN 1e-5 /* relative step off r*: k' ~ 6 N/m there (measured rel error 4e-8) */
/* k' near the edge is a small difference of O(k_t) terms: its relative error grows as k_t / k'. */
#define TOL_K_EDGE 1e-6

static void reach_ends_where_the_closed_form_spring_rate_turns_negative(void **state)
{
    (void)state;
    ds_vehicle ref, target;
    ds_damper d;
    ds_match_result r;
    ds_error err;
    quarter(&ref, DS_MODEL_QUARTER2);
    check_ok(ds_damper_linear(&d, C_S, &err), &err);
    double tre = 0.0, tim = 0.0, k = 0.0, c = 0.0;
    body_pole_quartic(M_S, M_U, K_S, C_S, K_T, C_T, &tre, &tim);
    double lo = 1.0, hi = 20.0;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; it++) {
        double mid = 0.5 * (lo + hi);
        pole_placement(M_S * mid, M_U, K_T, C_T, tre, tim, &k, &c);
        if (k > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    const double r_edge = lo;
    printf("    reach ends at mass ratio %.10g (m_s = %.6g kg)\n", r_edge, r_edge * M_S);

    const double below = r_edge * (1.0 - REACH_EDGE_MARGIN);
    check_ok(ds_match_scale_mass(&ref, below, &target, &err), &err);
    check_ok(ds_match_compute(&ref, &d, &target, NULL, &r, &err), &err);
    pole_placement(M_S * below, M_U, K_T, C_T, tre, tim, &k, &c);
    assert_true(k > 0.0 && k < 1e-3 * K_S);
    printf("    just below: k' = %.6g N/m (closed form %.6g, rel diff %.2g), %zu iterations\n", r.k_new, k,
           fabs(r.k_new / k - 1.0), r.iterations);
    ds_check_rel(r.k_new, k, TOL_K_EDGE, "soft spring near the edge (k' is a small difference)");
    ds_check_rel(r.c_new, c, TOL_KC, "c' near the edge");

    const double above = r_edge * (1.0 + REACH_EDGE_MARGIN);
    check_ok(ds_match_scale_mass(&ref, above, &target, &err), &err);
    ds_error_clear(&err);
    assert_int_equal(ds_match_compute(&ref, &d, &target, NULL, &r, &err), DS_EUNREACHABLE);
    assert_non_null(strstr(err.msg, "k -> 0"));
}

static void mass_ratio_must_be_positive(void **state)
{
    (void)state;
    ds_vehicle ref, target;
    ds_error err;
    quarter(&ref, DS_MODEL_QUARTER2);
    target = ref;
    target.m_s = 123.0;
    const double bad[] = {0.0, -0.5, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ds_error_clear(&err);
        assert_int_equal(ds_match_scale_mass(&ref, bad[i], &target, &err), DS_EINVAL);
        assert_string_equal(err.param, "mass_ratio");
        assert_non_null(strstr(err.msg, "> 0"));
        ds_check_rel(target.m_s, 123.0, 0.0, "target untouched on failure");
    }
}

static void bad_options_and_mismatched_cars_are_refused(void **state)
{
    (void)state;
    ds_vehicle ref, other;
    ds_damper d, zero;
    ds_match_options opt;
    ds_match_result r;
    ds_error err;
    quarter(&ref, DS_MODEL_QUARTER2);
    quarter(&other, DS_MODEL_QUARTER1);
    check_ok(ds_damper_linear(&d, C_S, &err), &err);
    check_ok(ds_damper_linear(&zero, 0.0, &err), &err);
    ds_error_clear(&err);
    assert_int_equal(ds_match_compute(&ref, &d, &other, NULL, &r, &err), DS_EINVAL);
    assert_string_equal(err.param, "model");
    ds_error_clear(&err);
    assert_int_equal(ds_match_compute(&ref, &zero, &ref, NULL, &r, &err), DS_EINVAL);
    assert_string_equal(err.param, "c_s");
    ds_match_options_default(&opt);
    opt.epsrel = 0.0;
    ds_error_clear(&err);
    assert_int_equal(ds_match_compute(&ref, &d, &ref, &opt, &r, &err), DS_EINVAL);
    assert_string_equal(err.param, "epsrel");
    ds_match_options_default(&opt);
    opt.max_iter = 0;
    ds_error_clear(&err);
    assert_int_equal(ds_match_compute(&ref, &d, &ref, &opt, &r, &err), DS_EINVAL);
    assert_string_equal(err.param, "max_iter");
    ds_vehicle bad = ref;
    bad.m_u = -4.2;
    ds_error_clear(&err);
    assert_int_equal(ds_match_compute(&ref, &d, &bad, NULL, &r, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "-4.2"));
    ds_match_method m = DS_MATCH_2DOF;
    ds_error_clear(&err);
    assert_int_equal(ds_match_method_parse("3dof", &m, &err), DS_EINVAL);
    assert_string_equal(err.param, "method");
    assert_non_null(strstr(err.msg, "3dof"));
    assert_int_equal(ds_match_method_parse("1dof", &m, &err), DS_OK);
    assert_int_equal(m, DS_MATCH_1DOF);
}

static void knee_curve_is_scaled_by_the_low_speed_gain_with_knees_kept(void **state)
{
    (void)state;
    match_case mc;
    const ds_damper_side reb = {C_S, 0.37 * C_S, 0.13}, comp = {C_S, 0.41 * C_S, 0.11};
    check_ok(ds_damper_knee(&mc.d, &reb, &comp, &mc.err), &mc.err);
    match_damper(&mc, DS_MODEL_QUARTER2, 1.2, DS_MATCH_2DOF);
    const ds_damper d = mc.d;
    const ds_match_result r = mc.r;
    /* The low-speed slope plays the linear car's c (thesis 3.3.1): gain = c_LS'/c_LS (eq. 3.9). */
    ds_check_rel(r.gain, r.c_new / C_S, TOL_CLOSED_FORM, "gain = c_LS'/c_LS");
    assert_int_equal(r.damper.n_bp, d.n_bp);
    for (size_t i = 0; i < d.n_bp; i++) {
        ds_check_rel(r.damper.bp[i], d.bp[i], 0.0, "knee %zu kept", i);
    }
    for (size_t i = 0; i <= d.n_bp; i++) {
        ds_check_rel(r.damper.slope[i], r.gain * d.slope[i], TOL_CLOSED_FORM, "slope %zu scaled", i);
    }
    ds_check_rel(r.damper.rebound.hs, r.gain * 0.37 * C_S, TOL_CLOSED_FORM, "rebound HS scaled");
    ds_check_abs(r.residual, 0.0, TOL_MATCH, "linearised body pole matched");
}

/* Bound on the body-step difference of the scaled knee curve: measured 3.2e-3 relative RMS and 7.0e-3
 * relative peak at ratio 1.2 (the linearised poles match; the cars cross the knee at different instants,
 * so the match is close, not exact). About 3x margin. */
#define KNEE_BODY_RMS_BOUND 0.01

static void knee_curve_match_keeps_the_body_step_close(void **state)
{
    (void)state;
    match_case mc;
    ds_match_verification v;
    const ds_damper_side side = {C_S, 0.35 * C_S, 0.1};
    check_ok(ds_damper_knee(&mc.d, &side, &side, &mc.err), &mc.err);
    match_damper(&mc, DS_MODEL_QUARTER2, 1.2, DS_MATCH_2DOF);
    verify_step(&mc.r, 0.0, &v);
    printf("    knee curve ratio 1.2 step: body RMS diff %.3g (rel %.3g), peak diff %.3g (rel %.3g); wheel RMS rel "
           "%.3g, peak rel %.3g\n",
           v.body.rms_diff, v.body.rms_rel, v.body.peak_diff, v.body.peak_rel, v.wheel.rms_rel, v.wheel.peak_rel);
    assert_true(v.body.rms_rel < KNEE_BODY_RMS_BOUND);
    assert_true(v.body.peak_rel < 2.0 * KNEE_BODY_RMS_BOUND);
}

/* Linear quarter2, ratio 1.2, 0.05 m step: the matched body pole pair leaves only the (small, fast)
 * wheel-mode residue and the moved zero in the body response; measured body RMS rel 1.4e-3, the wheel's
 * 7.7e-3. About 3x margin. */
#define LINEAR_BODY_RMS_BOUND 0.005

static void two_dof_match_keeps_the_body_step_and_moves_the_wheel(void **state)
{
    (void)state;
    match_case mc;
    ds_match_verification v, vs;
    ds_road sweep;
    ds_sim_options so;
    ds_error err;
    match_linear(&mc, DS_MODEL_QUARTER2, 1.2, DS_MATCH_2DOF);
    verify_step(&mc.r, 0.0, &v);
    assert_string_equal(v.body.channel, "body_displacement");
    assert_string_equal(v.wheel.channel, "wheel_displacement");
    check_ok(ds_road_sweep(&sweep, 0.5, 15.0, 30.0, DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT, 0.01, &err), &err);
    ds_sim_options_default(&so);
    so.duration = 32.0;
    check_ok(ds_match_verify(&mc.r, &sweep, &so, &vs, &err), &err);
    printf("    quarter2 ratio 1.2 step: body RMS rel %.3g peak rel %.3g; wheel RMS rel %.3g peak rel %.3g\n",
           v.body.rms_rel, v.body.peak_rel, v.wheel.rms_rel, v.wheel.peak_rel);
    printf("    quarter2 ratio 1.2 sweep: body RMS rel %.3g peak rel %.3g; wheel RMS rel %.3g peak rel %.3g\n",
           vs.body.rms_rel, vs.body.peak_rel, vs.wheel.rms_rel, vs.wheel.peak_rel);
    assert_true(v.body.rms_rel < LINEAR_BODY_RMS_BOUND);
    assert_true(v.wheel.rms_rel > v.body.rms_rel);
    assert_true(vs.wheel.rms_rel > vs.body.rms_rel);
}

static void table_curve_is_scaled_point_by_point(void **state)
{
    (void)state;
    match_case mc;
    const double v[] = {-1.3, -0.1, 0.0, 0.13, 1.1};
    const double f[] = {-1812.0, -171.3, 0.0, 301.7, 1433.9};
    check_ok(ds_damper_table(&mc.d, v, f, 5, &mc.err), &mc.err);
    match_damper(&mc, DS_MODEL_QUARTER2, 0.83, DS_MATCH_2DOF);
    const ds_damper d = mc.d;
    const ds_match_result r = mc.r;
    ds_check_abs(r.residual, 0.0, TOL_MATCH, "linearised body pole matched");
    ds_check_rel(r.gain, r.c_new / ds_damper_linearised(&d), TOL_CLOSED_FORM, "gain = c'/c at v = 0");
    for (size_t i = 0; i < 5; i++) {
        ds_check_rel(ds_damper_force(&r.damper, v[i]), r.gain * f[i], TOL_CLOSED_FORM, "force at point %zu", i);
    }
}

static void verification_passes_simulator_errors_through(void **state)
{
    (void)state;
    match_case mc;
    ds_match_verification v;
    ds_road road;
    ds_sim_options so;
    ds_error err;
    match_linear(&mc, DS_MODEL_QUARTER2, 1.1, DS_MATCH_2DOF);
    const ds_match_result r = mc.r;
    step_case(&road, &so, 0.0);
    so.duration = -1.0;
    memset(&v, 0x5a, sizeof v);
    ds_match_verification before = v;
    ds_error_clear(&err);
    assert_int_equal(ds_match_verify(&r, &road, &so, &v, &err), DS_EINVAL);
    assert_string_equal(err.param, "duration");
    assert_memory_equal(&v, &before, sizeof v);
}

static void half_roll_matches_the_bounce_pole_like_a_quarter_car(void **state)
{
    (void)state;
    match_case mc;
    const double ratio = 1.25;
    match_linear(&mc, DS_MODEL_HALF_ROLL, ratio, DS_MATCH_2DOF);
    const ds_vehicle ref = mc.ref, target = mc.target;
    const ds_match_result r = mc.r;
    ds_check_rel(target.i_x, ref.i_x * ratio, TOL_CLOSED_FORM, "inertia scaled with the mass");
    assert_string_equal(r.body_label, "bounce");
    ds_check_abs(r.residual, 0.0, TOL_MATCH, "bounce pole matched");
    /* A symmetric half car's bounce is a quarter car of half the body on one side: the closed-form pole
     * placement of that quarter car gives the same k per side and c per mount. */
    assert_true(ref.b_1 == ref.b_2 && ref.m_1 == ref.m_2);
    double tre = 0.0, tim = 0.0, k = 0.0, c = 0.0;
    body_pole_quartic(ref.m / 2.0, ref.m_1, ref.k, C_S, ref.k_t, ref.c_t, &tre, &tim);
    ds_check_rel(r.target_re, tre, TOL_EIGEN, "bounce pole = quarter-car body pole (re)");
    pole_placement(target.m / 2.0, ref.m_1, ref.k_t, ref.c_t, tre, tim, &k, &c);
    ds_check_rel(r.k_new, k, TOL_KC, "k per side vs quarter-car pole placement");
    ds_check_rel(r.c_new, c, TOL_KC, "c per mount vs quarter-car pole placement");
}

static void half_pitch_matches_its_bounce_pole(void **state)
{
    (void)state;
    match_case mc;
    match_linear(&mc, DS_MODEL_HALF_PITCH, 0.85, DS_MATCH_2DOF);
    const ds_vehicle ref = mc.ref;
    const ds_match_result r = mc.r;
    assert_string_equal(r.body_label, "bounce");
    ds_check_abs(r.residual, 0.0, TOL_MATCH, "bounce pole matched");
    ds_check_rel(r.vehicle.k_2 / r.vehicle.k_1, ref.k_2 / ref.k_1, TOL_CLOSED_FORM, "front/rear split kept");
}

/* A stiff half car moves as one on its tyres: its bounce pair is labelled bounce_on_tyres, and matching
 * must keep that pair, not the slower roll_on_tyres one. */
static void stiff_half_car_matches_its_bounce_on_tyres(void **state)
{
    (void)state;
    match_case mc;
    check_ok(ds_damper_linear(&mc.d, 8000.0, &mc.err), &mc.err);
    match_damper(&mc, DS_MODEL_HALF_ROLL, 1.25, DS_MATCH_1DOF);
    const ds_mode *bounce = ds_modes_find(&mc.r.reference_modes, "bounce_on_tyres");
    if (bounce == NULL) {
        bounce = ds_modes_find(&mc.r.reference_modes, "bounce");
    }
    assert_non_null(bounce);
    ds_check_rel(mc.r.target_re, bounce->re, 1e-15, "target pole is the bounce pair (re)");
    ds_check_rel(mc.r.target_im, bounce->im, 1e-15, "target pole is the bounce pair (im)");
}

/* Half cars name their wheel modes by shape (hop_in_phase on the symmetric half-pitch car): the reported
 * wheel shift follows the reference's slowest wheel mode into the new car. */
static void half_car_wheel_shift_follows_its_wheel_mode(void **state)
{
    (void)state;
    match_case mc;
    check_ok(ds_damper_linear(&mc.d, C_S, &mc.err), &mc.err);
    match_damper(&mc, DS_MODEL_HALF_PITCH, 1.25, DS_MATCH_2DOF);
    assert_non_null(mc.r.wheel_label);
    assert_true(ds_modes_is_wheel_label(mc.r.wheel_label));
    const ds_mode *w0 = ds_modes_find(&mc.r.reference_modes, mc.r.wheel_label);
    const ds_mode *w1 = ds_modes_find(&mc.r.new_modes, mc.r.wheel_label);
    assert_non_null(w0);
    assert_non_null(w1);
    ds_check_rel(mc.r.wheel_domega_n, w1->omega_n - w0->omega_n, 1e-15, "wheel shift of %s", mc.r.wheel_label);
    assert_true(isfinite(mc.r.wheel_dzeta));
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(one_dof_rule_reproduces_closed_form_exactly),
        cmocka_unit_test(stiff_half_car_matches_its_bounce_on_tyres),
        cmocka_unit_test(half_car_wheel_shift_follows_its_wheel_mode),
        cmocka_unit_test(one_dof_step_response_of_new_car_equals_reference),
        cmocka_unit_test(two_dof_body_pole_matches_target_to_1e10),
        cmocka_unit_test(two_dof_match_converges_with_stiff_tyres),
        cmocka_unit_test(two_dof_matching_moves_the_wheel_hop_mode),
        cmocka_unit_test(one_dof_rule_on_a_two_dof_car_misses_the_pole),
        cmocka_unit_test(unreachable_target_names_the_closest_pair),
        cmocka_unit_test(reach_ends_where_the_closed_form_spring_rate_turns_negative),
        cmocka_unit_test(mass_ratio_must_be_positive),
        cmocka_unit_test(bad_options_and_mismatched_cars_are_refused),
        cmocka_unit_test(knee_curve_is_scaled_by_the_low_speed_gain_with_knees_kept),
        cmocka_unit_test(knee_curve_match_keeps_the_body_step_close),
        cmocka_unit_test(two_dof_match_keeps_the_body_step_and_moves_the_wheel),
        cmocka_unit_test(table_curve_is_scaled_point_by_point),
        cmocka_unit_test(verification_passes_simulator_errors_through),
        cmocka_unit_test(half_roll_matches_the_bounce_pole_like_a_quarter_car),
        cmocka_unit_test(half_pitch_matches_its_bounce_pole),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
