/* test_model.c: vehicle parameters and model assembly against the thesis's own matrices (eqs. 2.2-2.3,
 * 2.9-2.12), the first-order form against hand-derived entries, and every error path of the checks.
 * SPDX-License-Identifier: MIT */
#include <float.h>
#include <math.h>
#include <string.h>

#include <dampspec/model.h>

#include "ds_check.h"

/* Assembly is sums of at most a few products of the inputs: a few ulp of the largest entry. */
#define TOL_ASSEMBLY (8 * DBL_EPSILON)
/* The state-space form divides by a diagonal mass: one more rounding per entry. */
#define TOL_STATE (16 * DBL_EPSILON)

/* High-entropy, asymmetric half-roll car, so every entry of eqs. 2.10-2.11 is distinct. */
static ds_vehicle asymmetric_roll(void)
{
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    v.m = 903.17;
    v.i_x = 811.3;
    v.m_1 = 41.9;
    v.m_2 = 44.6;
    v.k = 23117.5;
    v.k_t = 187345.0;
    v.c_t = 0.0; /* eq. 2.10 has no tyre damping */
    v.b_1 = 0.731;
    v.b_2 = 0.684;
    v.k_r = 5231.7;
    return v;
}

/* The model of v, which must build. */
static ds_model built(const ds_vehicle *v)
{
    ds_model md;
    assert_int_equal(ds_model_build(&md, v, NULL), DS_OK);
    return md;
}

/* The reference vehicle of kind, built. */
static ds_model built_default(ds_model_kind kind, ds_vehicle *v)
{
    ds_vehicle_default(v, kind);
    return built(v);
}

/* ds_vehicle_check must refuse v (DS_EINVAL), naming param unless it is NULL; the error is returned
 * for further checks. */
static ds_error check_refuses(const ds_vehicle *v, const char *param)
{
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_vehicle_check(v, &err), DS_EINVAL);
    if (param != NULL) {
        assert_string_equal(err.param, param);
    }
    return err;
}

/* The first-order form of ds_model_state_space, every entry preset to SENTINEL so that entries
 * beyond n can be seen untouched. */
#define SENTINEL 12345.0
typedef struct state_form {
    double A[DS_MAX_STATE][DS_MAX_STATE];
    double B0[DS_MAX_STATE][DS_MAX_WHEELS], B1[DS_MAX_STATE][DS_MAX_WHEELS];
    double b[DS_MAX_STATE];
} state_form;

/* with_b = 0 passes b = NULL (no offsets wanted). */
static void state_form_of(const ds_model *md, const double c_mount[], const double f_mount[], int with_b,
                          state_form *sf)
{
    for (size_t i = 0; i < DS_MAX_STATE; i++) {
        for (size_t j = 0; j < DS_MAX_STATE; j++) {
            sf->A[i][j] = SENTINEL;
        }
        for (size_t w = 0; w < DS_MAX_WHEELS; w++) {
            sf->B0[i][w] = SENTINEL;
            sf->B1[i][w] = SENTINEL;
        }
        sf->b[i] = SENTINEL;
    }
    ds_model_state_space(md, c_mount, f_mount, sf->A, sf->B0, sf->B1, with_b ? sf->b : NULL);
}

static void quarter2_default_is_table_3_2(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    assert_int_equal(v.kind, DS_MODEL_QUARTER2);
    ds_check_rel(v.m_s, 439.38, 0.0, "m_s");
    ds_check_rel(v.k_s, 22589.2, 0.0, "k_s");
    ds_check_rel(v.m_u, 42.27, 0.0, "m_u");
    ds_check_rel(v.k_t, 200000.0, 0.0, "k_t");
    ds_check_rel(v.c_t, 352.27, 0.0, "c_t");
    assert_int_equal(ds_vehicle_check(&v, NULL), DS_OK);
}

static void half_car_defaults_are_table_a_1(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    ds_check_rel(v.m, 878.76, 0.0, "m");
    ds_check_rel(v.i_x, 820.0, 0.0, "i_x");
    ds_check_rel(v.m_1, 42.27, 0.0, "m_1");
    ds_check_rel(v.m_2, 42.27, 0.0, "m_2");
    ds_check_rel(v.k, 22589.2, 0.0, "k");
    ds_check_rel(v.b_1, 0.7, 0.0, "b_1");
    ds_check_rel(v.b_2, 0.7, 0.0, "b_2");
    ds_check_rel(v.c_t, 0.0, 0.0, "c_t");
    ds_check_rel(v.k_r, 0.0, 0.0, "k_r");
    ds_vehicle_default(&v, DS_MODEL_HALF_PITCH);
    ds_check_rel(v.i_y, 820.0, 0.0, "i_y");
    ds_check_rel(v.k_1, 22589.2, 0.0, "k_1");
    ds_check_rel(v.k_2, 22589.2, 0.0, "k_2");
    ds_check_rel(v.a_1, 0.7, 0.0, "a_1");
    ds_check_rel(v.a_2, 0.7, 0.0, "a_2");
    ds_check_rel(v.speed, 20.0, 0.0, "speed");
    for (int k = 0; k < DS_MODEL_COUNT; k++) {
        ds_vehicle_default(&v, (ds_model_kind)k);
        assert_int_equal(ds_vehicle_check(&v, NULL), DS_OK);
    }
}

static void quarter2_matrices_are_eqs_2_2_and_2_3(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    v.c_t = 371.9;
    const ds_model md = built(&v);
    assert_int_equal(md.dof, 2);
    assert_int_equal(md.n_wheels, 1);
    assert_int_equal(md.n_mounts, 1);
    assert_int_equal(md.has_tyre, 1);
    const double c_s = 2113.62;
    /* The thesis's matrix form of eqs. 2.2-2.3, written out. */
    const double M[2][2] = {{v.m_s, 0.0}, {0.0, v.m_u}};
    const double C[2][2] = {{c_s, -c_s}, {-c_s, c_s + v.c_t}};
    const double K[2][2] = {{v.k_s, -v.k_s}, {-v.k_s, v.k_s + v.k_t}};
    double C_lin[DS_MAX_DOF][DS_MAX_DOF], Ct_lin[DS_MAX_DOF][DS_MAX_WHEELS];
    ds_model_linear_damping(&md, &c_s, C_lin, Ct_lin);
    for (size_t i = 0; i < 2; i++) {
        for (size_t j = 0; j < 2; j++) {
            ds_check_rel(md.M[i][j], M[i][j], TOL_ASSEMBLY, "M[%zu][%zu]", i, j);
            ds_check_rel(md.K[i][j], K[i][j], TOL_ASSEMBLY, "K[%zu][%zu]", i, j);
            ds_check_rel(C_lin[i][j], C[i][j], TOL_ASSEMBLY, "C[%zu][%zu]", i, j);
        }
    }
    /* F = [0; k_t y + c_t ydot]. */
    ds_check_rel(md.Kt[0][0], 0.0, 0.0, "Kt body");
    ds_check_rel(md.Kt[1][0], v.k_t, 0.0, "Kt wheel");
    ds_check_rel(Ct_lin[0][0], 0.0, 0.0, "Ct body");
    ds_check_rel(Ct_lin[1][0], v.c_t, 0.0, "Ct wheel");
    assert_int_equal(md.wheel_dof[0], 1);
    ds_check_rel(md.k_tyre[0], v.k_t, 0.0, "k_tyre");
    ds_check_rel(md.c_tyre[0], v.c_t, 0.0, "c_tyre");
    ds_check_rel(md.g[0][0], 1.0, 0.0, "g body");
    ds_check_rel(md.g[0][1], -1.0, 0.0, "g wheel");
    ds_check_rel(md.gy[0][0], 0.0, 0.0, "gy");
    assert_string_equal(md.coord[0], "body");
    assert_string_equal(md.coord[1], "wheel");
    assert_string_equal(md.mount[0], "");
    assert_string_equal(md.wheel[0], "");
}

static void quarter1_damper_stands_on_the_road(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER1);
    v.m_s = 417.3;
    v.k_s = 21873.4;
    const ds_model md = built(&v);
    assert_int_equal(md.dof, 1);
    assert_int_equal(md.has_tyre, 0);
    ds_check_rel(md.M[0][0], v.m_s, 0.0, "m");
    ds_check_rel(md.K[0][0], v.k_s, 0.0, "k");
    ds_check_rel(md.C[0][0], 0.0, 0.0, "C");
    ds_check_rel(md.Kt[0][0], v.k_s, 0.0, "Kt");
    ds_check_rel(md.g[0][0], 1.0, 0.0, "g");
    ds_check_rel(md.gy[0][0], -1.0, 0.0, "gy");
    /* Eq. 2.1: m xddot + c xdot + k x = k y + c ydot. */
    const double c = 1791.3;
    double C_lin[DS_MAX_DOF][DS_MAX_DOF], Ct_lin[DS_MAX_DOF][DS_MAX_WHEELS];
    ds_model_linear_damping(&md, &c, C_lin, Ct_lin);
    ds_check_rel(C_lin[0][0], c, 0.0, "C_lin");
    ds_check_rel(Ct_lin[0][0], c, 0.0, "Ct_lin");
}

static void half_roll_matrices_are_eqs_2_9_to_2_12(void **state)
{
    (void)state;
    ds_vehicle v = asymmetric_roll();
    const ds_model md = built(&v);
    const double c = 1873.4, k = v.k, b1 = v.b_1, b2 = v.b_2, kt = v.k_t, kR = v.k_r;
    const double M[4][4] = {{v.m, 0, 0, 0}, {0, v.i_x, 0, 0}, {0, 0, v.m_1, 0}, {0, 0, 0, v.m_2}};
    /* Eq. 2.10. */
    const double C[4][4] = {{2 * c, c * b1 - c * b2, -c, -c},
                            {c * b1 - c * b2, c * b1 * b1 + c * b2 * b2, -c * b1, c * b2},
                            {-c, -c * b1, c, 0},
                            {-c, c * b2, 0, c}};
    /* Eq. 2.11 (k_R already in it). */
    const double K[4][4] = {{2 * k, k * b1 - k * b2, -k, -k},
                            {k * b1 - k * b2, k * b1 * b1 + k * b2 * b2 + kR, -k * b1, k * b2},
                            {-k, -k * b1, k + kt, 0},
                            {-k, k * b2, 0, k + kt}};
    const double c_mount[2] = {c, c};
    double C_lin[DS_MAX_DOF][DS_MAX_DOF], Ct_lin[DS_MAX_DOF][DS_MAX_WHEELS];
    ds_model_linear_damping(&md, c_mount, C_lin, Ct_lin);
    for (size_t i = 0; i < 4; i++) {
        for (size_t j = 0; j < 4; j++) {
            const double cs = fabs(C[0][0]) + fabs(C[1][1]);
            const double ks = fabs(K[0][0]) + fabs(K[1][1]) + kt;
            ds_check_rel(md.M[i][j], M[i][j], 0.0, "M[%zu][%zu]", i, j);
            ds_check_weighted(C_lin[i][j], C[i][j], TOL_ASSEMBLY, TOL_ASSEMBLY * cs, "C[%zu][%zu]", i, j);
            ds_check_weighted(md.K[i][j], K[i][j], TOL_ASSEMBLY, TOL_ASSEMBLY * ks, "K[%zu][%zu]", i, j);
        }
        for (size_t w = 0; w < 2; w++) {
            /* Eq. 2.12-2.13: F Y puts k_t y_w on the wheel rows only. */
            ds_check_rel(md.Kt[i][w], (i == 2 + w) ? kt : 0.0, 0.0, "Kt[%zu][%zu]", i, w);
            ds_check_rel(Ct_lin[i][w], 0.0, 0.0, "Ct[%zu][%zu]", i, w);
        }
    }
    assert_int_equal(md.wheel_dof[0], 2);
    assert_int_equal(md.wheel_dof[1], 3);
    assert_int_equal(md.angular[1], 1);
    assert_int_equal(md.angular[0], 0);
    assert_string_equal(md.coord[1], "roll");
    assert_string_equal(md.coord[2], "left_wheel");
    assert_string_equal(md.mount[0], "left");
    assert_string_equal(md.wheel[1], "right");
    ds_check_rel(md.delay[0], 0.0, 0.0, "delay left");
    ds_check_rel(md.delay[1], 0.0, 0.0, "delay right");
}

static void half_roll_tyre_damping_sits_on_the_wheels(void **state)
{
    (void)state;
    ds_vehicle v = asymmetric_roll();
    v.c_t = 291.7;
    const ds_model md = built(&v);
    for (size_t i = 0; i < 4; i++) {
        for (size_t j = 0; j < 4; j++) {
            double expect = (i == j && i >= 2) ? v.c_t : 0.0;
            ds_check_rel(md.C[i][j], expect, 0.0, "C[%zu][%zu]", i, j);
        }
    }
    ds_check_rel(md.Ct[2][0], v.c_t, 0.0, "Ct left");
    ds_check_rel(md.Ct[3][1], v.c_t, 0.0, "Ct right");
    ds_check_rel(md.Ct[3][0], 0.0, 0.0, "Ct cross");
}

static void half_pitch_matrices_follow_the_nose_down_convention(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_PITCH);
    v.m = 871.3;
    v.i_y = 1132.8;
    v.m_1 = 43.1;
    v.m_2 = 39.7;
    v.k_1 = 21345.6;
    v.k_2 = 25432.1;
    v.a_1 = 1.173;
    v.a_2 = 1.427;
    v.speed = 23.7;
    const ds_model md = built(&v);
    const double a1 = v.a_1, a2 = v.a_2, k1 = v.k_1, k2 = v.k_2, kt = v.k_t;
    /* Front deflection x - a_1 theta - x_1, rear x + a_2 theta - x_2: energy
     * 1/2 k_1 (x - a_1 theta - x_1)^2 + 1/2 k_2 (x + a_2 theta - x_2)^2, Hessian written out. */
    const double K[4][4] = {{k1 + k2, -k1 * a1 + k2 * a2, -k1, -k2},
                            {-k1 * a1 + k2 * a2, k1 * a1 * a1 + k2 * a2 * a2, k1 * a1, -k2 * a2},
                            {-k1, k1 * a1, k1 + kt, 0},
                            {-k2, -k2 * a2, 0, k2 + kt}};
    for (size_t i = 0; i < 4; i++) {
        for (size_t j = 0; j < 4; j++) {
            ds_check_weighted(md.K[i][j], K[i][j], TOL_ASSEMBLY, TOL_ASSEMBLY * (k1 + k2 + kt), "K[%zu][%zu]", i, j);
        }
    }
    ds_check_rel(md.M[1][1], v.i_y, 0.0, "I_y");
    ds_check_rel(md.delay[0], 0.0, 0.0, "front delay");
    ds_check_rel(md.delay[1], (a1 + a2) / v.speed, TOL_ASSEMBLY, "rear delay = wheelbase / speed");
    ds_check_rel(md.g[0][1], -a1, 0.0, "front damper pitch lever");
    ds_check_rel(md.g[1][1], a2, 0.0, "rear damper pitch lever");
    assert_string_equal(md.coord[1], "pitch");
    assert_string_equal(md.coord[3], "rear_wheel");
    assert_string_equal(md.mount[0], "front");
    assert_string_equal(md.wheel[1], "rear");
}

static void state_space_of_quarter2_matches_hand_derivation(void **state)
{
    (void)state;
    ds_vehicle v;
    const ds_model md = built_default(DS_MODEL_QUARTER2, &v);
    const double c = 2113.62, f0 = 37.9;
    /* Sentinels: rows and columns beyond n = 4 must stay untouched. */
    state_form sf;
    state_form_of(&md, &c, &f0, 1, &sf);
    const double(*A)[DS_MAX_STATE] = sf.A, (*B0)[DS_MAX_WHEELS] = sf.B0, (*B1)[DS_MAX_WHEELS] = sf.B1;
    const double *b = sf.b;
    const double ms = v.m_s, mu = v.m_u, ks = v.k_s, kt = v.k_t, ct = v.c_t;
    /* From m_s xs'' = -k_s (xs - xu) - c (xs' - xu') - f0, m_u xu'' = k_s (xs - xu) + c (xs' - xu') + f0
     * - k_t (xu - y) - c_t (xu' - y'). */
    const double Aref[4][4] = {{0, 0, 1, 0},
                               {0, 0, 0, 1},
                               {-ks / ms, ks / ms, -c / ms, c / ms},
                               {ks / mu, -(ks + kt) / mu, c / mu, -(c + ct) / mu}};
    for (size_t i = 0; i < 4; i++) {
        for (size_t j = 0; j < 4; j++) {
            ds_check_rel(A[i][j], Aref[i][j], TOL_STATE, "A[%zu][%zu]", i, j);
        }
    }
    ds_check_rel(B0[2][0], 0.0, 0.0, "B0 body");
    ds_check_rel(B0[3][0], kt / mu, TOL_STATE, "B0 wheel");
    ds_check_rel(B1[3][0], ct / mu, TOL_STATE, "B1 wheel");
    ds_check_rel(B0[0][0], 0.0, 0.0, "B0 position row");
    ds_check_rel(b[2], -f0 / ms, TOL_STATE, "b body");
    ds_check_rel(b[3], f0 / mu, TOL_STATE, "b wheel");
    ds_check_rel(b[0], 0.0, 0.0, "b position row");
    ds_check_rel(A[4][0], SENTINEL, 0.0, "row beyond n untouched");
    ds_check_rel(A[0][4], SENTINEL, 0.0, "column beyond n untouched");
    ds_check_rel(b[4], SENTINEL, 0.0, "b beyond n untouched");
}

static void state_space_of_quarter1_feeds_the_damper_the_road_rate(void **state)
{
    (void)state;
    ds_vehicle v;
    const ds_model md = built_default(DS_MODEL_QUARTER1, &v);
    const double c = 1537.9;
    state_form sf;
    state_form_of(&md, &c, NULL, 0, &sf);
    const double(*A)[DS_MAX_STATE] = sf.A, (*B0)[DS_MAX_WHEELS] = sf.B0, (*B1)[DS_MAX_WHEELS] = sf.B1;
    ds_check_rel(A[0][1], 1.0, 0.0, "identity");
    ds_check_rel(A[1][0], -v.k_s / v.m_s, TOL_STATE, "-k/m");
    ds_check_rel(A[1][1], -c / v.m_s, TOL_STATE, "-c/m");
    ds_check_rel(B0[1][0], v.k_s / v.m_s, TOL_STATE, "k/m");
    ds_check_rel(B1[1][0], c / v.m_s, TOL_STATE, "c/m");
}

/* Residual check on the asymmetric half-roll car: M (A x)_lower must equal -K q - C_lin qdot for any
 * state, and M B1 = Ct_lin, M b = -sum g f. */
static void state_space_of_half_roll_satisfies_the_equations_of_motion(void **state)
{
    (void)state;
    ds_vehicle v = asymmetric_roll();
    v.c_t = 213.4;
    const ds_model md = built(&v);
    const double c_mount[2] = {1711.2, 2389.5};
    const double f_mount[2] = {-41.3, 77.9};
    state_form sf;
    state_form_of(&md, c_mount, f_mount, 1, &sf);
    const double(*A)[DS_MAX_STATE] = sf.A, (*B0)[DS_MAX_WHEELS] = sf.B0, (*B1)[DS_MAX_WHEELS] = sf.B1;
    const double *b = sf.b;
    double C_lin[DS_MAX_DOF][DS_MAX_DOF], Ct_lin[DS_MAX_DOF][DS_MAX_WHEELS];
    ds_model_linear_damping(&md, c_mount, C_lin, Ct_lin);
    const double x[8] = {0.0113, -0.0271, 0.0057, -0.0033, 0.137, 0.251, -0.489, 0.612};
    for (size_t i = 0; i < 4; i++) {
        double lhs = 0.0, rhs = 0.0, scale = 0.0;
        for (size_t j = 0; j < 8; j++) {
            lhs += md.M[i][i] * A[4 + i][j] * x[j];
        }
        for (size_t j = 0; j < 4; j++) {
            rhs -= md.K[i][j] * x[j] + C_lin[i][j] * x[4 + j];
            scale += fabs(md.K[i][j] * x[j]) + fabs(C_lin[i][j] * x[4 + j]);
        }
        ds_check_abs(lhs, rhs, TOL_STATE * scale, "equation %zu", i);
        for (size_t w = 0; w < 2; w++) {
            ds_check_rel(md.M[i][i] * B1[4 + i][w], Ct_lin[i][w], TOL_STATE, "B1[%zu][%zu]", i, w);
            ds_check_rel(md.M[i][i] * B0[4 + i][w], md.Kt[i][w], TOL_STATE, "B0[%zu][%zu]", i, w);
        }
        double fb = -(md.g[0][i] * f_mount[0] + md.g[1][i] * f_mount[1]);
        ds_check_weighted(md.M[i][i] * b[4 + i], fb, TOL_STATE, TOL_STATE * 100.0, "b[%zu]", i);
    }
}

static void set_and_get_round_trip_every_name(void **state)
{
    (void)state;
    const char *names[] = {"ms", "mu", "ks", "kt", "ct", "m",  "ix", "iy", "m1",   "m2",
                           "k",  "k1", "k2", "b1", "b2", "kr", "a1", "a2", "speed"};
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        double x = 1.5 + 0.37 * (double)i, got = 0.0;
        assert_int_equal(ds_vehicle_set(&v, names[i], x, NULL), DS_OK);
        assert_int_equal(ds_vehicle_get(&v, names[i], &got, NULL), DS_OK);
        ds_check_rel(got, x, 0.0, "%s", names[i]);
        assert_true(strlen(ds_vehicle_param_unit(names[i])) > 0);
    }
    ds_check_rel(v.m_s, 1.5, 0.0, "ms lands in m_s");
    ds_check_rel(v.speed, 1.5 + 0.37 * 18, 0.0, "speed lands in speed");
    /* The thesis-notation field names are accepted too. */
    assert_int_equal(ds_vehicle_set(&v, "k_s", 23456.7, NULL), DS_OK);
    ds_check_rel(v.k_s, 23456.7, 0.0, "k_s by field name");
    assert_string_equal(ds_vehicle_param_unit("ks"), "N/m");
    assert_string_equal(ds_vehicle_param_unit("ix"), "kg m^2");
    assert_string_equal(ds_vehicle_param_unit("nonsense"), "");
}

static void unknown_parameter_name_is_named_in_the_error(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_vehicle before = v;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_vehicle_set(&v, "kss", 1.0, &err), DS_EINVAL);
    assert_string_equal(err.param, "kss");
    assert_non_null(strstr(err.msg, "kss"));
    assert_memory_equal(&v, &before, sizeof v);
    double x = 0.0;
    ds_error_clear(&err);
    assert_int_equal(ds_vehicle_get(&v, "wheelbase", &x, &err), DS_EINVAL);
    assert_string_equal(err.param, "wheelbase");
}

static void check_rejects_each_bad_parameter_naming_it(void **state)
{
    (void)state;
    for (int kind = 0; kind < DS_MODEL_COUNT; kind++) {
        const char *names[32];
        size_t n = ds_vehicle_param_names((ds_model_kind)kind, names, 32);
        assert_true(n >= 2 && n <= 32);
        for (size_t i = 0; i < n; i++) {
            ds_vehicle v;
            ds_vehicle_default(&v, (ds_model_kind)kind);
            assert_int_equal(ds_vehicle_set(&v, names[i], -5.0, NULL), DS_OK);
            const ds_error err = check_refuses(&v, NULL);
            assert_true(err.has_value);
            ds_check_rel(err.value, -5.0, 0.0, "value of %s", names[i]);
            assert_non_null(strstr(err.msg, "-5"));
            assert_non_null(strstr(err.msg, ds_vehicle_param_unit(names[i])));
            /* The field name, e.g. "m_s" for "ms", both in param and at the start of the message. */
            assert_int_equal(strncmp(err.msg, err.param, strlen(err.param)), 0);
            double got = 0.0;
            assert_int_equal(ds_vehicle_get(&v, err.param, &got, NULL), DS_OK);
            ds_check_rel(got, -5.0, 0.0, "param %s names %s", err.param, names[i]);
            /* model_build refuses too and leaves the model as it was. */
            ds_model md;
            memset(&md, 0x5a, sizeof md);
            ds_model copy = md;
            assert_int_equal(ds_model_build(&md, &v, NULL), DS_EINVAL);
            assert_memory_equal(&md, &copy, sizeof md);
        }
    }
}

static void check_message_reads_like_the_house_example(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    v.m_s = -5.0;
    const ds_error err = check_refuses(&v, "m_s");
    assert_string_equal(err.msg, "m_s = -5 kg: must be > 0");
}

static void check_accepts_zero_damping_and_bar_but_not_zero_mass(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    v.c_t = 0.0;
    v.k_r = 0.0;
    assert_int_equal(ds_vehicle_check(&v, NULL), DS_OK);
    v.m_1 = 0.0;
    check_refuses(&v, "m_1");
    v.m_1 = 42.27;
    v.k_r = NAN;
    check_refuses(&v, "k_r");
    v.k_r = 0.0;
    v.b_2 = INFINITY;
    check_refuses(&v, "b_2");
}

static void check_ignores_fields_the_kind_does_not_read(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER1);
    v.m_u = -1.0; /* quarter1 has no wheel */
    v.speed = 0.0;
    assert_int_equal(ds_vehicle_check(&v, NULL), DS_OK);
}

static void check_rejects_an_unknown_kind(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    v.kind = DS_MODEL_COUNT;
    check_refuses(&v, "kind");
    assert_int_equal(ds_vehicle_check(NULL, NULL), DS_EINVAL);
}

static void kind_names_round_trip_and_bad_text_is_named(void **state)
{
    (void)state;
    for (int k = 0; k < DS_MODEL_COUNT; k++) {
        ds_model_kind got = DS_MODEL_COUNT;
        assert_int_equal(ds_model_kind_parse(ds_model_kind_name((ds_model_kind)k), &got, NULL), DS_OK);
        assert_int_equal(got, k);
    }
    assert_string_equal(ds_model_kind_name(DS_MODEL_HALF_PITCH), "half-pitch");
    ds_model_kind kind = DS_MODEL_QUARTER1;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_model_kind_parse("half_roll", &kind, &err), DS_EINVAL);
    assert_int_equal(kind, DS_MODEL_QUARTER1);
    assert_non_null(strstr(err.msg, "half_roll"));
    assert_non_null(strstr(err.msg, "half-roll"));
}

static void param_names_are_listed_per_kind_and_respect_cap(void **state)
{
    (void)state;
    const char *names[3] = {NULL, NULL, "untouched"};
    assert_int_equal(ds_vehicle_param_names(DS_MODEL_QUARTER2, names, 2), 5);
    assert_string_equal(names[0], "ms");
    assert_string_equal(names[1], "mu");
    assert_string_equal(names[2], "untouched");
    assert_int_equal(ds_vehicle_param_names(DS_MODEL_QUARTER1, NULL, 0), 2);
    assert_int_equal(ds_vehicle_param_names(DS_MODEL_HALF_ROLL, NULL, 0), 11);
    assert_int_equal(ds_vehicle_param_names(DS_MODEL_FULL, NULL, 0), 25);
    assert_int_equal(ds_vehicle_param_names(DS_MODEL_HALF_PITCH, NULL, 0), 11);
    assert_int_equal(ds_vehicle_param_names(DS_MODEL_COUNT, NULL, 0), 0);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(quarter2_default_is_table_3_2),
        cmocka_unit_test(half_car_defaults_are_table_a_1),
        cmocka_unit_test(quarter2_matrices_are_eqs_2_2_and_2_3),
        cmocka_unit_test(quarter1_damper_stands_on_the_road),
        cmocka_unit_test(half_roll_matrices_are_eqs_2_9_to_2_12),
        cmocka_unit_test(half_roll_tyre_damping_sits_on_the_wheels),
        cmocka_unit_test(half_pitch_matrices_follow_the_nose_down_convention),
        cmocka_unit_test(state_space_of_quarter2_matches_hand_derivation),
        cmocka_unit_test(state_space_of_quarter1_feeds_the_damper_the_road_rate),
        cmocka_unit_test(state_space_of_half_roll_satisfies_the_equations_of_motion),
        cmocka_unit_test(set_and_get_round_trip_every_name),
        cmocka_unit_test(unknown_parameter_name_is_named_in_the_error),
        cmocka_unit_test(check_rejects_each_bad_parameter_naming_it),
        cmocka_unit_test(check_message_reads_like_the_house_example),
        cmocka_unit_test(check_accepts_zero_damping_and_bar_but_not_zero_mass),
        cmocka_unit_test(check_ignores_fields_the_kind_does_not_read),
        cmocka_unit_test(check_rejects_an_unknown_kind),
        cmocka_unit_test(kind_names_round_trip_and_bad_text_is_named),
        cmocka_unit_test(param_names_are_listed_per_kind_and_respect_cap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
