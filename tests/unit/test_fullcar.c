/* test_fullcar.c: the 7-DoF full car. Its modes against a second derivation: M, K and C assembled here
 * from the car's energies written in corner displacements (kinetic energy, spring, tyre and bar
 * potential, damper dissipation), read off by polarisation, and the quadratic eigenproblem solved by
 * GSL's QZ (generalised) solver, not the library's state matrix; the reductions to the half cars
 * (identical sides: half-pitch bounce and pitch; identical axles too: half-roll roll); the mirror
 * symmetry of a symmetric car (its roll mode holds no bounce or pitch energy); named excitations,
 * body points and mount names; and the bad-geometry errors.
 * SPDX-License-Identifier: MIT */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>

#include <dampspec/freq.h>
#include <dampspec/match.h>
#include <dampspec/model.h>
#include <dampspec/modes.h>

#include "ds_check.h"

/* Modes against an independent assembly and solver: both are exact to rounding on a 14 x 14 problem
 * whose entries span 1e0..1e5. */
#define TOL_MODES 1e-9
/* A reduction compares two exact solutions of the same physics: to rounding. */
#define TOL_REDUCTION 1e-9
/* An energy share that must vanish by symmetry: rounding of entries of order 1. */
#define TOL_SHARE 1e-13

/* An asymmetric car with every parameter distinct: CoG forward and to the left, different tracks,
 * per-corner springs and wheels, bars, tyre damping. */
static ds_vehicle asymmetric_car(void)
{
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_FULL);
    v.m = 1612.4;
    v.i_x = 520.3;
    v.i_y = 2310.7;
    v.a = 1.12;
    v.b = 1.53;
    v.t_f = 1.56;
    v.t_r = 1.49;
    v.y_cg = 0.043;
    v.k_front = 31250.0;
    v.k_rear = 27410.0;
    v.k_corner[1] = 32900.0; /* FR */
    v.mu_front = 45.3;
    v.mu_rear = 39.8;
    v.mu_corner[2] = 41.7; /* RL */
    v.k_t = 213400.0;
    v.c_t = 180.0;
    v.arb_front = 18300.0;
    v.arb_rear = 7400.0;
    return v;
}

/* ---- the second derivation ---- */

typedef struct car_energy {
    const ds_vehicle *v;
    double c[4]; /* damper slope per corner [N s/m] */
} car_energy;

/* Corner c's place (forward, left of the CoG) and its spring and wheel, read from the vehicle by the
 * documented rules (override, else the axle's value). */
static void corner_of(const ds_vehicle *v, size_t c, double *xc, double *yc, double *k, double *mu)
{
    const int front = c < 2, left = c % 2 == 0;
    const double t = front ? v->t_f : v->t_r;
    *xc = front ? v->a : -v->b;
    *yc = (left ? 0.5 * t : -0.5 * t) - v->y_cg;
    *k = v->k_corner[c] > 0.0 ? v->k_corner[c] : (front ? v->k_front : v->k_rear);
    *mu = v->mu_corner[c] > 0.0 ? v->mu_corner[c] : (front ? v->mu_front : v->mu_rear);
}

/* Coordinates q = [x, theta, phi, w_fl, w_fr, w_rl, w_rr]: body heave, pitch (nose down), roll (left up)
 * and the four wheel heights. The body above corner c is at z_c = x - x_c theta + y_c phi. */
static double body_above(const ds_vehicle *v, size_t c, const double q[7])
{
    double xc, yc, k, mu;
    corner_of(v, c, &xc, &yc, &k, &mu);
    return q[0] - xc * q[1] + yc * q[2];
}

/* Kinetic energy 2T = m xdot^2 + I_y thetadot^2 + I_x phidot^2 + sum mu_c wdot_c^2. */
static double twice_kinetic(const car_energy *ce, const double qd[7])
{
    const ds_vehicle *v = ce->v;
    double t = v->m * qd[0] * qd[0] + v->i_y * qd[1] * qd[1] + v->i_x * qd[2] * qd[2];
    for (size_t c = 0; c < 4; c++) {
        double xc, yc, k, mu;
        corner_of(v, c, &xc, &yc, &k, &mu);
        t += mu * qd[3 + c] * qd[3 + c];
    }
    return t;
}

/* Potential energy 2V: springs k_c (z_c - w_c)^2, tyres k_t w_c^2, bars k (phi - (w_l - w_r)/t)^2. */
static double twice_potential(const car_energy *ce, const double q[7])
{
    const ds_vehicle *v = ce->v;
    double e = 0.0;
    for (size_t c = 0; c < 4; c++) {
        double xc, yc, k, mu;
        corner_of(v, c, &xc, &yc, &k, &mu);
        double s = body_above(v, c, q) - q[3 + c];
        e += k * s * s + v->k_t * q[3 + c] * q[3 + c];
    }
    double rf = q[2] - (q[3] - q[4]) / v->t_f, rr = q[2] - (q[5] - q[6]) / v->t_r;
    e += v->arb_front * rf * rf + v->arb_rear * rr * rr;
    return e;
}

/* Rayleigh dissipation 2D: dampers c_c (zdot_c - wdot_c)^2, tyre damping c_t wdot_c^2. */
static double twice_dissipation(const car_energy *ce, const double qd[7])
{
    const ds_vehicle *v = ce->v;
    double e = 0.0;
    for (size_t c = 0; c < 4; c++) {
        double s = body_above(v, c, qd) - qd[3 + c];
        e += ce->c[c] * s * s + v->c_t * qd[3 + c] * qd[3 + c];
    }
    return e;
}

/* The matrix X of the quadratic form f(q) = q^T X q by polarisation: X_ij = (f(e_i + e_j) - f(e_i) -
 * f(e_j)) / 2, X_ii = f(e_i). Exact for a quadratic form up to rounding. */
static void polarise(double (*f)(const car_energy *, const double[7]), const car_energy *ce, double X[7][7])
{
    for (size_t i = 0; i < 7; i++) {
        for (size_t j = 0; j < 7; j++) {
            double ei[7] = {0}, ej[7] = {0}, eij[7] = {0};
            ei[i] = 1.0;
            ej[j] = 1.0;
            eij[i] += 1.0;
            eij[j] += 1.0;
            X[i][j] = i == j ? f(ce, ei) : 0.5 * (f(ce, eij) - f(ce, ei) - f(ce, ej));
        }
    }
}

/* Poles of lambda^2 M + lambda C + K by the QZ algorithm on the linearisation
 * [[0, I], [-K, -C]] z = lambda [[I, 0], [0, M]] z; sorted by |p|, then by imaginary part. */
static int by_mag(const void *a, const void *b)
{
    const double complex *x = a, *y = b;
    double d = cabs(*x) - cabs(*y);
    if (fabs(d) > 1e-12 * cabs(*x)) {
        return d < 0 ? -1 : 1;
    }
    return (cimag(*x) > cimag(*y)) - (cimag(*x) < cimag(*y));
}

static void independent_poles(const ds_vehicle *v, const double c[4], double complex p[14])
{
    car_energy ce = {v, {c[0], c[1], c[2], c[3]}};
    double M[7][7], K[7][7], C[7][7];
    polarise(twice_kinetic, &ce, M);
    polarise(twice_potential, &ce, K);
    polarise(twice_dissipation, &ce, C);
    gsl_matrix *A = gsl_matrix_calloc(14, 14), *B = gsl_matrix_calloc(14, 14);
    for (size_t i = 0; i < 7; i++) {
        gsl_matrix_set(A, i, 7 + i, 1.0);
        gsl_matrix_set(B, i, i, 1.0);
        for (size_t j = 0; j < 7; j++) {
            gsl_matrix_set(A, 7 + i, j, -K[i][j]);
            gsl_matrix_set(A, 7 + i, 7 + j, -C[i][j]);
            gsl_matrix_set(B, 7 + i, 7 + j, M[i][j]);
        }
    }
    gsl_vector_complex *alpha = gsl_vector_complex_alloc(14);
    gsl_vector *beta = gsl_vector_alloc(14);
    gsl_eigen_gen_workspace *w = gsl_eigen_gen_alloc(14);
    assert_int_equal(gsl_eigen_gen(A, B, alpha, beta, w), 0);
    for (size_t i = 0; i < 14; i++) {
        gsl_complex a = gsl_vector_complex_get(alpha, i);
        double bt = gsl_vector_get(beta, i);
        p[i] = (GSL_REAL(a) + I * GSL_IMAG(a)) / bt;
    }
    gsl_eigen_gen_free(w);
    gsl_vector_free(beta);
    gsl_vector_complex_free(alpha);
    gsl_matrix_free(A);
    gsl_matrix_free(B);
    qsort(p, 14, sizeof p[0], by_mag);
}

/* The library's poles of v with dampers c, as the same sorted list of 14 (pairs both ways). */
static void library_poles(const ds_vehicle *v, const double c[4], double complex p[14], ds_modes *modes)
{
    ds_model md;
    assert_int_equal(ds_model_build(&md, v, NULL), DS_OK);
    assert_int_equal(ds_modes_compute_linear(&md, c, modes, NULL), DS_OK);
    size_t n = 0;
    for (size_t i = 0; i < modes->n; i++) {
        p[n++] = modes->mode[i].re + I * modes->mode[i].im;
        if (modes->mode[i].oscillatory) {
            p[n++] = modes->mode[i].re - I * modes->mode[i].im;
        }
    }
    assert_int_equal(n, 14);
    qsort(p, 14, sizeof p[0], by_mag);
}

static void poles_agree(const ds_vehicle *v, const double c[4])
{
    double complex ours[14], ref[14];
    ds_modes modes;
    library_poles(v, c, ours, &modes);
    independent_poles(v, c, ref);
    for (size_t i = 0; i < 14; i++) {
        double scale = cabs(ref[i]);
        ds_check_abs(creal(ours[i]), creal(ref[i]), TOL_MODES * scale, "Re p[%zu]", i);
        ds_check_abs(cimag(ours[i]), cimag(ref[i]), TOL_MODES * scale, "Im p[%zu]", i);
    }
}

static void modes_equal_the_second_derivation_asymmetric(void **state)
{
    (void)state;
    ds_vehicle v = asymmetric_car();
    const double c[4] = {2410.0, 2630.0, 1870.0, 1990.0};
    poles_agree(&v, c);
}

static void modes_equal_the_second_derivation_thesis_car(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_FULL); /* symmetric: the library solves its two mirror blocks */
    const double c[4] = {2113.62, 2113.62, 2113.62, 2113.62};
    poles_agree(&v, c);
}

/* ---- reductions ---- */

static const ds_mode *find(const ds_modes *m, const char *label)
{
    const ds_mode *md = ds_modes_find(m, label);
    if (md == NULL) {
        fail_msg("no mode labelled %s", label);
    }
    return md;
}

static void mode_equal(const ds_mode *a, const ds_mode *b, const char *what)
{
    ds_check_rel(a->re, b->re, TOL_REDUCTION, "%s Re p", what);
    ds_check_rel(a->im, b->im, TOL_REDUCTION, "%s Im p", what);
}

/* Identical sides, front and rear different, CoG on the centre line: the symmetric half of the full car
 * is the half-pitch car with half the mass and pitch inertia and one corner's spring, wheel and damper
 * per axle. */
static void identical_sides_give_the_half_pitch_bounce_and_pitch(void **state)
{
    (void)state;
    ds_vehicle f;
    ds_vehicle_default(&f, DS_MODEL_FULL);
    f.m = 1530.0;
    f.i_y = 2150.0;
    f.i_x = 610.0;
    f.a = 1.05;
    f.b = 1.45;
    f.t_f = 1.52;
    f.t_r = 1.47;
    f.k_front = 29800.0;
    f.k_rear = 25100.0;
    f.mu_front = 44.0;
    f.mu_rear = 38.5;
    f.c_t = 95.0;
    f.arb_front = 12000.0; /* bars act on roll alone: no effect on bounce and pitch */
    ds_vehicle h;
    ds_vehicle_default(&h, DS_MODEL_HALF_PITCH);
    h.m = 0.5 * f.m;
    h.i_y = 0.5 * f.i_y;
    h.a_1 = f.a;
    h.a_2 = f.b;
    h.k_1 = f.k_front;
    h.k_2 = f.k_rear;
    h.m_1 = f.mu_front;
    h.m_2 = f.mu_rear;
    h.k_t = f.k_t;
    h.c_t = f.c_t;
    const double cf = 2600.0, cr = 2050.0;
    const double c_full[4] = {cf, cf, cr, cr}, c_half[2] = {cf, cr};
    ds_model mf, mh;
    ds_modes sf, sh;
    assert_int_equal(ds_model_build(&mf, &f, NULL), DS_OK);
    assert_int_equal(ds_model_build(&mh, &h, NULL), DS_OK);
    assert_int_equal(ds_modes_compute_linear(&mf, c_full, &sf, NULL), DS_OK);
    assert_int_equal(ds_modes_compute_linear(&mh, c_half, &sh, NULL), DS_OK);
    mode_equal(find(&sf, "bounce"), find(&sh, "bounce"), "bounce");
    mode_equal(find(&sf, "pitch"), find(&sh, "pitch"), "pitch");
}

/* The thesis car on four corners: bounce and pitch are the half-pitch car's, roll the half-roll car's. */
static void thesis_car_reduces_to_both_half_cars(void **state)
{
    (void)state;
    ds_vehicle f, hp, hr;
    ds_vehicle_default(&f, DS_MODEL_FULL);
    ds_vehicle_default(&hp, DS_MODEL_HALF_PITCH);
    ds_vehicle_default(&hr, DS_MODEL_HALF_ROLL);
    ds_model mf, mp, mr;
    assert_int_equal(ds_model_build(&mf, &f, NULL), DS_OK);
    assert_int_equal(ds_model_build(&mp, &hp, NULL), DS_OK);
    assert_int_equal(ds_model_build(&mr, &hr, NULL), DS_OK);
    const double c[4] = {2113.62, 2113.62, 2113.62, 2113.62};
    ds_modes sf, sp, sr;
    assert_int_equal(ds_modes_compute_linear(&mf, c, &sf, NULL), DS_OK);
    assert_int_equal(ds_modes_compute_linear(&mp, c, &sp, NULL), DS_OK);
    assert_int_equal(ds_modes_compute_linear(&mr, c, &sr, NULL), DS_OK);
    mode_equal(find(&sf, "bounce"), find(&sp, "bounce"), "bounce");
    mode_equal(find(&sf, "pitch"), find(&sp, "pitch"), "pitch");
    mode_equal(find(&sf, "roll"), find(&sr, "roll"), "roll");
}

/* Identical axles and sides, with bars in the full car's form: the full car's roll mode is the half-roll
 * car's with half the roll inertia and its --arb equal to each axle's bar. */
static void identical_axles_and_sides_give_the_half_roll_roll(void **state)
{
    (void)state;
    ds_vehicle f;
    ds_vehicle_default(&f, DS_MODEL_FULL);
    f.m = 1480.0;
    f.i_x = 590.0;
    f.i_y = 1900.0;
    f.a = 1.2;
    f.b = 1.3; /* the CoG need not be midway for roll */
    f.t_f = f.t_r = 1.54;
    f.k_front = f.k_rear = 27300.0;
    f.mu_front = f.mu_rear = 40.5;
    f.c_t = 120.0;
    f.arb_front = f.arb_rear = 9100.0;
    ds_vehicle h;
    ds_vehicle_default(&h, DS_MODEL_HALF_ROLL);
    h.m = 0.5 * f.m;
    h.i_x = 0.5 * f.i_x;
    h.b_1 = h.b_2 = 0.5 * f.t_f;
    h.k = f.k_front;
    h.m_1 = h.m_2 = f.mu_front;
    h.k_t = f.k_t;
    h.c_t = f.c_t;
    h.k_r = 0.0;
    h.arb = f.arb_front;
    const double c_full[4] = {2300.0, 2300.0, 2300.0, 2300.0}, c_half[2] = {2300.0, 2300.0};
    ds_model mf, mh;
    ds_modes sf, sh;
    assert_int_equal(ds_model_build(&mf, &f, NULL), DS_OK);
    assert_int_equal(ds_model_build(&mh, &h, NULL), DS_OK);
    assert_int_equal(ds_modes_compute_linear(&mf, c_full, &sf, NULL), DS_OK);
    assert_int_equal(ds_modes_compute_linear(&mh, c_half, &sh, NULL), DS_OK);
    mode_equal(find(&sf, "roll"), find(&sh, "roll"), "roll");
}

/* ---- symmetry and coupling ---- */

static void symmetric_roll_mode_has_no_bounce_or_pitch_share(void **state)
{
    (void)state;
    /* The thesis car (pitch and roll at one frequency) and a symmetric car with distinct axles. */
    ds_vehicle cars[2];
    ds_vehicle_default(&cars[0], DS_MODEL_FULL);
    cars[1] = cars[0];
    cars[1].a = 1.1;
    cars[1].b = 1.4;
    cars[1].k_front = 30100.0;
    cars[1].mu_rear = 37.0;
    cars[1].arb_rear = 5000.0;
    /* With the same damper at every corner the thesis car's pitch and roll coincide exactly: a solver of
     * the whole matrix may return any mix of the two (seen: 25 % roll in 'pitch' without the mirror
     * blocks); distinct axle dampers split them. */
    const double dampers[2][4] = {{2113.62, 2113.62, 2113.62, 2113.62}, {2500.0, 2500.0, 1900.0, 1900.0}};
    for (size_t k = 0; k < 4; k++) {
        ds_model md;
        ds_modes s;
        assert_int_equal(ds_model_build(&md, &cars[k / 2], NULL), DS_OK);
        const double *c = dampers[k % 2];
        assert_int_equal(ds_modes_compute_linear(&md, c, &s, NULL), DS_OK);
        const ds_mode *roll = find(&s, "roll");
        ds_check_abs(roll->energy[0], 0.0, TOL_SHARE, "car %zu roll: bounce share", k);
        ds_check_abs(roll->energy[1], 0.0, TOL_SHARE, "car %zu roll: pitch share", k);
        assert_true(roll->energy[2] > 0.9);
        const ds_mode *bounce = find(&s, "bounce"), *pitch = find(&s, "pitch");
        ds_check_abs(bounce->energy[2], 0.0, TOL_SHARE, "car %zu bounce: roll share", k);
        ds_check_abs(pitch->energy[2], 0.0, TOL_SHARE, "car %zu pitch: roll share", k);
    }
}

/* An asymmetric car couples them: the shares the symmetric car keeps at zero are visible. */
static void asymmetric_car_couples_roll_with_bounce_and_pitch(void **state)
{
    (void)state;
    ds_vehicle v = asymmetric_car();
    ds_model md;
    ds_modes s;
    assert_int_equal(ds_model_build(&md, &v, NULL), DS_OK);
    const double c[4] = {2410.0, 2630.0, 1870.0, 1990.0};
    assert_int_equal(ds_modes_compute_linear(&md, c, &s, NULL), DS_OK);
    const ds_mode *roll = find(&s, "roll");
    assert_true(roll->energy[0] + roll->energy[1] > 1e-4);
    /* every label once, the four wheel modes by axle */
    const char *labels[] = {"bounce", "pitch", "roll", "front_hop", "front_tramp", "rear_hop", "rear_tramp"};
    for (size_t k = 0; k < 7; k++) {
        (void)find(&s, labels[k]);
    }
    const ds_mode *fh = find(&s, "front_hop");
    assert_true(fh->energy[3] + fh->energy[4] > 0.8);
    assert_true(ds_modes_is_wheel_label("front_tramp") && ds_modes_is_wheel_label("tramp_warp"));
}

/* ---- excitations, points, mounts ---- */

/* Roll excitation of a symmetric car drives no bounce or pitch; bounce drives no roll; warp (diagonals)
 * of a car with the CoG midway drives neither bounce nor pitch (to rounding); a single wheel's input is
 * a quarter of the bounce one (linearity, with no delay). */
static void named_excitations_drive_what_they_say(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_FULL);
    const double c[4] = {2113.62, 2113.62, 2113.62, 2113.62};
    const double f[3] = {0.8, 1.1, 9.0};
    ds_model md;
    assert_int_equal(ds_model_build(&md, &v, NULL), DS_OK);
    ds_frf_point pr[3], pb[3], pw[3], p1[3][4];
    ds_model m = md;
    assert_int_equal(ds_model_excite(&m, DS_EXCITE_ROLL, 0, NULL), DS_OK);
    assert_int_equal(ds_frf_compute_linear(&m, c, 0, f, 3, pr, NULL), DS_OK);
    m = md;
    assert_int_equal(ds_model_excite(&m, DS_EXCITE_BOUNCE, 0, NULL), DS_OK);
    assert_int_equal(ds_frf_compute_linear(&m, c, 0, f, 3, pb, NULL), DS_OK);
    m = md;
    assert_int_equal(ds_model_excite(&m, DS_EXCITE_WARP, 0, NULL), DS_OK);
    assert_int_equal(ds_frf_compute_linear(&m, c, 0, f, 3, pw, NULL), DS_OK);
    for (size_t w = 0; w < 4; w++) {
        m = md;
        assert_int_equal(ds_model_excite(&m, DS_EXCITE_WHEEL, w, NULL), DS_OK);
        double sign_sum = 0.0;
        for (size_t k = 0; k < 4; k++) {
            sign_sum += m.sign[k];
        }
        assert_true(sign_sum == 1.0 && m.sign[w] == 1.0);
        ds_frf_point tmp[3];
        assert_int_equal(ds_frf_compute_linear(&m, c, 0, f, 3, tmp, NULL), DS_OK);
        for (size_t i = 0; i < 3; i++) {
            p1[i][w] = tmp[i];
        }
    }
    for (size_t i = 0; i < 3; i++) {
        double roll = cabs(pr[i].q_re[2] + I * pr[i].q_im[2]);
        assert_true(roll > 1e-3);
        ds_check_abs(cabs(pr[i].q_re[0] + I * pr[i].q_im[0]), 0.0, 1e-14, "roll input: bounce at %g Hz", f[i]);
        ds_check_abs(cabs(pr[i].q_re[1] + I * pr[i].q_im[1]), 0.0, 1e-14, "roll input: pitch at %g Hz", f[i]);
        ds_check_abs(cabs(pb[i].q_re[2] + I * pb[i].q_im[2]), 0.0, 1e-14, "bounce input: roll at %g Hz", f[i]);
        ds_check_abs(cabs(pb[i].q_re[1] + I * pb[i].q_im[1]), 0.0, 1e-14, "bounce input: pitch at %g Hz", f[i]);
        ds_check_abs(cabs(pw[i].q_re[0] + I * pw[i].q_im[0]), 0.0, 1e-14, "warp input: bounce at %g Hz", f[i]);
        ds_check_abs(cabs(pw[i].q_re[2] + I * pw[i].q_im[2]), 0.0, 1e-14, "warp input: roll at %g Hz", f[i]);
        for (size_t d = 0; d < 7; d++) {
            double sr = 0.0, si = 0.0;
            for (size_t w = 0; w < 4; w++) {
                sr += p1[i][w].q_re[d];
                si += p1[i][w].q_im[d];
            }
            double scale = fmax(1e-3, cabs(pb[i].q_re[d] + I * pb[i].q_im[d]));
            ds_check_abs(sr, pb[i].q_re[d], 1e-12 * scale, "sum of wheel inputs, coordinate %zu, Re", d);
            ds_check_abs(si, pb[i].q_im[d], 1e-12 * scale, "sum of wheel inputs, coordinate %zu, Im", d);
        }
    }
    /* the road as driven delays the rear by the wheelbase over the speed */
    assert_true(md.delay[0] == 0.0 && md.delay[1] == 0.0);
    ds_check_rel(md.delay[2], (v.a + v.b) / v.speed, 1e-15, "rear delay");
    ds_check_rel(md.delay[3], (v.a + v.b) / v.speed, 1e-15, "rear delay");
    /* anti-phase flips the right wheels */
    assert_true(ds_model_wheel_sign(&md, 1, 1) == -1.0 && ds_model_wheel_sign(&md, 3, 1) == -1.0 &&
                ds_model_wheel_sign(&md, 2, 1) == 1.0);
}

static void excitation_names_and_refusals(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_model full, roll, quarter;
    ds_vehicle_default(&v, DS_MODEL_FULL);
    assert_int_equal(ds_model_build(&full, &v, NULL), DS_OK);
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    assert_int_equal(ds_model_build(&roll, &v, NULL), DS_OK);
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    assert_int_equal(ds_model_build(&quarter, &v, NULL), DS_OK);
    ds_excitation e;
    size_t w;
    assert_int_equal(ds_model_excitation_parse(&full, "rr", &e, &w, NULL), DS_OK);
    assert_true(e == DS_EXCITE_WHEEL && w == 3);
    assert_int_equal(ds_model_excitation_parse(&full, "warp", &e, &w, NULL), DS_OK);
    assert_true(e == DS_EXCITE_WARP);
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_model_excitation_parse(&roll, "pitch", &e, &w, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "half-roll"));
    ds_error_clear(&err);
    assert_int_equal(ds_model_excitation_parse(&full, "heave", &e, &w, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "bounce pitch roll warp fl fr rl rr"));
    ds_error_clear(&err);
    assert_int_equal(ds_model_excitation_parse(&quarter, "roll", &e, &w, &err), DS_EINVAL);
}

static void body_point_is_the_rigid_body_kinematics(void **state)
{
    (void)state;
    ds_vehicle v = asymmetric_car();
    ds_model md;
    assert_int_equal(ds_model_build(&md, &v, NULL), DS_OK);
    /* the body point over each corner is that corner's suspension top: g_c's body part */
    for (size_t c = 0; c < 4; c++) {
        double r[DS_MAX_DOF];
        ds_model_point(&md, md.x_pos[c], md.y_pos[c], r);
        for (size_t i = 0; i < 3; i++) {
            ds_check_abs(r[i], md.g[c][i], 1e-15, "corner %zu, coordinate %zu", c, i);
        }
    }
}

static void mount_names_and_groups(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_model md;
    ds_vehicle_default(&v, DS_MODEL_FULL);
    assert_int_equal(ds_model_build(&md, &v, NULL), DS_OK);
    int sel[DS_MAX_MOUNTS];
    assert_int_equal(ds_model_mount_select(&md, "front", sel), 2);
    assert_true(sel[0] && sel[1] && !sel[2] && !sel[3]);
    assert_int_equal(ds_model_mount_select(&md, "right", sel), 2);
    assert_true(!sel[0] && sel[1] && !sel[2] && sel[3]);
    assert_int_equal(ds_model_mount_select(&md, "rl", sel), 1);
    assert_true(sel[2]);
    assert_int_equal(ds_model_mount_select(&md, "all", sel), 4);
    assert_int_equal(ds_model_mount_select(&md, "middle", sel), 0);
    char names[128];
    ds_model_mount_names(&md, names, sizeof names);
    assert_string_equal(names, "fl fr rl rr front rear left right all");
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    assert_int_equal(ds_model_build(&md, &v, NULL), DS_OK);
    ds_model_mount_names(&md, names, sizeof names);
    assert_string_equal(names, "left right all");
    assert_int_equal(ds_model_mount_select(&md, "front", sel), 0);
}

/* Matching the full car's pitch (or roll) pair for a heavier body is the half car's matching: with identical
 * sides the full car's symmetric half is the half-pitch car, so the spring and damper gains agree; and the
 * matched car's pitch pole is the reference's. */
static void match_on_pitch_and_roll_reduces_to_the_half_cars(void **state)
{
    (void)state;
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 2113.62, NULL), DS_OK);
    const char *modes[2] = {"pitch", "roll"};
    for (size_t k = 0; k < 2; k++) {
        ds_vehicle f, h, ft, ht;
        ds_vehicle_default(&f, DS_MODEL_FULL);
        ds_vehicle_default(&h, k == 0 ? DS_MODEL_HALF_PITCH : DS_MODEL_HALF_ROLL);
        assert_int_equal(ds_match_scale_mass(&f, 1.2, &ft, NULL), DS_OK);
        assert_int_equal(ds_match_scale_mass(&h, 1.2, &ht, NULL), DS_OK);
        ds_match_options o;
        ds_match_options_default(&o);
        o.mode = modes[k];
        ds_match_result rf, rh;
        assert_int_equal(ds_match_compute(&f, &d, &ft, &o, &rf, NULL), DS_OK);
        assert_int_equal(ds_match_compute(&h, &d, &ht, &o, &rh, NULL), DS_OK);
        ds_check_rel(rf.spring_gain, rh.spring_gain, 1e-9, "%s spring gain", modes[k]);
        ds_check_rel(rf.gain, rh.gain, 1e-9, "%s damper gain", modes[k]);
        assert_string_equal(rf.body_label, modes[k]);
        ds_model m;
        ds_modes s;
        assert_int_equal(ds_model_build(&m, &rf.vehicle, NULL), DS_OK);
        ds_damper at[4] = {rf.damper, rf.damper, rf.damper, rf.damper};
        assert_int_equal(ds_modes_compute(&m, at, 4, &s, NULL), DS_OK);
        const ds_mode *p = find(&s, modes[k]);
        ds_check_rel(p->re, rf.target_re, 1e-9, "%s matched Re p", modes[k]);
        ds_check_rel(p->im, rf.target_im, 1e-9, "%s matched Im p", modes[k]);
    }
    ds_vehicle h, ht;
    ds_vehicle_default(&h, DS_MODEL_HALF_ROLL);
    assert_int_equal(ds_match_scale_mass(&h, 1.2, &ht, NULL), DS_OK);
    ds_match_options o;
    ds_match_options_default(&o);
    o.mode = "pitch";
    ds_match_result r;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_match_compute(&h, &d, &ht, &o, &r, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "bounce, roll"));
}

/* ---- parameters and bad input ---- */

static void defaults_are_the_thesis_car_on_four_corners(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_FULL);
    ds_check_rel(v.m, 1757.52, 1e-15, "m");
    ds_check_rel(v.i_x, 1640.0, 1e-15, "ix");
    ds_check_rel(v.i_y, 1640.0, 1e-15, "iy");
    assert_true(v.a == 0.7 && v.b == 0.7 && v.t_f == 1.4 && v.t_r == 1.4 && v.y_cg == 0.0);
    assert_true(v.k_front == 22589.2 && v.k_rear == 22589.2 && v.mu_front == 42.27 && v.k_t == 200000.0);
    assert_true(v.c_t == 0.0 && v.arb_front == 0.0 && v.arb_rear == 0.0);
    double k = 0.0;
    v.k_corner[1] = 30000.0;
    assert_int_equal(ds_vehicle_get(&v, "k-fr", &k, NULL), DS_OK);
    assert_true(k == 30000.0);
    assert_int_equal(ds_vehicle_get(&v, "k-fl", &k, NULL), DS_OK);
    assert_true(k == 22589.2);
    assert_int_equal(ds_vehicle_set(&v, "mu-rear", 39.0, NULL), DS_OK);
    assert_int_equal(ds_vehicle_get(&v, "mu-rr", &k, NULL), DS_OK);
    assert_true(k == 39.0);
    assert_int_equal(ds_vehicle_param_range("y-cg"), 2);
    assert_int_equal(ds_vehicle_param_range("arb-front"), 1);
    assert_int_equal(ds_vehicle_param_range("tf"), 0);
    assert_int_equal(ds_vehicle_param_range("nope"), -1);
}

static void bad_geometry_and_masses_are_refused(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_error err;
    struct {
        const char *name;
        double value;
        const char *param;
    } bad[] = {
        {"y-cg", 0.7, "y_cg"},   {"y-cg", -0.75, "y_cg"}, {"a", 0.0, "a"},         {"b", -0.1, "b"},
        {"m", 0.0, "m"},         {"ix", -5.0, "i_x"},     {"iy", 0.0, "i_y"},      {"tf", 0.0, "t_f"},
        {"k-fl", -1.0, "k_fl"}, {"mu-rr", -1.0, "mu_rr"}, {"arb-rear", -1.0, "arb_rear"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        ds_vehicle_default(&v, DS_MODEL_FULL);
        assert_int_equal(ds_vehicle_set(&v, bad[k].name, bad[k].value, NULL), DS_OK);
        ds_error_clear(&err);
        assert_int_equal(ds_vehicle_check(&v, &err), DS_EINVAL);
        assert_string_equal(err.param, bad[k].param);
    }
    /* the CoG inside the narrower track is accepted */
    ds_vehicle_default(&v, DS_MODEL_FULL);
    v.t_r = 1.2;
    v.y_cg = -0.59;
    assert_int_equal(ds_vehicle_check(&v, NULL), DS_OK);
    v.y_cg = 0.6;
    ds_error_clear(&err);
    assert_int_equal(ds_vehicle_check(&v, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "inside the track"));
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(modes_equal_the_second_derivation_asymmetric),
        cmocka_unit_test(modes_equal_the_second_derivation_thesis_car),
        cmocka_unit_test(identical_sides_give_the_half_pitch_bounce_and_pitch),
        cmocka_unit_test(thesis_car_reduces_to_both_half_cars),
        cmocka_unit_test(identical_axles_and_sides_give_the_half_roll_roll),
        cmocka_unit_test(symmetric_roll_mode_has_no_bounce_or_pitch_share),
        cmocka_unit_test(asymmetric_car_couples_roll_with_bounce_and_pitch),
        cmocka_unit_test(named_excitations_drive_what_they_say),
        cmocka_unit_test(excitation_names_and_refusals),
        cmocka_unit_test(body_point_is_the_rigid_body_kinematics),
        cmocka_unit_test(mount_names_and_groups),
        cmocka_unit_test(match_on_pitch_and_roll_reduces_to_the_half_cars),
        cmocka_unit_test(defaults_are_the_thesis_car_on_four_corners),
        cmocka_unit_test(bad_geometry_and_masses_are_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
