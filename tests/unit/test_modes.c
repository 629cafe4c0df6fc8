/* test_modes.c: poles of the linear models against independent closed forms: the roots of the
 * thesis's characteristic polynomial (eq. 3.6) by gsl_poly_complex_solve, the 1-DoF formulas, and the
 * bounce/roll (bounce/pitch) decoupling of a symmetric half car; plus labels (the half cars' wheel modes
 * by their shape), energy shares and every error path.
 * SPDX-License-Identifier: MIT */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_poly.h>

#include <dampspec/damper.h>
#include <dampspec/modes.h>

#include "ds_check.h"

/* Eigenvalues of an 8 x 8 real matrix against companion-matrix polynomial roots: both backward
 * stable, poles well separated here, so agreement to 1e-9 relative is the bar (DESIGN 6). */
#define TOL_POLE 1e-9
/* 1-DoF: the eigenvalues of a 2 x 2 matrix come from one quadratic; |p| and -re/|p| then take a
 * few more roundings. */
#define TOL_ULP (8 * DBL_EPSILON)
/* Energy shares are normalised by their sum: they sum to 1 up to the rounding of 4 additions. */
#define TOL_SHARE_SUM (8 * DBL_EPSILON)
/* Decoupled coordinates of a symmetric half car hold no energy up to the eigenvector's rounding. */
#define TOL_DECOUPLED 1e-20
/* A pole accurate to ~1e-13 relative leaves a last pivot of that order times the matrix's spread of
 * scales (k_t vs m p^2, ~1e2): 1e-9 is the bar; 1 % off a pole gives > 1e-4. */
#define TOL_SINGULAR 1e-9
/* The locked pair approaches sqrt(k_t / (m_s + m_u)) like 1/c_s: at c_s = 1e6 N s/m the offset is
 * 1.5e-4 relative for Table 3.2, so 2e-4 is a bound it must meet. */
#define TOL_LOCKED_1E6 2e-4
/* The first-order perturbation of that pole leaves an O(1/c_s^2) remainder, 9.7e-6 relative at
 * c_s = 1e6 (it is 1e-3 at 1e5): 2e-5 bounds it without hiding a first-order error (1.5e-4). */
#define TOL_LOCKED_FIRST_ORDER 2e-5

/* The half cars' locked pairs approach the rigid car on its tyres like 1/c as well; measured omega_n
 * offsets at c = 1e6 N s/m per damper are 9.0e-5 (bounce) and 1.0e-4 (roll) for
 * symmetric_roll_model(), so 2e-4 is a bound they must meet (a pole 1 % off is far outside it). */
#define TOL_HALF_LOCKED_1E6 2e-4
/* At c = 1e7 N s/m (front; rear 1.3e7) the asymmetric half-pitch car's locked pairs have omega_n within
 * 6.6e-6 of the rigid car's quartic roots (the O(1/c) offset): 2e-5 bounds it. */
#define TOL_HALF_LOCKED_1E7 2e-5
/* Their poles sit 4.2e-4 from the roots: the real part carries the dampers' O(1/c) extra damping,
 * large next to the tyres' own (Re ~ -0.16 rad/s); 1e-3 bounds it, the other pair is 9 % away. */
#define TOL_HALF_LOCKED_POLE_1E7 1e-3

/* A symmetric car's two wheels hold equal energy in every mode; the eigenvector of a near-degenerate
 * wheel pair is accurate to ~1e-11 relative here, so 1e-9 is the bar (a 0.1 % asymmetry is far above). */
#define TOL_EQUAL_SHARES 1e-9
/* Uncoupled wheel on its spring and tyre, sqrt((k + k_t) / m_wheel): the body and the damping move a
 * wheel mode's frequency by a few per cent for these cars; 10 % brackets it, another wheel's (the
 * masses differ by >= 20 %) is outside. */
#define TOL_WHEEL_ALONE 0.1
/* The model's threshold for a one-wheel mode (modes.h): more than this share of the wheels' energy. */
#define WHEEL_DOMINANT 0.8
/* modes.h: wheels that both take part are in (anti-)phase within 45 degrees, |cos| >= 1/sqrt(2). */
#define PHASE_CLEAR 0.70710678118654752440

typedef struct poly4 {
    double a[5]; /* a[0] + a[1] s + ... + a[4] s^4 */
} poly4;

/* Product of two quadratics p0 + p1 s + p2 s^2 and q0 + q1 s + q2 s^2. */
static poly4 quad_product(double p0, double p1, double p2, double q0, double q1, double q2)
{
    poly4 r = {{p0 * q0, p0 * q1 + p1 * q0, p0 * q2 + p1 * q1 + p2 * q0, p1 * q2 + p2 * q1, p2 * q2}};
    return r;
}

/* The four roots of a quartic (gsl_poly_complex_solve: eigenvalues of the companion matrix). */
static void quartic_roots(const poly4 *p, double complex z[4])
{
    double packed[8];
    gsl_poly_complex_workspace *w = gsl_poly_complex_workspace_alloc(5);
    assert_non_null(w);
    assert_int_equal(gsl_poly_complex_solve(p->a, 5, w, packed), 0);
    gsl_poly_complex_workspace_free(w);
    for (size_t i = 0; i < 4; i++) {
        z[i] = packed[2 * i] + I * packed[2 * i + 1];
    }
}

/* Every mode's pole must be one of the roots (im >= 0 half), and the modes must use them all.
 * Returns the largest relative distance. */
static double check_modes_are_roots(const ds_modes *ms, const double complex roots[], size_t n_roots, double tol,
                                    const char *what)
{
    size_t used = 0;
    double worst = 0.0;
    for (size_t i = 0; i < ms->n; i++) {
        double complex p = ms->mode[i].re + I * ms->mode[i].im;
        size_t best = 0;
        for (size_t r = 1; r < n_roots; r++) {
            if (cabs(roots[r] - p) < cabs(roots[best] - p)) {
                best = r;
            }
        }
        double e = cabs(roots[best] - p) / cabs(roots[best]);
        ds_check_abs(e, 0.0, tol, "%s: mode %zu (%s) pole vs root", what, i, ms->mode[i].label);
        worst = fmax(worst, e);
        used += ms->mode[i].oscillatory ? 2 : 1;
    }
    assert_int_equal(used, n_roots);
    return worst;
}

/* The model of v, which must build. */
static ds_model built(const ds_vehicle *v)
{
    ds_model md;
    assert_int_equal(ds_model_build(&md, v, NULL), DS_OK);
    return md;
}

static ds_model quarter2_model(double c_t)
{
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    v.c_t = c_t;
    return built(&v);
}

/* The modes of md with damping slopes c_mount[] (one per mount), which must be computed. */
static ds_modes modes_of(const ds_model *md, const double c_mount[])
{
    ds_modes res;
    assert_int_equal(ds_modes_compute_linear(md, c_mount, &res, NULL), DS_OK);
    return res;
}

/* Count of oscillatory modes. */
static size_t oscillatory_count(const ds_modes *res)
{
    size_t n = 0;
    for (size_t i = 0; i < res->n; i++) {
        n += (size_t)res->mode[i].oscillatory;
    }
    return n;
}

/* Fill res with a byte pattern and copy it to before, to see an output left untouched. */
static void poison(ds_modes *res, ds_modes *before)
{
    memset(res, 0x3c, sizeof *res);
    *before = *res;
}

/* ds_modes_compute_linear must fail on md with code; the error is returned for further checks. */
static ds_error linear_refused(const ds_model *md, const double c_mount[], ds_status code)
{
    ds_modes res;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_modes_compute_linear(md, c_mount, &res, &err), code);
    return err;
}

static void quarter2_poles_are_roots_of_eq_3_6(void **state)
{
    (void)state;
    const double c_s_list[] = {317.3, 2113.62, 4123.9, 5290.0, 7311.4, 25000.0};
    const double c_t_list[] = {0.0, 352.27};
    double worst = 0.0;
    for (size_t t = 0; t < 2; t++) {
        ds_model md = quarter2_model(c_t_list[t]);
        const double ms = md.vehicle.m_s, mu = md.vehicle.m_u, ks = md.vehicle.k_s, kt = md.vehicle.k_t;
        const double ct = c_t_list[t];
        for (size_t k = 0; k < sizeof c_s_list / sizeof c_s_list[0]; k++) {
            const double cs = c_s_list[k];
            /* Eq. 3.6, coefficients from s^0 up. */
            poly4 p = {
                {ks * kt, cs * kt + ct * ks, (ms + mu) * ks + ms * kt + cs * ct, (ms + mu) * cs + ms * ct, ms * mu}};
            double complex roots[4];
            quartic_roots(&p, roots);
            const ds_modes res = modes_of(&md, &cs);
            worst = fmax(worst, check_modes_are_roots(&res, roots, 4, TOL_POLE, "quarter2"));
        }
    }
    print_message("measured: quarter2 poles vs eq. 3.6 roots (12 cars): max rel err %.2e\n", worst);
}

static void quarter1_matches_the_closed_form(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER1);
    v.m_s = 437.91;
    v.k_s = 23117.3;
    ds_model md = built(&v);
    const double c_list[] = {0.0, 411.7, 2113.62, 5871.3};
    double worst_w = 0.0, worst_z = 0.0;
    for (size_t k = 0; k < 4; k++) {
        const ds_modes res = modes_of(&md, &c_list[k]);
        assert_int_equal(res.n, 1);
        const ds_mode *m = &res.mode[0];
        assert_string_equal(m->label, "body");
        assert_int_equal(m->oscillatory, 1);
        ds_check_rel(m->omega_n, sqrt(v.k_s / v.m_s), TOL_ULP, "omega_n = sqrt(k/m), c = %g", c_list[k]);
        ds_check_rel(m->f_n, sqrt(v.k_s / v.m_s) / (2.0 * 3.14159265358979323846), TOL_ULP, "f_n");
        double zeta = c_list[k] / (2.0 * sqrt(v.k_s * v.m_s));
        ds_check_weighted(m->zeta, zeta, TOL_ULP, TOL_ULP, "zeta = c / (2 sqrt(k m)), c = %g", c_list[k]);
        ds_check_rel(m->energy[0], 1.0, TOL_SHARE_SUM, "all energy in the body");
        worst_w = fmax(worst_w, fabs(m->omega_n / sqrt(v.k_s / v.m_s) - 1.0) / DBL_EPSILON);
        if (zeta > 0.0) {
            worst_z = fmax(worst_z, fabs(m->zeta / zeta - 1.0) / DBL_EPSILON);
        }
    }
    print_message("measured: quarter1 omega_n within %.1f ulp, zeta within %.1f ulp of the closed form\n", worst_w,
                  worst_z);
}

static void quarter1_overdamped_gives_two_real_poles_obeying_vieta(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER1);
    ds_model md = built(&v);
    const double c = 3.7 * sqrt(v.k_s * v.m_s); /* zeta = 1.85 */
    const ds_modes res = modes_of(&md, &c);
    assert_int_equal(res.n, 2);
    for (size_t i = 0; i < 2; i++) {
        assert_int_equal(res.mode[i].oscillatory, 0);
        assert_string_equal(res.mode[i].label, "body_real");
        ds_check_rel(res.mode[i].zeta, 1.0, 0.0, "real pole zeta");
        ds_check_rel(res.mode[i].im, 0.0, 0.0, "real pole im");
    }
    /* m s^2 + c s + k: product of roots k/m, sum -c/m. */
    ds_check_rel(res.mode[0].re * res.mode[1].re, v.k_s / v.m_s, TOL_ULP * 4, "product of poles");
    ds_check_rel(res.mode[0].re + res.mode[1].re, -c / v.m_s, TOL_ULP * 4, "sum of poles");
    assert_true(res.mode[0].omega_n <= res.mode[1].omega_n);
}

static ds_model symmetric_roll_model(void)
{
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    v.m = 903.17;
    v.i_x = 811.3;
    v.m_1 = v.m_2 = 43.9;
    v.k = 23117.5;
    v.k_t = 187345.0;
    v.c_t = 213.4;
    v.b_1 = v.b_2 = 0.731;
    v.k_r = 5231.7;
    ds_model md = built(&v);
    return md;
}

/* A symmetric half car splits into a bounce-hop pair (x, x_1 = x_2 = w, phi = 0) and a roll-tramp
 * pair (phi, x_1 = -x_2 = u, x = 0). From eqs. 2.4-2.7 with tyre damping:
 *   bounce: (m s^2 + 2cs + 2k)(m_1 s^2 + (c + c_t)s + k + k_t) - 2 (cs + k)^2 = 0,
 *   roll:   (I_x s^2 + 2cb^2 s + 2kb^2 + k_R)(m_1 s^2 + (c + c_t)s + k + k_t) - 2b^2 (cs + k)^2 = 0. */
static void symmetric_half_roll_decouples_into_bounce_and_roll(void **state)
{
    (void)state;
    ds_model md = symmetric_roll_model();
    const ds_vehicle *v = &md.vehicle;
    const double c = 1873.4, b = v->b_1, m1 = v->m_1, k = v->k, kt = v->k_t, ct = v->c_t;
    const double c_mount[DS_MAX_MOUNTS] = {c, c, c, c};
    const ds_modes res = modes_of(&md, c_mount);
    assert_int_equal(res.n, 4);

    poly4 pb = quad_product(2 * k, 2 * c, v->m, k + kt, c + ct, m1);
    poly4 pr = quad_product(2 * k * b * b + v->k_r, 2 * c * b * b, v->i_x, k + kt, c + ct, m1);
    /* Subtract 2 (cs + k)^2 and 2 b^2 (cs + k)^2. */
    const double sq[3] = {k * k, 2 * c * k, c * c};
    for (size_t i = 0; i < 3; i++) {
        pb.a[i] -= 2.0 * sq[i];
        pr.a[i] -= 2.0 * b * b * sq[i];
    }
    double complex rb[4], rr[4];
    quartic_roots(&pb, rb);
    quartic_roots(&pr, rr);
    const char *bounce_side[] = {"bounce", "hop"}, *roll_side[] = {"roll", "tramp"};
    for (size_t s = 0; s < 2; s++) {
        for (size_t side = 0; side < 2; side++) {
            const ds_mode *m = ds_modes_find(&res, side == 0 ? bounce_side[s] : roll_side[s]);
            assert_non_null(m);
            const double complex *roots = side == 0 ? rb : rr;
            double complex p = m->re + I * m->im;
            double err = INFINITY;
            for (size_t r = 0; r < 4; r++) {
                err = fmin(err, cabs(roots[r] - p) / cabs(roots[r]));
            }
            ds_check_abs(err, 0.0, TOL_POLE, "%s pole vs its 2-DoF polynomial", m->label);
            print_message("measured: symmetric half-roll %s pole vs 2-DoF polynomial: rel err %.2e\n", m->label, err);
            if (side == 0) {
                ds_check_abs(m->energy[1], 0.0, TOL_DECOUPLED, "%s has no roll", m->label);
                ds_check_rel(m->energy[2], m->energy[3], 1e-9, "%s wheels share equally", m->label);
            } else {
                ds_check_abs(m->energy[0], 0.0, TOL_DECOUPLED, "%s has no bounce", m->label);
            }
        }
    }
    /* The roll frequency sits well below the bounce frequency for this car (I_x < m b^2 (1 + ...)). */
    assert_true(ds_modes_find(&res, "roll")->f_n < ds_modes_find(&res, "bounce")->f_n);
}

/* Smallest pivot of complete-pivoting elimination on Z (n x n), relative to the largest entry: ~0
 * exactly when Z is singular. Complete pivoting makes the last pivot a reliable singularity gauge. */
static double relative_last_pivot(double complex Z[DS_MAX_DOF][DS_MAX_DOF], size_t n)
{
    double big = 0.0;
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++) {
            big = fmax(big, cabs(Z[i][j]));
        }
    }
    double last = 0.0;
    for (size_t k = 0; k < n; k++) {
        size_t pi = k, pj = k;
        for (size_t i = k; i < n; i++) {
            for (size_t j = k; j < n; j++) {
                if (cabs(Z[i][j]) > cabs(Z[pi][pj])) {
                    pi = i;
                    pj = j;
                }
            }
        }
        for (size_t j = 0; j < n; j++) {
            double complex t = Z[k][j];
            Z[k][j] = Z[pi][j];
            Z[pi][j] = t;
        }
        for (size_t i = 0; i < n; i++) {
            double complex t = Z[i][k];
            Z[i][k] = Z[i][pj];
            Z[i][pj] = t;
        }
        last = cabs(Z[k][k]);
        for (size_t i = k + 1; i < n && last > 0.0; i++) {
            double complex l = Z[i][k] / Z[k][k];
            for (size_t j = k; j < n; j++) {
                Z[i][j] -= l * Z[k][j];
            }
        }
    }
    return last / big;
}

/* Asymmetric half cars have no closed form: check each pole p against the second-order equations
 * directly, without the eigen-solver: the dynamic stiffness M p^2 + C_lin p + K is singular there,
 * and is not 1 % away from it. */
static void asymmetric_half_car_poles_make_the_dynamic_stiffness_singular(void **state)
{
    (void)state;
    for (int kind = DS_MODEL_HALF_ROLL; kind <= DS_MODEL_HALF_PITCH; kind++) {
        ds_vehicle v;
        ds_vehicle_default(&v, (ds_model_kind)kind);
        v.m_1 = 37.3;
        v.m_2 = 46.1;
        v.b_2 = 0.617;
        v.a_2 = 1.377;
        v.k_2 = 26011.0;
        v.k_r = 4411.0;
        v.c_t = 157.3;
        v.i_y = 1237.0;
        ds_model md = built(&v);
        const double c_mount[DS_MAX_MOUNTS] = {1733.1, 2519.4, 1733.1, 2519.4};
        double C_lin[DS_MAX_DOF][DS_MAX_DOF], Ct_lin[DS_MAX_DOF][DS_MAX_WHEELS];
        ds_model_linear_damping(&md, c_mount, C_lin, Ct_lin);
        const ds_modes res = modes_of(&md, c_mount);
        assert_int_equal(res.n, 4);
        double worst = 0.0;
        for (size_t m = 0; m < res.n; m++) {
            for (int off = 0; off < 2; off++) {
                double complex p = (res.mode[m].re + I * res.mode[m].im) * (off ? 1.01 : 1.0);
                double complex Z[DS_MAX_DOF][DS_MAX_DOF];
                for (size_t i = 0; i < 4; i++) {
                    for (size_t j = 0; j < 4; j++) {
                        Z[i][j] = md.M[i][j] * p * p + C_lin[i][j] * p + md.K[i][j];
                    }
                }
                double r = relative_last_pivot(Z, 4);
                if (off) {
                    assert_true(r > 1e-4);
                } else {
                    ds_check_abs(r, 0.0, TOL_SINGULAR, "%s %s: M p^2 + C p + K singular", ds_model_kind_name(md.kind),
                                 res.mode[m].label);
                    worst = fmax(worst, r);
                }
            }
        }
        print_message("measured: %s asymmetric poles: smallest pivot of M p^2 + C p + K at most %.2e of its size\n",
                      ds_model_kind_name(md.kind), worst);
    }
}

static void energy_shares_sum_to_one_for_every_model(void **state)
{
    (void)state;
    const double c_list[] = {0.0, 1311.7, 2113.62, 6000.0, 1e5};
    for (int kind = 0; kind < DS_MODEL_COUNT; kind++) {
        ds_vehicle v;
        ds_vehicle_default(&v, (ds_model_kind)kind);
        if (kind == DS_MODEL_HALF_PITCH) {
            v.m_1 = 37.3; /* break the front/rear symmetry too */
            v.a_2 = 0.913;
        }
        ds_model md = built(&v);
        for (size_t k = 0; k < 5; k++) {
            const double c_mount[DS_MAX_MOUNTS] = {c_list[k], 0.9 * c_list[k], c_list[k], 0.9 * c_list[k]};
            const ds_modes res = modes_of(&md, c_mount);
            size_t n_poles = 0;
            for (size_t i = 0; i < res.n; i++) {
                double sum = 0.0;
                for (size_t d = 0; d < DS_MAX_DOF; d++) {
                    assert_true(res.mode[i].energy[d] >= 0.0);
                    sum += res.mode[i].energy[d];
                }
                ds_check_rel(sum, 1.0, TOL_SHARE_SUM, "%s c=%g mode %zu shares", ds_model_kind_name(md.kind), c_list[k],
                             i);
                if (i > 0) {
                    assert_true(res.mode[i - 1].omega_n <= res.mode[i].omega_n);
                }
                assert_non_null(res.mode[i].label);
                n_poles += res.mode[i].oscillatory ? 2 : 1;
            }
            assert_int_equal(n_poles, 2 * md.dof);
        }
    }
}

static void quarter2_reference_car_has_body_and_wheel_hop(void **state)
{
    (void)state;
    ds_model md = quarter2_model(352.27);
    const double c_s = 2113.62;
    const ds_modes res = modes_of(&md, &c_s);
    assert_int_equal(res.n, 2);
    assert_string_equal(res.mode[0].label, "body");
    assert_string_equal(res.mode[1].label, "wheel_hop");
    /* Thesis Fig. 2.4: peaks near 1 Hz and 10 Hz. */
    assert_true(res.mode[0].f_n > 0.9 && res.mode[0].f_n < 1.3);
    assert_true(res.mode[1].f_n > 9.0 && res.mode[1].f_n < 13.0);
    assert_true(res.mode[0].energy[0] > 0.99);
    assert_true(res.mode[1].energy[1] > 0.9);
    assert_null(ds_modes_find(&res, "body_and_wheel_on_tyre"));
    ds_check_rel(res.c_mount[0], c_s, 0.0, "c_mount recorded");
    assert_int_equal(res.linearised, 0);
}

static void very_stiff_damper_locks_body_and_wheel_on_the_tyre(void **state)
{
    (void)state;
    ds_model md = quarter2_model(352.27);
    const ds_vehicle *v = &md.vehicle;
    const double omega_lock = sqrt(v->k_t / (v->m_s + v->m_u));
    const double c_list[] = {1e5, 1e6, 1e7};
    double rel_err[3], remainder[3];
    for (size_t k = 0; k < 3; k++) {
        const ds_modes res = modes_of(&md, &c_list[k]);
        assert_int_equal(oscillatory_count(&res), 1);
        const ds_mode *m = ds_modes_find(&res, "body_and_wheel_on_tyre");
        assert_non_null(m);
        assert_null(ds_modes_find(&res, "body"));
        assert_non_null(ds_modes_find(&res, "wheel_hop_real"));
        rel_err[k] = fabs(m->omega_n - omega_lock) / omega_lock;

        /* Eq. 3.6 is P0(s) + c_s P1(s) with P1 = s Q(s), Q = (m_s + m_u) s^2 + c_t s + k_t. Near the
         * root s0 of Q the pole moves by ds = -P0(s0) / (c_s s0 Q'(s0)) to first order. */
        const double ms = v->m_s, mu = v->m_u, ks = v->k_s, kt = v->k_t, ct = v->c_t;
        double complex s0 = (-ct + I * sqrt(4.0 * (ms + mu) * kt - ct * ct)) / (2.0 * (ms + mu));
        double complex p0 = ms * mu * cpow(s0, 4) + ms * ct * cpow(s0, 3) + ((ms + mu) * ks + ms * kt) * s0 * s0 +
                            ct * ks * s0 + ks * kt;
        double complex dq = 2.0 * (ms + mu) * s0 + ct;
        double complex predicted = s0 - p0 / (c_list[k] * s0 * dq);
        double complex p = m->re + I * m->im;
        remainder[k] = cabs(p - predicted) / cabs(s0);
    }
    ds_check_abs(remainder[1], 0.0, TOL_LOCKED_FIRST_ORDER, "locked pole vs first-order perturbation at 1e6");
    print_message("measured: locked-pair offset from sqrt(k_t/(m_s+m_u)) at c_s = 1e5, 1e6, 1e7: %.2e %.2e %.2e; "
                  "first-order remainder %.2e %.2e %.2e\n",
                  rel_err[0], rel_err[1], rel_err[2], remainder[0], remainder[1], remainder[2]);
    ds_check_abs(rel_err[1], 0.0, TOL_LOCKED_1E6, "locked frequency at c_s = 1e6");
    /* O(1/c_s) approach: each decade of c_s cuts the offset by about 10. */
    for (size_t k = 1; k < 3; k++) {
        double ratio = rel_err[k - 1] / rel_err[k];
        assert_true(ratio > 8.0 && ratio < 12.5);
        /* ... and the first-order remainder by about 100. */
        double ratio2 = remainder[k - 1] / remainder[k];
        assert_true(ratio2 > 64.0 && ratio2 < 156.0);
    }
}

/* With the dampers locked (c -> inf) each wheel follows its suspension point, x_1 = x + b phi,
 * x_2 = x - b phi, and the half-roll car is one rigid body on its tyres:
 *   T = 1/2 (m + 2 m_1) xdot^2 + 1/2 (I_x + 2 m_1 b^2) phidot^2,
 *   V = 1/2 k_t (x_1^2 + x_2^2) + 1/2 k_R phi^2 = k_t x^2 + 1/2 (2 k_t b^2 + k_R) phi^2,
 * and the tyre damping adds 2 c_t s and 2 c_t b^2 s. Each of the two decoupled quadratics
 * M s^2 + C s + K has |p|^2 = K / M (the product of its roots), whatever C:
 *   omega_bounce = sqrt(2 k_t / (m + 2 m_1)),  omega_roll = sqrt((2 k_t b^2 + k_R) / (I_x + 2 m_1 b^2)). */
static void very_stiff_dampers_lock_the_half_roll_car_on_its_tyres(void **state)
{
    (void)state;
    ds_model md = symmetric_roll_model();
    const ds_vehicle *v = &md.vehicle;
    const double b = v->b_1, m1 = v->m_1;
    const double omega_bounce = sqrt(2.0 * v->k_t / (v->m + 2.0 * m1));
    const double omega_roll = sqrt((2.0 * v->k_t * b * b + v->k_r) / (v->i_x + 2.0 * m1 * b * b));
    const double c_list[] = {1e5, 1e6, 1e7};
    double err_b[3], err_r[3];
    for (size_t k = 0; k < 3; k++) {
        const double c_mount[DS_MAX_MOUNTS] = {c_list[k], c_list[k], c_list[k], c_list[k]};
        const ds_modes res = modes_of(&md, c_mount);
        assert_int_equal(oscillatory_count(&res), 2);
        const ds_mode *mb = ds_modes_find(&res, "bounce_on_tyres"), *mr = ds_modes_find(&res, "roll_on_tyres");
        assert_non_null(mb);
        assert_non_null(mr);
        assert_null(ds_modes_find(&res, "bounce"));
        assert_null(ds_modes_find(&res, "roll"));
        /* The ordinary body and wheel pairs are the real poles now. */
        assert_non_null(ds_modes_find(&res, "bounce_real"));
        assert_non_null(ds_modes_find(&res, "hop_real"));
        err_b[k] = fabs(mb->omega_n - omega_bounce) / omega_bounce;
        err_r[k] = fabs(mr->omega_n - omega_roll) / omega_roll;
    }
    print_message("measured: half-roll locked offsets from the rigid car on its tyres at c = 1e5, 1e6, 1e7: "
                  "bounce %.2e %.2e %.2e, roll %.2e %.2e %.2e\n",
                  err_b[0], err_b[1], err_b[2], err_r[0], err_r[1], err_r[2]);
    ds_check_abs(err_b[1], 0.0, TOL_HALF_LOCKED_1E6, "locked bounce at c = 1e6");
    ds_check_abs(err_r[1], 0.0, TOL_HALF_LOCKED_1E6, "locked roll at c = 1e6");
    /* O(1/c) approach: from 1e6 to 1e7 the offset falls by about 10; from 1e5 at least as fast (the
     * O(1/c^2) term still adds half as much again to the roll offset at 1e5). */
    assert_true(err_b[1] / err_b[2] > 8.0 && err_b[1] / err_b[2] < 12.5);
    assert_true(err_r[1] / err_r[2] > 8.0 && err_r[1] / err_r[2] < 12.5);
    assert_true(err_b[0] / err_b[1] > 8.0 && err_r[0] / err_r[1] > 8.0);
}

/* An asymmetric half-pitch car locked on its tyres couples bounce and pitch: with x_1 = x - a_1 theta,
 * x_2 = x + a_2 theta the rigid car has
 *   M_r = [m + m_1 + m_2, a_2 m_2 - a_1 m_1; ., I_y + m_1 a_1^2 + m_2 a_2^2],
 *   K_r = k_t [2, a_2 - a_1; ., a_1^2 + a_2^2], C_r = K_r c_t / k_t,
 * and its poles are the roots of det(M_r s^2 + C_r s + K_r), a quartic. */
static void very_stiff_dampers_lock_an_asymmetric_half_pitch_car_on_its_tyres(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_PITCH);
    v.m_1 = 36.2;
    v.m_2 = 51.7;
    v.a_1 = 1.17;
    v.a_2 = 1.43;
    v.i_y = 1315.0;
    v.k_2 = 26011.0;
    v.c_t = 157.3;
    ds_model md = built(&v);
    const double Mr[3] = {v.m + v.m_1 + v.m_2, v.a_2 * v.m_2 - v.a_1 * v.m_1,
                          v.i_y + v.m_1 * v.a_1 * v.a_1 + v.m_2 * v.a_2 * v.a_2};
    const double Kr[3] = {2.0 * v.k_t, v.k_t * (v.a_2 - v.a_1), v.k_t * (v.a_1 * v.a_1 + v.a_2 * v.a_2)};
    const double r = v.c_t / v.k_t;
    poly4 p = quad_product(Kr[0], r * Kr[0], Mr[0], Kr[2], r * Kr[2], Mr[2]);
    poly4 q = quad_product(Kr[1], r * Kr[1], Mr[1], Kr[1], r * Kr[1], Mr[1]);
    for (size_t i = 0; i < 5; i++) {
        p.a[i] -= q.a[i];
    }
    double complex roots[4];
    quartic_roots(&p, roots);

    /* Front and rear dampers unequal, both very stiff: c = 1e6 and 1e7 N s/m at the front. */
    const double c_front[2] = {1e6, 1e7};
    const char *names[2] = {"bounce_on_tyres", "pitch_on_tyres"};
    double err_w[2][2], err_p[2][2];
    for (size_t k = 0; k < 2; k++) {
        const double c_mount[DS_MAX_MOUNTS] = {c_front[k], 1.3 * c_front[k], c_front[k], 1.3 * c_front[k]};
        const ds_modes res = modes_of(&md, c_mount);
        assert_int_equal(oscillatory_count(&res), 2);
        assert_null(ds_modes_find(&res, "bounce"));
        assert_null(ds_modes_find(&res, "pitch"));
        size_t nearest[2];
        for (size_t l = 0; l < 2; l++) {
            const ds_mode *m = ds_modes_find(&res, names[l]);
            assert_non_null(m);
            assert_int_equal(m->oscillatory, 1);
            double complex pole = m->re + I * m->im;
            nearest[l] = 0;
            for (size_t j = 1; j < 4; j++) {
                if (cabs(roots[j] - pole) < cabs(roots[nearest[l]] - pole)) {
                    nearest[l] = j;
                }
            }
            const double complex root = roots[nearest[l]];
            err_w[k][l] = fabs(m->omega_n - cabs(root)) / cabs(root);
            err_p[k][l] = cabs(pole - root) / cabs(root);
        }
        /* The two labels name the two distinct pairs of the quartic. */
        assert_true(nearest[0] != nearest[1]);
    }
    for (size_t l = 0; l < 2; l++) {
        ds_check_abs(err_w[1][l], 0.0, TOL_HALF_LOCKED_1E7, "%s omega_n vs the rigid car's quartic", names[l]);
        ds_check_abs(err_p[1][l], 0.0, TOL_HALF_LOCKED_POLE_1E7, "%s pole vs the rigid car's quartic", names[l]);
        /* O(1/c): a decade of c cuts the pole's offset by about 10. */
        double ratio = err_p[0][l] / err_p[1][l];
        assert_true(ratio > 8.0 && ratio < 12.5);
    }
    double worst = fmax(err_w[1][0], err_w[1][1]), worst_p = fmax(err_p[1][0], err_p[1][1]);
    print_message("measured: asymmetric half-pitch locked pairs at c = 1e7 vs the rigid car on its tyres: omega_n "
                  "rel err %.2e, pole rel err %.2e\n",
                  worst, worst_p);
}

static void half_cars_name_each_mode_once(void **state)
{
    (void)state;
    const char *roll[] = {"bounce", "roll", "hop", "tramp"};
    const char *pitch[] = {"bounce", "pitch", "hop_in_phase", "hop_anti_phase"};
    for (int kind = DS_MODEL_HALF_ROLL; kind <= DS_MODEL_HALF_PITCH; kind++) {
        ds_vehicle v;
        ds_vehicle_default(&v, (ds_model_kind)kind);
        ds_model md = built(&v);
        const double c_mount[DS_MAX_MOUNTS] = {2113.62, 2113.62, 2113.62, 2113.62};
        const ds_modes res = modes_of(&md, c_mount);
        assert_int_equal(res.n, 4);
        const char **names = kind == DS_MODEL_HALF_ROLL ? roll : pitch;
        for (size_t l = 0; l < 4; l++) {
            size_t count = 0;
            for (size_t i = 0; i < 4; i++) {
                count += strcmp(res.mode[i].label, names[l]) == 0;
            }
            assert_int_equal(count, 1);
        }
        /* The thesis's damping is far from locking the suspension. */
        assert_null(ds_modes_find(&res, "bounce_on_tyres"));
        assert_null(ds_modes_find(&res, kind == DS_MODEL_HALF_ROLL ? "roll_on_tyres" : "pitch_on_tyres"));
    }
}

static void half_pitch_wheel_modes_are_named_by_their_axle(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_PITCH);
    v.m_1 = 36.2; /* light front wheel: higher front hop frequency */
    v.m_2 = 51.7;
    v.a_1 = 1.17;
    v.a_2 = 1.43;
    v.i_y = 1315.0;
    ds_model md = built(&v);
    const double c_mount[DS_MAX_MOUNTS] = {1900.0, 2300.0, 1900.0, 2300.0};
    const ds_modes res = modes_of(&md, c_mount);
    const ds_mode *f = ds_modes_find(&res, "front_hop"), *r = ds_modes_find(&res, "rear_hop");
    assert_non_null(f);
    assert_non_null(r);
    assert_true(f->energy[2] > 0.8);
    assert_true(r->energy[3] > 0.8);
    assert_true(f->f_n > r->f_n);
    /* Uncoupled estimate sqrt((k + k_t)/m_wheel) brackets each hop frequency within 10 %. */
    ds_check_rel(f->omega_n, sqrt((v.k_1 + v.k_t) / v.m_1), 0.1, "front hop near its wheel-on-springs value");
    ds_check_rel(r->omega_n, sqrt((v.k_2 + v.k_t) / v.m_2), 0.1, "rear hop near its wheel-on-springs value");
}

/* Wheel 0's (left, front) share of the two wheels' kinetic energy in mode m. */
static double wheel0_share(const ds_mode *m)
{
    return m->energy[2] / (m->energy[2] + m->energy[3]);
}

/* Relative distance of pole p from the nearest root of poly. */
static double root_distance(const poly4 *poly, double complex p)
{
    double complex roots[4];
    quartic_roots(poly, roots);
    double d = INFINITY;
    for (size_t r = 0; r < 4; r++) {
        d = fmin(d, cabs(roots[r] - p) / cabs(roots[r]));
    }
    return d;
}

/* The two decoupled quartics of a symmetric half car (b_1 = b_2 = b or a_1 = a_2 = b, equal wheels,
 * springs and dampers c): in-phase wheels x_1 = x_2 go with the bounce x, anti-phase x_1 = -x_2 with the
 * rotation (inertia I, anti-roll bar k_R, none for pitch), as in
 * symmetric_half_roll_decouples_into_bounce_and_roll. */
static void symmetric_quartics(const ds_vehicle *v, double c, poly4 *in_phase, poly4 *anti_phase)
{
    const int roll = v->kind == DS_MODEL_HALF_ROLL;
    const double b = roll ? v->b_1 : v->a_1, inertia = roll ? v->i_x : v->i_y, k_r = roll ? v->k_r : 0.0;
    const double k = roll ? v->k : v->k_1;
    *in_phase = quad_product(2 * k, 2 * c, v->m, k + v->k_t, c + v->c_t, v->m_1);
    *anti_phase = quad_product(2 * k * b * b + k_r, 2 * c * b * b, inertia, k + v->k_t, c + v->c_t, v->m_1);
    const double sq[3] = {k * k, 2 * c * k, c * c};
    for (size_t i = 0; i < 3; i++) {
        in_phase->a[i] -= 2.0 * sq[i];
        anti_phase->a[i] -= 2.0 * b * b * sq[i];
    }
}

/* The thesis's symmetric cars: both wheels share every wheel mode equally, so the wheel modes are named
 * by their phase: "hop"/"tramp" (half-roll), "hop_in_phase"/"hop_anti_phase" (half-pitch), never by one
 * wheel. Independently of the labelling, the in-phase one must be a root of the bounce quartic and hold
 * no rotation energy, the anti-phase one a root of the roll/pitch quartic with no bounce energy. The
 * stiffest damping turns the wheel pairs real: their "_real" twins obey the same split. */
static void symmetric_half_cars_name_their_wheel_modes_by_phase(void **state)
{
    (void)state;
    const double c_list[] = {0.0, 300.0, 1000.0, 2113.62, 4000.0, 1e5};
    for (int kind = DS_MODEL_HALF_ROLL; kind <= DS_MODEL_HALF_PITCH; kind++) {
        const int roll = kind == DS_MODEL_HALF_ROLL;
        const char *in_name[2] = {roll ? "hop" : "hop_in_phase", roll ? "hop_real" : "hop_in_phase_real"};
        const char *anti_name[2] = {roll ? "tramp" : "hop_anti_phase",
                                    roll ? "tramp_real" : "hop_anti_phase_real"};
        const char *one_wheel[2] = {roll ? "left_hop" : "front_hop", roll ? "right_hop" : "rear_hop"};
        ds_vehicle v;
        ds_vehicle_default(&v, (ds_model_kind)kind);
        ds_model md = built(&v);
        double worst = 0.0;
        for (size_t k = 0; k < sizeof c_list / sizeof c_list[0]; k++) {
            const double c_mount[DS_MAX_MOUNTS] = {c_list[k], c_list[k], c_list[k], c_list[k]};
            const ds_modes res = modes_of(&md, c_mount);
            const int real = c_list[k] > 1e4; /* the wheel pairs are over-damped there */
            const ds_mode *in = ds_modes_find(&res, in_name[real]), *anti = ds_modes_find(&res, anti_name[real]);
            assert_non_null(in);
            assert_non_null(anti);
            assert_int_equal(in->oscillatory, !real);
            assert_int_equal(anti->oscillatory, !real);
            for (size_t w = 0; w < 2; w++) {
                assert_null(ds_modes_find(&res, one_wheel[w]));
            }
            poly4 p_in, p_anti;
            symmetric_quartics(&v, c_list[k], &p_in, &p_anti);
            double d_in = root_distance(&p_in, in->re + I * in->im);
            double d_anti = root_distance(&p_anti, anti->re + I * anti->im);
            ds_check_abs(d_in, 0.0, TOL_POLE, "%s c=%g: %s is a root of the bounce quartic", ds_model_kind_name(md.kind),
                         c_list[k], in->label);
            ds_check_abs(d_anti, 0.0, TOL_POLE, "%s c=%g: %s is a root of the rotation quartic",
                         ds_model_kind_name(md.kind), c_list[k], anti->label);
            worst = fmax(worst, fmax(d_in, d_anti));
            ds_check_abs(in->energy[1], 0.0, TOL_DECOUPLED, "%s moves the wheels in phase: no rotation", in->label);
            ds_check_abs(anti->energy[0], 0.0, TOL_DECOUPLED, "%s moves them in anti-phase: no bounce", anti->label);
            ds_check_rel(in->energy[2], in->energy[3], TOL_EQUAL_SHARES, "%s: wheels share equally", in->label);
            ds_check_rel(anti->energy[2], anti->energy[3], TOL_EQUAL_SHARES, "%s: wheels share equally",
                         anti->label);
            if (c_list[k] == 2113.62) {
                print_message("measured: %s thesis car: %s shares %.4f/%.4f, %s %.4f/%.4f (wheel 0 / wheel 1)\n",
                              ds_model_kind_name(md.kind), in->label, in->energy[2], in->energy[3], anti->label,
                              anti->energy[2], anti->energy[3]);
            }
        }
        print_message("measured: %s symmetric wheel poles vs their decoupled quartic: rel err at most %.2e\n",
                      ds_model_kind_name(md.kind), worst);
    }
}

/* The acceptance review's car (half-roll, b_1 = 0.5, b_2 = 0.9 m, k_R = 20000 N m/rad, m_1 = 30,
 * m_2 = 50 kg): each wheel mode sits on one wheel (share > 0.8), so they are "left_hop" and
 * "right_hop", not "hop" and "tramp"; each is near its wheel alone on spring and tyre, the light left
 * wheel faster. */
static void asymmetric_half_roll_wheel_modes_are_named_by_their_wheel(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    v.b_1 = 0.5;
    v.b_2 = 0.9;
    v.k_r = 20000.0;
    v.m_1 = 30.0;
    v.m_2 = 50.0;
    ds_model md = built(&v);
    const double c_mount[DS_MAX_MOUNTS] = {2113.62, 2113.62, 2113.62, 2113.62};
    const ds_modes res = modes_of(&md, c_mount);
    const ds_mode *l = ds_modes_find(&res, "left_hop"), *r = ds_modes_find(&res, "right_hop");
    assert_non_null(l);
    assert_non_null(r);
    assert_null(ds_modes_find(&res, "hop"));
    assert_null(ds_modes_find(&res, "tramp"));
    assert_true(wheel0_share(l) > WHEEL_DOMINANT);
    assert_true(1.0 - wheel0_share(r) > WHEEL_DOMINANT);
    print_message("measured: review half-roll car: left_hop %.4f of the wheels' energy on the left wheel, right_hop "
                  "%.4f on the right\n",
                  wheel0_share(l), 1.0 - wheel0_share(r));
    assert_true(l->f_n > r->f_n);
    ds_check_rel(l->omega_n, sqrt((v.k + v.k_t) / v.m_1), TOL_WHEEL_ALONE, "left hop near its wheel alone");
    ds_check_rel(r->omega_n, sqrt((v.k + v.k_t) / v.m_2), TOL_WHEEL_ALONE, "right hop near its wheel alone");
}

/* Determinant of the 3 x 3 minor of Z without row r and column c. */
static double complex minor3(double complex Z[DS_MAX_DOF][DS_MAX_DOF], size_t r, size_t c)
{
    double complex m[3][3];
    for (size_t i = 0, mi = 0; i < 4; i++) {
        if (i == r) {
            continue;
        }
        for (size_t j = 0, mj = 0; j < 4; j++) {
            if (j != c) {
                m[mi][mj++] = Z[i][j];
            }
        }
        mi++;
    }
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/* Cosine of the phase between the two wheels in mode m, without the eigen-solver: the mode shape is
 * the null vector of the dynamic stiffness Z(p) = M p^2 + C p + K, which for a rank-3 Z is any
 * non-zero row of cofactors (Z adj(Z) = det(Z) I = 0); the row with the largest one is taken. */
static double wheel_phase_cosine(const ds_model *md, const double c_mount[], const ds_mode *m)
{
    double C_lin[DS_MAX_DOF][DS_MAX_DOF], Ct_lin[DS_MAX_DOF][DS_MAX_WHEELS];
    ds_model_linear_damping(md, c_mount, C_lin, Ct_lin);
    const double complex p = m->re + I * m->im;
    double complex Z[DS_MAX_DOF][DS_MAX_DOF];
    for (size_t i = 0; i < 4; i++) {
        for (size_t j = 0; j < 4; j++) {
            Z[i][j] = md->M[i][j] * p * p + C_lin[i][j] * p + md->K[i][j];
        }
    }
    double complex q[4] = {0};
    double best = -1.0;
    for (size_t r = 0; r < 4; r++) {
        double complex row[4];
        double norm = 0.0;
        for (size_t j = 0; j < 4; j++) {
            row[j] = ((r + j) % 2 ? -1.0 : 1.0) * minor3(Z, r, j);
            norm += creal(row[j] * conj(row[j]));
        }
        if (norm > best) {
            best = norm;
            memcpy(q, row, sizeof q);
        }
    }
    const size_t a = md->wheel_dof[0], b = md->wheel_dof[1];
    return creal(conj(q[a]) * q[b]) / (cabs(q[a]) * cabs(q[b]));
}

/* From the symmetric car to one with a heavy right (rear) wheel, the wheel modes go from both wheels in
 * and anti-phase to one wheel each: at every step the labels follow the eigenvectors' energy, the rule
 * of modes.h, and name the two wheel modes distinctly; the symmetric end is shared, the heavy end is
 * not. The phase is found without the eigen-solver (wheel_phase_cosine). Undamped (c = 0, no tyre
 * damping) the modes are real vectors, the wheels exactly in or anti-phase, and the 0.8 threshold alone
 * decides; damped, two wheels a quarter period apart take the name of the one that moves more. */
static void wheel_labels_follow_the_wheels_energy_as_the_car_grows_asymmetric(void **state)
{
    (void)state;
    /* Undamped, the thesis's damping, and heavier damping, under which wheel modes of both wheels can
     * have them a quarter period apart (42 such modes on this walk). */
    const double c_list[3] = {0.0, 2113.62, 4000.0};
    /* Undamped, the wheel modes split off one wheel each within 0.1 % of mass asymmetry: a finer walk. */
    const double rel_step[3] = {2.5e-5, 2.5e-3, 2.5e-3};
    for (int kind = DS_MODEL_HALF_ROLL; kind <= DS_MODEL_HALF_PITCH; kind++) {
        const int roll = kind == DS_MODEL_HALF_ROLL;
        const char *shared[2] = {roll ? "hop" : "hop_in_phase", roll ? "tramp" : "hop_anti_phase"};
        const char *own[2] = {roll ? "left_hop" : "front_hop", roll ? "right_hop" : "rear_hop"};
        for (size_t k = 0; k < 3; k++) {
            ds_vehicle v;
            ds_vehicle_default(&v, (ds_model_kind)kind);
            const double m_sym = v.m_1;
            size_t n_shared = 0, n_own = 0, n_quadrature = 0;
            double last_shared_m2 = NAN;
            for (size_t step = 0; step <= 80; step++) {
                v.m_2 = m_sym * (1.0 + rel_step[k] * (double)step);
                ds_model md = built(&v);
                const double c_mount[DS_MAX_MOUNTS] = {c_list[k], c_list[k], c_list[k], c_list[k]};
                const ds_modes res = modes_of(&md, c_mount);
                const ds_mode *wheel[2];
                size_t n_wheel = 0;
                for (size_t i = 0; i < res.n; i++) {
                    const char *lb = res.mode[i].label;
                    if (strcmp(lb, shared[0]) == 0 || strcmp(lb, shared[1]) == 0 || strcmp(lb, own[0]) == 0 ||
                        strcmp(lb, own[1]) == 0) {
                        assert_true(n_wheel < 2);
                        wheel[n_wheel++] = &res.mode[i];
                    }
                }
                assert_int_equal(n_wheel, 2);
                assert_string_not_equal(wheel[0]->label, wheel[1]->label);
                for (size_t w = 0; w < 2; w++) {
                    const double s0 = wheel0_share(wheel[w]);
                    const char *lb = wheel[w]->label;
                    if (s0 > WHEEL_DOMINANT) {
                        assert_string_equal(lb, own[0]);
                    } else if (1.0 - s0 > WHEEL_DOMINANT) {
                        assert_string_equal(lb, own[1]);
                    } else {
                        /* Both take part: the phase from the null vector of M p^2 + C p + K decides. */
                        const double cosine = wheel_phase_cosine(&md, c_mount, wheel[w]);
                        if (cosine >= PHASE_CLEAR) {
                            assert_string_equal(lb, shared[0]);
                        } else if (cosine <= -PHASE_CLEAR) {
                            assert_string_equal(lb, shared[1]);
                        } else {
                            assert_string_equal(lb, own[s0 >= 0.5 ? 0 : 1]);
                            n_quadrature++;
                        }
                        if (c_list[k] == 0.0) {
                            /* Undamped: real mode shapes, exactly in or anti-phase. */
                            ds_check_abs(fabs(cosine), 1.0, TOL_POLE, "undamped %s: wheels in or anti-phase", lb);
                        }
                    }
                }
                if (strcmp(wheel[0]->label, shared[0]) == 0 || strcmp(wheel[0]->label, shared[1]) == 0) {
                    n_shared++;
                    last_shared_m2 = v.m_2;
                } else {
                    n_own++;
                }
            }
            print_message("measured: %s, c = %g, m_1 = %.2f kg: wheel modes shared by both wheels up to m_2 = "
                          "%.4f kg, one wheel each beyond (%zu and %zu of 81 steps; %zu modes of both wheels a "
                          "quarter period apart)\n",
                          ds_model_kind_name((ds_model_kind)kind), c_list[k], m_sym, last_shared_m2, n_shared, n_own,
                          n_quadrature);
            assert_true(n_shared > 0);
            assert_true(n_own > 0);
            if (c_list[k] == 4000.0) {
                assert_true(n_quadrature > 0);
            }
        }
    }
}

/* A car on which GSL's unbalanced Francis iteration stalls (light equal wheels, little and unequal
 * damping: two wheel pairs 0.2 % apart): the modes come from the balanced fallback, and each pole must
 * still make the dynamic stiffness singular (and 1 % off it must not). */
static void an_eigen_solver_stall_is_rescued_by_balancing(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_PITCH);
    v.m_1 = v.m_2 = 11.154620322005181;
    v.a_1 = 0.82275637445168404;
    v.a_2 = 1.6753583654180906;
    v.k_2 = 23516.996793664995;
    ds_model md = built(&v);
    const double c_mount[DS_MAX_MOUNTS] = {174.68387583384239, 266.3692783109048, 174.68387583384239, 266.3692783109048};

    /* The stall itself, so that this test keeps exercising the fallback (GSL 2.x, no balancing). */
    double A[DS_MAX_STATE][DS_MAX_STATE], B0[DS_MAX_STATE][DS_MAX_WHEELS], B1[DS_MAX_STATE][DS_MAX_WHEELS];
    ds_model_state_space(&md, c_mount, NULL, A, B0, B1, NULL);
    gsl_matrix *a = gsl_matrix_alloc(8, 8);
    gsl_vector_complex *eval = gsl_vector_complex_alloc(8);
    gsl_matrix_complex *evec = gsl_matrix_complex_alloc(8, 8);
    gsl_eigen_nonsymmv_workspace *w = gsl_eigen_nonsymmv_alloc(8);
    for (size_t i = 0; i < 8; i++) {
        for (size_t j = 0; j < 8; j++) {
            gsl_matrix_set(a, i, j, A[i][j]);
        }
    }
    const int plain = gsl_eigen_nonsymmv(a, eval, evec, w);
    gsl_eigen_nonsymmv_free(w);
    gsl_matrix_complex_free(evec);
    gsl_vector_complex_free(eval);
    gsl_matrix_free(a);
    assert_int_equal(plain, GSL_EMAXITER);

    const ds_modes res = modes_of(&md, c_mount);
    assert_int_equal(res.n, 4);
    double C_lin[DS_MAX_DOF][DS_MAX_DOF], Ct_lin[DS_MAX_DOF][DS_MAX_WHEELS];
    ds_model_linear_damping(&md, c_mount, C_lin, Ct_lin);
    double worst = 0.0;
    for (size_t m = 0; m < res.n; m++) {
        for (int off = 0; off < 2; off++) {
            double complex p = (res.mode[m].re + I * res.mode[m].im) * (off ? 1.01 : 1.0);
            double complex Z[DS_MAX_DOF][DS_MAX_DOF];
            for (size_t i = 0; i < 4; i++) {
                for (size_t j = 0; j < 4; j++) {
                    Z[i][j] = md.M[i][j] * p * p + C_lin[i][j] * p + md.K[i][j];
                }
            }
            double r = relative_last_pivot(Z, 4);
            if (off) {
                assert_true(r > 1e-4);
            } else {
                ds_check_abs(r, 0.0, TOL_SINGULAR, "balanced fallback: %s pole makes M p^2 + C p + K singular",
                             res.mode[m].label);
                worst = fmax(worst, r);
            }
        }
    }
    print_message("measured: stalled car solved with balancing: smallest pivot at most %.2e of its size\n", worst);
}

/* ds_modes_is_wheel_label knows every wheel name and no body name; and on the cars themselves, an
 * oscillatory mode it calls a wheel mode holds most of its kinetic energy in the wheels, any other
 * mode most in the body. */
static void wheel_labels_are_told_from_body_labels(void **state)
{
    (void)state;
    static const char *const wheel[] = {"wheel_hop", "hop", "tramp", "left_hop", "right_hop", "front_hop", "rear_hop",
                                        "hop_in_phase", "hop_anti_phase"};
    static const char *const body[] = {"body", "bounce", "roll", "pitch", "body_and_wheel_on_tyre",
                                       "bounce_on_tyres", "roll_on_tyres", "pitch_on_tyres"};
    char twin[64];
    for (size_t i = 0; i < sizeof wheel / sizeof wheel[0]; i++) {
        assert_int_equal(ds_modes_is_wheel_label(wheel[i]), 1);
        snprintf(twin, sizeof twin, "%s_real", wheel[i]);
        assert_int_equal(ds_modes_is_wheel_label(twin), 1);
    }
    for (size_t i = 0; i < sizeof body / sizeof body[0]; i++) {
        assert_int_equal(ds_modes_is_wheel_label(body[i]), 0);
        snprintf(twin, sizeof twin, "%s_real", body[i]);
        assert_int_equal(ds_modes_is_wheel_label(twin), 0);
    }
    assert_int_equal(ds_modes_is_wheel_label(NULL), 0);
    assert_int_equal(ds_modes_is_wheel_label(""), 0);
    assert_int_equal(ds_modes_is_wheel_label("hop_"), 0);
    assert_int_equal(ds_modes_is_wheel_label("Hop"), 0);

    const double c_list[] = {0.0, 2113.62, 4000.0, 1e5};
    size_t n_checked = 0;
    for (int kind = DS_MODEL_QUARTER2; kind < DS_MODEL_COUNT; kind++) {
        for (int asym = 0; asym < 2; asym++) {
            ds_vehicle v;
            ds_vehicle_default(&v, (ds_model_kind)kind);
            if (asym && kind != DS_MODEL_QUARTER2) {
                v.m_2 = 50.0;
                v.b_2 = 0.9;
                v.a_2 = 1.3;
            }
            ds_model md = built(&v);
            for (size_t k = 0; k < sizeof c_list / sizeof c_list[0]; k++) {
                const double c_mount[DS_MAX_MOUNTS] = {c_list[k], 1.2 * c_list[k], c_list[k], 1.2 * c_list[k]};
                const ds_modes res = modes_of(&md, c_mount);
                for (size_t i = 0; i < res.n; i++) {
                    const ds_mode *m = &res.mode[i];
                    if (!m->oscillatory) {
                        continue;
                    }
                    double e_wheels = 0.0;
                    for (size_t w = 0; w < md.n_wheels; w++) {
                        e_wheels += m->energy[md.wheel_dof[w]];
                    }
                    assert_int_equal(ds_modes_is_wheel_label(m->label), e_wheels > 0.5);
                    n_checked++;
                }
            }
        }
    }
    print_message("measured: %zu oscillatory modes: wheel label exactly when the wheels hold > 1/2 of the energy\n",
                  n_checked);
}

static void dampers_enter_through_their_linearisation(void **state)
{
    (void)state;
    ds_model md = quarter2_model(352.27);
    ds_damper d;
    assert_int_equal(ds_damper_asymmetric(&d, 2871.3, 1433.9, NULL), DS_OK);
    ds_modes a, b;
    assert_int_equal(ds_modes_compute(&md, &d, 1, &a, NULL), DS_OK);
    const double c_mean = 0.5 * (2871.3 + 1433.9);
    assert_int_equal(ds_modes_compute_linear(&md, &c_mean, &b, NULL), DS_OK);
    assert_int_equal(a.linearised, 1);
    ds_check_rel(a.c_mount[0], c_mean, 4 * DBL_EPSILON, "linearised slope is the mean at v = 0");
    for (size_t i = 0; i < a.n; i++) {
        ds_check_rel(a.mode[i].omega_n, b.mode[i].omega_n, 0.0, "same poles");
    }
    ds_damper lin;
    assert_int_equal(ds_damper_linear(&lin, 2113.62, NULL), DS_OK);
    assert_int_equal(ds_modes_compute(&md, &lin, 1, &a, NULL), DS_OK);
    assert_int_equal(a.linearised, 0);
}

static void wrong_damper_count_is_a_length_error(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    ds_model md = built(&v);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 2113.62, NULL), DS_OK);
    ds_modes res, before;
    poison(&res, &before);
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_modes_compute(&md, &d, 1, &res, &err), DS_EBADLEN);
    assert_string_equal(err.param, "dampers");
    assert_non_null(strstr(err.msg, "2 damper mounts"));
    assert_memory_equal(&res, &before, sizeof res);
}

static void negative_or_nan_damping_is_rejected_naming_the_mount(void **state)
{
    (void)state;
    ds_model md = quarter2_model(352.27);
    const double bad[] = {-5.0, NAN, INFINITY};
    for (size_t k = 0; k < 3; k++) {
        ds_modes res, before;
        poison(&res, &before);
        ds_error err;
        ds_error_clear(&err);
        assert_int_equal(ds_modes_compute_linear(&md, &bad[k], &res, &err), DS_EINVAL);
        assert_string_equal(err.param, "c_mount");
        assert_non_null(strstr(err.msg, "c_mount[0]"));
        assert_non_null(strstr(err.msg, ">= 0"));
        assert_memory_equal(&res, &before, sizeof res);
    }
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_modes_compute_linear(&md, NULL, NULL, &err), DS_EINVAL);
}

/* The shared front door of ds_modes_compute and ds_frf_compute: slopes at v = 0 per mount, and every
 * refusal names its parameter; outputs untouched on failure. */
static void damper_slopes_and_the_model_check_name_what_is_wrong(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_PITCH);
    ds_model md = built(&v);
    ds_damper d[2];
    assert_int_equal(ds_damper_asymmetric(&d[0], 2871.3, 1433.9, NULL), DS_OK);
    assert_int_equal(ds_damper_linear(&d[1], 1911.7, NULL), DS_OK);
    double c[DS_MAX_MOUNTS] = {-7.0, -7.0};
    int lin = -1;
    assert_int_equal(ds_modes_damper_slopes(&md, d, 2, c, &lin, NULL), DS_OK);
    ds_check_rel(c[0], 0.5 * (2871.3 + 1433.9), 4 * DBL_EPSILON, "asymmetric curve: mean slope at v = 0");
    ds_check_rel(c[1], 1911.7, 0.0, "linear curve: its slope");
    assert_int_equal(lin, 1);
    assert_int_equal(ds_modes_damper_slopes(&md, d + 1, 1, c, NULL, NULL), DS_EBADLEN);
    ds_check_rel(c[1], 1911.7, 0.0, "c_mount untouched on failure");

    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_modes_damper_slopes(NULL, d, 2, c, &lin, &err), DS_EINVAL);
    assert_string_equal(err.param, "model");
    ds_error_clear(&err);
    assert_int_equal(ds_modes_damper_slopes(&md, NULL, 2, c, &lin, &err), DS_EINVAL);
    assert_string_equal(err.param, "dampers");
    ds_model too_many = md;
    too_many.n_mounts = DS_MAX_MOUNTS + 1;
    ds_damper three[DS_MAX_MOUNTS + 1] = {d[0], d[1], d[1]};
    ds_error_clear(&err);
    assert_int_equal(ds_modes_damper_slopes(&too_many, three, DS_MAX_MOUNTS + 1, c, &lin, &err), DS_EINVAL);
    assert_string_equal(err.param, "model");
    assert_int_equal(lin, 1);

    assert_int_equal(ds_modes_check_linear(&md, c, NULL), DS_OK);
    ds_error_clear(&err);
    assert_int_equal(ds_modes_check_linear(NULL, c, &err), DS_EINVAL);
    assert_string_equal(err.param, "model");
    ds_model no_wheels = md;
    no_wheels.n_wheels = 0;
    ds_error_clear(&err);
    assert_int_equal(ds_modes_check_linear(&no_wheels, c, &err), DS_EINVAL);
    assert_string_equal(err.param, "model");
    assert_non_null(strstr(err.msg, "0 wheels"));
    ds_model bad_kind = md;
    bad_kind.kind = DS_MODEL_COUNT;
    ds_error_clear(&err);
    assert_int_equal(ds_modes_check_linear(&bad_kind, c, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "kind 5"));
    const double bad_c[2] = {1911.7, -3.5};
    ds_error_clear(&err);
    assert_int_equal(ds_modes_check_linear(&md, bad_c, &err), DS_EINVAL);
    assert_string_equal(err.param, "c_mount");
    assert_non_null(strstr(err.msg, "c_mount[1] = -3.5"));
}

static void a_broken_model_is_a_numerical_failure(void **state)
{
    (void)state;
    ds_model md = quarter2_model(352.27);
    md.K[0][0] = NAN; /* a hand-edited model no ds_vehicle_check would have passed */
    const double c = 2113.62;
    const ds_error err = linear_refused(&md, &c, DS_ENUMERIC);
    assert_true(strlen(err.msg) > 0);
}

static void a_model_without_mass_is_rejected_not_asserted(void **state)
{
    (void)state;
    ds_model md = quarter2_model(352.27);
    md.M[1][1] = 0.0;
    const double c = 2113.62;
    const ds_error err = linear_refused(&md, &c, DS_EINVAL);
    assert_string_equal(err.param, "model");
    assert_non_null(strstr(err.msg, "M[1][1] = 0"));
}

static void find_returns_null_for_an_unknown_label(void **state)
{
    (void)state;
    ds_model md = quarter2_model(352.27);
    const double c = 2113.62;
    const ds_modes res = modes_of(&md, &c);
    assert_null(ds_modes_find(&res, "pitch"));
    assert_null(ds_modes_find(&res, NULL));
    assert_null(ds_modes_find(NULL, "body"));
    assert_ptr_equal(ds_modes_find(&res, "body"), &res.mode[0]);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(quarter2_poles_are_roots_of_eq_3_6),
        cmocka_unit_test(quarter1_matches_the_closed_form),
        cmocka_unit_test(quarter1_overdamped_gives_two_real_poles_obeying_vieta),
        cmocka_unit_test(symmetric_half_roll_decouples_into_bounce_and_roll),
        cmocka_unit_test(asymmetric_half_car_poles_make_the_dynamic_stiffness_singular),
        cmocka_unit_test(energy_shares_sum_to_one_for_every_model),
        cmocka_unit_test(quarter2_reference_car_has_body_and_wheel_hop),
        cmocka_unit_test(very_stiff_damper_locks_body_and_wheel_on_the_tyre),
        cmocka_unit_test(very_stiff_dampers_lock_the_half_roll_car_on_its_tyres),
        cmocka_unit_test(very_stiff_dampers_lock_an_asymmetric_half_pitch_car_on_its_tyres),
        cmocka_unit_test(half_cars_name_each_mode_once),
        cmocka_unit_test(half_pitch_wheel_modes_are_named_by_their_axle),
        cmocka_unit_test(symmetric_half_cars_name_their_wheel_modes_by_phase),
        cmocka_unit_test(asymmetric_half_roll_wheel_modes_are_named_by_their_wheel),
        cmocka_unit_test(wheel_labels_follow_the_wheels_energy_as_the_car_grows_asymmetric),
        cmocka_unit_test(an_eigen_solver_stall_is_rescued_by_balancing),
        cmocka_unit_test(wheel_labels_are_told_from_body_labels),
        cmocka_unit_test(dampers_enter_through_their_linearisation),
        cmocka_unit_test(wrong_damper_count_is_a_length_error),
        cmocka_unit_test(negative_or_nan_damping_is_rejected_naming_the_mount),
        cmocka_unit_test(damper_slopes_and_the_model_check_name_what_is_wrong),
        cmocka_unit_test(a_broken_model_is_a_numerical_failure),
        cmocka_unit_test(a_model_without_mass_is_rejected_not_asserted),
        cmocka_unit_test(find_returns_null_for_an_unknown_label),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
