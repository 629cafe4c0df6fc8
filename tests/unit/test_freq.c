/* test_freq.c: frequency response against independent truths: transfer-function polynomial ratios
 * (eq. 3.6 over its numerator, the 1-DoF (cs + k)/(ms^2 + cs + k)), tyre force eq. 2.16, Newton's law
 * on body and whole car, the decoupled half-roll car, the wheelbase delay; plus grids and errors.
 * SPDX-License-Identifier: MIT */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include <dampspec/damper.h>
#include <dampspec/freq.h>

#include "ds_check.h"

/* Direct solve vs a polynomial ratio, both with O(10) roundings on numbers whose size varies by
 * < 1e6 over 0.05-60 Hz: 1e-9 relative is the project bar (DESIGN 6). */
#define TOL_FRF 1e-9
/* Newton's law identities mix terms up to |w^2 m X| ~ k_t |X|; a few hundred roundings of that. */
#define TOL_BALANCE 1e-11
/* Responses that vanish by symmetry: rounding of order 1e-16 of the unit input, times the size of
 * the solve (a few), times the system's condition (< 1e4 here). */
#define TOL_ZERO 1e-11
/* Log grid: exp/log of O(1) arguments, a few ulp. */
#define TOL_GRID (8 * DBL_EPSILON)

static const double PI = 3.14159265358979323846;

typedef double complex cplx;

/* a[0] + a[1] s + ... + a[deg] s^deg by Horner's rule. */
static cplx poly_eval(const double a[], size_t deg, cplx s)
{
    cplx r = a[deg];
    for (size_t i = deg; i-- > 0;) {
        r = r * s + a[i];
    }
    return r;
}

static cplx point_q(const ds_frf_point *p, size_t i)
{
    return p->q_re[i] + I * p->q_im[i];
}

static cplx point_tyre(const ds_frf_point *p, size_t w)
{
    return p->tyre_re[w] + I * p->tyre_im[w];
}

static cplx point_travel(const ds_frf_point *p, size_t j)
{
    return p->travel_re[j] + I * p->travel_im[j];
}

/* Checks |actual - expected| / |expected| <= rtol and returns that relative error. */
static double check_complex(cplx actual, cplx expected, double rtol, const char *what, double f)
{
    double e = cabs(actual - expected) / cabs(expected);
    ds_check_abs(e, 0.0, rtol, "%s at %g Hz (|expected| %g)", what, f, cabs(expected));
    return e;
}

#define N_GRID 61

static void grid(double f[N_GRID])
{
    assert_int_equal(ds_frf_log_grid(0.05, 60.0, N_GRID, f, NULL), DS_OK);
}

static ds_model build(ds_model_kind kind, ds_vehicle *v_out)
{
    ds_vehicle v;
    ds_vehicle_default(&v, kind);
    if (v_out != NULL) {
        v = *v_out;
    }
    ds_model md;
    assert_int_equal(ds_model_build(&md, &v, NULL), DS_OK);
    return md;
}

/* The response of md at the N_GRID frequencies of grid() (written to f), which must succeed. */
static void frf_on_grid(const ds_model *md, const double c_mount[], int anti_phase, double f[N_GRID],
                        ds_frf_point out[N_GRID])
{
    grid(f);
    assert_int_equal(ds_frf_compute_linear(md, c_mount, anti_phase, f, N_GRID, out, NULL), DS_OK);
}

/* Fill n points with a byte pattern, and a copy, to see an output left untouched. */
static void poison(ds_frf_point out[], ds_frf_point before[], size_t n)
{
    memset(out, 0x2b, n * sizeof out[0]);
    memcpy(before, out, n * sizeof out[0]);
}

/* ds_frf_log_grid must refuse the range with DS_EINVAL naming param. */
static void log_grid_refuses(double fmin_hz, double fmax_hz, size_t n, double f[], const char *param)
{
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_frf_log_grid(fmin_hz, fmax_hz, n, f, &err), DS_EINVAL);
    assert_string_equal(err.param, param);
}

static void quarter2_transmissibility_is_the_polynomial_ratio(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    const double ct_list[] = {0.0, 352.27};
    const double cs_list[] = {517.3, 2113.62, 6381.1};
    double f[N_GRID];
    grid(f);
    double worst = 0.0;
    for (size_t t = 0; t < 2; t++) {
        v.c_t = ct_list[t];
        ds_model md = build(DS_MODEL_QUARTER2, &v);
        const double ms = v.m_s, mu = v.m_u, ks = v.k_s, kt = v.k_t, ct = v.c_t;
        for (size_t k = 0; k < 3; k++) {
            const double cs = cs_list[k];
            ds_frf_point out[N_GRID];
            assert_int_equal(ds_frf_compute_linear(&md, &cs, 0, f, N_GRID, out, NULL), DS_OK);
            /* Eq. 3.6 and the numerators of x_s / y and x_u / y. */
            const double den[5] = {ks * kt, cs * kt + ct * ks, (ms + mu) * ks + ms * kt + cs * ct,
                                   (ms + mu) * cs + ms * ct, ms * mu};
            const double spring[2] = {ks, cs}, tyre[2] = {kt, ct}, body[3] = {ks, cs, ms};
            for (size_t i = 0; i < N_GRID; i++) {
                cplx s = I * 2.0 * PI * f[i];
                cplx d = poly_eval(den, 4, s);
                cplx hs = poly_eval(spring, 1, s) * poly_eval(tyre, 1, s) / d;
                cplx hu = poly_eval(body, 2, s) * poly_eval(tyre, 1, s) / d;
                worst = fmax(worst, check_complex(point_q(&out[i], 0), hs, TOL_FRF, "x_s / y", f[i]));
                worst = fmax(worst, check_complex(point_q(&out[i], 1), hu, TOL_FRF, "x_u / y", f[i]));
                /* Eq. 2.16 with tyre damping: (k_t + c_t s)(1 - H_u). */
                worst = fmax(worst, check_complex(point_tyre(&out[i], 0), poly_eval(tyre, 1, s) * (1.0 - hu), TOL_FRF,
                                                  "tyre force", f[i]));
                worst = fmax(worst, check_complex(point_travel(&out[i], 0), hs - hu, TOL_FRF, "travel", f[i]));
                ds_check_rel(out[i].f_hz, f[i], 0.0, "f_hz echoed");
            }
        }
    }
    print_message("measured: quarter2 x_s, x_u, tyre, travel vs eq. 3.6 ratios, 0.05-60 Hz: max rel err %.2e\n", worst);
}

static void quarter1_is_c_s_plus_k_over_m_s2_plus_c_s_plus_k(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER1);
    v.m_s = 441.7;
    v.k_s = 21987.3;
    ds_model md = build(DS_MODEL_QUARTER1, &v);
    const double c = 2113.62;
    double f[N_GRID];
    ds_frf_point out[N_GRID];
    frf_on_grid(&md, &c, 0, f, out);
    const double num[2] = {v.k_s, c}, den[3] = {v.k_s, c, v.m_s};
    double worst = 0.0;
    for (size_t i = 0; i < N_GRID; i++) {
        cplx s = I * 2.0 * PI * f[i];
        cplx h = poly_eval(num, 1, s) / poly_eval(den, 2, s);
        worst = fmax(worst, check_complex(point_q(&out[i], 0), h, TOL_FRF, "x / y", f[i]));
        /* Travel x - y = -m s^2 / (m s^2 + c s + k). */
        worst = fmax(worst, check_complex(point_travel(&out[i], 0), -v.m_s * s * s / poly_eval(den, 2, s), TOL_FRF,
                                          "travel", f[i]));
        assert_true(isnan(out[i].tyre_re[0]) && isnan(out[i].tyre_im[0]));
    }
    print_message("measured: quarter1 x/y and travel vs (cs + k)/(ms^2 + cs + k): max rel err %.2e\n", worst);
}

/* Newton on the body, m_s xddot_s = -(k_s + i w c_s)(x_s - x_u): the acceleration -w^2 X from the
 * displacement output equals the suspension force computed from the travel output. */
static void body_acceleration_balances_the_suspension_force(void **state)
{
    (void)state;
    ds_model md = build(DS_MODEL_QUARTER2, NULL);
    const double cs = 2113.62;
    double f[N_GRID];
    ds_frf_point out[N_GRID];
    frf_on_grid(&md, &cs, 0, f, out);
    for (size_t i = 0; i < N_GRID; i++) {
        const double w = 2.0 * PI * f[i];
        cplx accel = -w * w * point_q(&out[i], 0);
        cplx force = -(md.vehicle.k_s + I * w * cs) * point_travel(&out[i], 0);
        cplx lhs = md.vehicle.m_s * accel;
        ds_check_abs(cabs(lhs - force), 0.0, TOL_BALANCE * (cabs(force) + md.vehicle.k_s * cabs(point_q(&out[i], 0))),
                     "m_s xddot_s = suspension force at %g Hz", f[i]);
    }
}

/* Newton on the whole car: the tyre forces are the only external forces, so their sum equals
 * -w^2 times the total momentum coordinate (m x for the body, m_w x_w for the wheels). */
static void tyre_forces_carry_the_whole_car(void **state)
{
    (void)state;
    double f[N_GRID];
    grid(f);
    for (int kind = DS_MODEL_QUARTER2; kind < DS_MODEL_COUNT; kind++) {
        ds_vehicle v;
        ds_vehicle_default(&v, (ds_model_kind)kind);
        v.c_t = 187.3;
        v.m_2 = 47.9;
        v.b_2 = 0.64;
        v.a_2 = 1.21;
        v.k_2 = 24123.0;
        v.k_r = 3100.0;
        ds_model md = build((ds_model_kind)kind, &v);
        const double c_mount[DS_MAX_MOUNTS] = {1873.2, 2411.9, 1873.2, 2411.9}; /* every mount, full car too */
        for (int anti = 0; anti < 2; anti++) {
            ds_frf_point out[N_GRID];
            assert_int_equal(ds_frf_compute_linear(&md, c_mount, anti, f, N_GRID, out, NULL), DS_OK);
            for (size_t i = 0; i < N_GRID; i++) {
                const double w = 2.0 * PI * f[i];
                cplx momentum = 0.0, tyres = 0.0;
                double scale = 0.0;
                for (size_t d = 0; d < md.dof; d++) {
                    if (!md.angular[d]) {
                        momentum += md.M[d][d] * point_q(&out[i], d);
                        scale += md.M[d][d] * cabs(point_q(&out[i], d));
                    }
                }
                for (size_t wh = 0; wh < md.n_wheels; wh++) {
                    tyres += point_tyre(&out[i], wh);
                }
                ds_check_abs(cabs(-w * w * momentum - tyres), 0.0, TOL_BALANCE * (w * w * scale + md.vehicle.k_t * 2.0),
                             "%s anti=%d: sum of tyre forces = total mass x acceleration at %g Hz",
                             ds_model_kind_name(md.kind), anti, f[i]);
            }
        }
    }
}

/* A symmetric half-roll car driven in phase is two quarter cars of m/2 each; in anti-phase it rolls
 * without bouncing, with phi / y from the 2-DoF roll-tramp system (phi, x_1 = -x_2 = u):
 *   [I s^2 + 2cb^2 s + 2kb^2 + k_R, -2b(cs + k); -b(cs + k), m_1 s^2 + (c + c_t)s + k + k_t] [phi; u]
 *   = [0; k_t + c_t s]. */
static void symmetric_half_roll_is_two_quarter_cars_or_pure_roll(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    v.m = 903.17;
    v.i_x = 811.3;
    v.m_1 = v.m_2 = 43.9;
    v.k = 23117.5;
    v.c_t = 213.4;
    v.b_1 = v.b_2 = 0.731;
    v.k_r = 5231.7;
    ds_model md = build(DS_MODEL_HALF_ROLL, &v);
    const double c = 1873.4, b = v.b_1;
    const double c_mount[DS_MAX_MOUNTS] = {c, c, c, c};
    double f[N_GRID];
    ds_frf_point in[N_GRID], anti[N_GRID];
    frf_on_grid(&md, c_mount, 0, f, in);
    frf_on_grid(&md, c_mount, 1, f, anti);
    const double ms = 0.5 * v.m, mu = v.m_1, ks = v.k, kt = v.k_t, ct = v.c_t;
    const double den[5] = {ks * kt, c * kt + ct * ks, (ms + mu) * ks + ms * kt + c * ct, (ms + mu) * c + ms * ct,
                           ms * mu};
    const double spring[2] = {ks, c}, tyre[2] = {kt, ct};
    double worst = 0.0;
    for (size_t i = 0; i < N_GRID; i++) {
        cplx s = I * 2.0 * PI * f[i];
        cplx hs = poly_eval(spring, 1, s) * poly_eval(tyre, 1, s) / poly_eval(den, 4, s);
        worst =
            fmax(worst, check_complex(point_q(&in[i], 0), hs, TOL_FRF, "in-phase bounce = quarter car of m/2", f[i]));
        ds_check_abs(cabs(point_q(&in[i], 1)), 0.0, TOL_ZERO, "in-phase: no roll at %g Hz", f[i]);
        ds_check_abs(cabs(point_q(&anti[i], 0)), 0.0, TOL_ZERO, "anti-phase: no bounce at %g Hz", f[i]);

        cplx a11 = v.i_x * s * s + 2 * c * b * b * s + 2 * v.k * b * b + v.k_r;
        cplx a12 = -2.0 * b * (c * s + v.k), a21 = -b * (c * s + v.k);
        cplx a22 = mu * s * s + (c + ct) * s + v.k + kt;
        cplx rhs = kt + ct * s;
        cplx phi = -a12 * rhs / (a11 * a22 - a12 * a21);
        worst = fmax(worst, check_complex(point_q(&anti[i], 1), phi, TOL_FRF, "anti-phase roll / y", f[i]));
        check_complex(point_q(&anti[i], 3), -point_q(&anti[i], 2), TOL_FRF, "anti-phase wheels opposite", f[i]);
    }
    print_message("measured: symmetric half-roll bounce and roll vs 2-DoF closed forms: max rel err %.2e\n", worst);
}

/* Symmetric half-pitch car: the rear axle sees the front's input tau = (a_1 + a_2)/speed later.
 * By symmetry the rear-only response mirrors the front-only one (same bounce, opposite pitch), so
 * bounce = x_f (1 + e^{-i w tau}) and pitch = theta_f (1 - e^{-i w tau}): the bounce vanishes at
 * f = 1/(2 tau) and the pitch at f = 1/tau (wheelbase filtering). */
static void wheelbase_delay_filters_bounce_and_pitch(void **state)
{
    (void)state;
    ds_model md = build(DS_MODEL_HALF_PITCH, NULL);
    const double tau = md.delay[1];
    ds_check_rel(tau, 1.4 / 20.0, 4 * DBL_EPSILON, "tau = (a_1 + a_2) / speed");
    const double c_mount[DS_MAX_MOUNTS] = {2113.62, 2113.62, 2113.62, 2113.62};
    const double f[2] = {1.0 / (2.0 * tau), 1.0 / tau};
    ds_frf_point out[2];
    assert_int_equal(ds_frf_compute_linear(&md, c_mount, 0, f, 2, out, NULL), DS_OK);
    print_message("measured: half-pitch |bounce| at 1/(2 tau) %.2e, |pitch| at 1/tau %.2e (per unit road)\n",
                  cabs(point_q(&out[0], 0)), cabs(point_q(&out[1], 1)));
    ds_check_abs(cabs(point_q(&out[0], 0)), 0.0, TOL_ZERO, "no bounce at f = 1/(2 tau)");
    assert_true(cabs(point_q(&out[0], 1)) > 1e-3);
    ds_check_abs(cabs(point_q(&out[1], 1)), 0.0, TOL_ZERO, "no pitch at f = 1/tau");
    assert_true(cabs(point_q(&out[1], 0)) > 1e-3);
}

/* Linearity plus the delay: the full response equals the front-only response plus e^{-i w tau}
 * times the rear-only response (each computed with the other wheel's input columns removed and no
 * delay), and the rear tyre force uses the rear wheel's own delayed input. */
static void delay_is_a_rear_only_phase_shift(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_PITCH);
    v.a_1 = 1.13;
    v.a_2 = 1.51;
    v.m_2 = 47.3;
    v.c_t = 173.9;
    v.speed = 17.3;
    ds_model md = build(DS_MODEL_HALF_PITCH, &v);
    ds_model front = md, rear = md;
    for (size_t d = 0; d < md.dof; d++) {
        front.Kt[d][1] = front.Ct[d][1] = 0.0;
        rear.Kt[d][0] = rear.Ct[d][0] = 0.0;
    }
    rear.delay[1] = 0.0;
    const double tau = md.delay[1];
    const double c_mount[DS_MAX_MOUNTS] = {1911.3, 2389.7, 1911.3, 2389.7};
    double f[N_GRID];
    ds_frf_point full[N_GRID], pf[N_GRID], pr[N_GRID];
    frf_on_grid(&md, c_mount, 0, f, full);
    frf_on_grid(&front, c_mount, 0, f, pf);
    frf_on_grid(&rear, c_mount, 0, f, pr);
    for (size_t i = 0; i < N_GRID; i++) {
        const double w = 2.0 * PI * f[i];
        cplx shift = cexp(-I * w * tau);
        for (size_t d = 0; d < md.dof; d++) {
            cplx expect = point_q(&pf[i], d) + shift * point_q(&pr[i], d);
            ds_check_abs(cabs(point_q(&full[i], d) - expect), 0.0,
                         TOL_FRF * (cabs(point_q(&pf[i], d)) + cabs(point_q(&pr[i], d))), "coordinate %zu at %g Hz", d,
                         f[i]);
        }
        cplx tyre_rear = (v.k_t + I * w * v.c_t) * (shift - point_q(&full[i], 3));
        check_complex(point_tyre(&full[i], 1), tyre_rear, TOL_FRF, "rear tyre with its own delayed input", f[i]);
        cplx tyre_front = (v.k_t + I * w * v.c_t) * (1.0 - point_q(&full[i], 2));
        check_complex(point_tyre(&full[i], 0), tyre_front, TOL_FRF, "front tyre", f[i]);
    }
}

static void the_car_follows_the_road_at_low_frequency(void **state)
{
    (void)state;
    const double f = 1e-4; /* quasi-static: every point rises with the road, no travel */
    for (int kind = 0; kind < DS_MODEL_COUNT; kind++) {
        ds_model md = build((ds_model_kind)kind, NULL);
        const double c_mount[DS_MAX_MOUNTS] = {2113.62, 2113.62, 2113.62, 2113.62};
        ds_frf_point out;
        assert_int_equal(ds_frf_compute_linear(&md, c_mount, 0, &f, 1, &out, NULL), DS_OK);
        ds_check_abs(out.q_re[0], 1.0, 1e-5, "%s bounce -> 1", ds_model_kind_name(md.kind));
        for (size_t j = 0; j < md.n_mounts; j++) {
            ds_check_abs(cabs(point_travel(&out, j)), 0.0, 1e-5, "%s travel -> 0", ds_model_kind_name(md.kind));
        }
    }
}

static void dampers_enter_through_their_linearisation(void **state)
{
    (void)state;
    ds_model md = build(DS_MODEL_QUARTER2, NULL);
    ds_damper d;
    assert_int_equal(ds_damper_asymmetric(&d, 2871.3, 1433.9, NULL), DS_OK);
    const double c_mean = 0.5 * (2871.3 + 1433.9);
    double f[N_GRID];
    grid(f);
    ds_frf_point a[N_GRID], b[N_GRID];
    int lin = -1;
    assert_int_equal(ds_frf_compute(&md, &d, 1, 0, f, N_GRID, a, &lin, NULL), DS_OK);
    assert_int_equal(lin, 1);
    assert_int_equal(ds_frf_compute_linear(&md, &c_mean, 0, f, N_GRID, b, NULL), DS_OK);
    for (size_t i = 0; i < N_GRID; i++) {
        ds_check_rel(a[i].q_re[0], b[i].q_re[0], 0.0, "same response");
    }
    ds_damper l;
    assert_int_equal(ds_damper_linear(&l, 2113.62, NULL), DS_OK);
    assert_int_equal(ds_frf_compute(&md, &l, 1, 0, f, N_GRID, a, &lin, NULL), DS_OK);
    assert_int_equal(lin, 0);
    assert_int_equal(ds_frf_compute(&md, &l, 1, 0, f, N_GRID, a, NULL, NULL), DS_OK);
}

static void bad_frequencies_are_rejected_and_out_untouched(void **state)
{
    (void)state;
    ds_model md = build(DS_MODEL_QUARTER2, NULL);
    const double c = 2113.62;
    const double bad[] = {0.0, -3.0, NAN, INFINITY};
    for (size_t k = 0; k < 4; k++) {
        const double f[3] = {1.0, bad[k], 2.0};
        ds_frf_point out[3], before[3];
        poison(out, before, 3);
        ds_error err;
        ds_error_clear(&err);
        assert_int_equal(ds_frf_compute_linear(&md, &c, 0, f, 3, out, &err), DS_EINVAL);
        assert_string_equal(err.param, "f_hz");
        assert_non_null(strstr(err.msg, "f_hz[1]"));
        assert_non_null(strstr(err.msg, "> 0"));
        assert_memory_equal(out, before, sizeof out);
    }
    ds_error err;
    ds_error_clear(&err);
    const double neg = -1.0, f1 = 1.0;
    ds_frf_point one;
    assert_int_equal(ds_frf_compute_linear(&md, &neg, 0, &f1, 1, &one, &err), DS_EINVAL);
    assert_string_equal(err.param, "c_mount");
    assert_int_equal(ds_frf_compute_linear(&md, &c, 0, NULL, 1, &one, NULL), DS_EINVAL);
    ds_model massless = md;
    massless.M[0][0] = NAN;
    ds_error_clear(&err);
    assert_int_equal(ds_frf_compute_linear(&massless, &c, 0, &f1, 1, &one, &err), DS_EINVAL);
    assert_string_equal(err.param, "model");
    assert_int_equal(ds_frf_compute_linear(&md, &c, 0, &f1, 0, NULL, NULL), DS_OK);
}

static void undamped_resonance_is_a_numerical_failure(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER1);
    ds_model md = build(DS_MODEL_QUARTER1, &v);
    const double c = 0.0;
    const double f[2] = {0.5, sqrt(v.k_s / v.m_s) / (2.0 * PI)};
    ds_frf_point out[2], before[2];
    poison(out, before, 2);
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_frf_compute_linear(&md, &c, 0, f, 2, out, &err), DS_ENUMERIC);
    assert_string_equal(err.param, "f_hz");
    assert_non_null(strstr(err.msg, "f_hz[1]"));
    assert_memory_equal(out, before, sizeof out);
}

static void wrong_damper_count_is_a_length_error(void **state)
{
    (void)state;
    ds_model md = build(DS_MODEL_HALF_PITCH, NULL);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 2113.62, NULL), DS_OK);
    const double f = 1.0;
    ds_frf_point out;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_frf_compute(&md, &d, 1, 0, &f, 1, &out, NULL, &err), DS_EBADLEN);
    assert_string_equal(err.param, "dampers");
    assert_non_null(strstr(err.msg, "half-pitch"));
}

static void log_grid_spans_the_ends_with_a_constant_ratio(void **state)
{
    (void)state;
    double f[7];
    assert_int_equal(ds_frf_log_grid(0.37, 23.9, 7, f, NULL), DS_OK);
    ds_check_rel(f[0], 0.37, 0.0, "first is fmin exactly");
    ds_check_rel(f[6], 23.9, 0.0, "last is fmax exactly");
    const double ratio = pow(23.9 / 0.37, 1.0 / 6.0);
    for (size_t i = 1; i < 7; i++) {
        ds_check_rel(f[i] / f[i - 1], ratio, TOL_GRID, "ratio %zu", i);
    }
    double g[2];
    assert_int_equal(ds_frf_log_grid(1.0, 2.0, 2, g, NULL), DS_OK);
    ds_check_rel(g[1], 2.0, 0.0, "two points");
}

static void log_grid_rejects_bad_ranges_naming_them(void **state)
{
    (void)state;
    double f[4] = {0};
    log_grid_refuses(0.0, 10.0, 4, f, "fmin_hz");
    log_grid_refuses(5.0, 5.0, 4, f, "fmax_hz");
    log_grid_refuses(1.0, INFINITY, 4, f, "fmax_hz");
    log_grid_refuses(1.0, 10.0, 1, f, "n");
    assert_int_equal(ds_frf_log_grid(1.0, 10.0, 4, NULL, NULL), DS_EINVAL);
    ds_check_rel(f[0], 0.0, 0.0, "untouched");
}

static void magnitude_and_phase_follow_atan2_in_degrees(void **state)
{
    (void)state;
    ds_check_rel(ds_frf_mag(3.0, -4.0), 5.0, DBL_EPSILON, "|3 - 4i|");
    ds_check_rel(ds_frf_phase_deg(0.0, 1.0), 90.0, DBL_EPSILON, "i");
    ds_check_rel(ds_frf_phase_deg(-1.0, 0.0), 180.0, DBL_EPSILON, "-1");
    ds_check_rel(ds_frf_phase_deg(1.0, -1.0), -45.0, DBL_EPSILON, "1 - i");
    ds_check_rel(ds_frf_phase_deg(-1.0, -1.0), -135.0, DBL_EPSILON, "-1 - i");
    ds_check_rel(ds_frf_phase_deg(2.0, 0.0), 0.0, 0.0, "2");
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(quarter2_transmissibility_is_the_polynomial_ratio),
        cmocka_unit_test(quarter1_is_c_s_plus_k_over_m_s2_plus_c_s_plus_k),
        cmocka_unit_test(body_acceleration_balances_the_suspension_force),
        cmocka_unit_test(tyre_forces_carry_the_whole_car),
        cmocka_unit_test(symmetric_half_roll_is_two_quarter_cars_or_pure_roll),
        cmocka_unit_test(wheelbase_delay_filters_bounce_and_pitch),
        cmocka_unit_test(delay_is_a_rear_only_phase_shift),
        cmocka_unit_test(the_car_follows_the_road_at_low_frequency),
        cmocka_unit_test(dampers_enter_through_their_linearisation),
        cmocka_unit_test(bad_frequencies_are_rejected_and_out_untouched),
        cmocka_unit_test(undamped_resonance_is_a_numerical_failure),
        cmocka_unit_test(wrong_damper_count_is_a_length_error),
        cmocka_unit_test(log_grid_spans_the_ends_with_a_constant_ratio),
        cmocka_unit_test(log_grid_rejects_bad_ranges_naming_them),
        cmocka_unit_test(magnitude_and_phase_follow_atan2_in_degrees),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
