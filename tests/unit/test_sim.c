/* test_sim.c: the exact piecewise-linear simulator against independent truths: the matrix-exponential
 * solution of the linear car (GSL expm of the augmented system), independence of the recording rate for a
 * piecewise-linear curve, convergence of the road representation, the energy balance of the non-linear
 * asymmetric curve, and the symmetry of the half cars.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#include <dampspec/dampspec.h>

#include "ds_check.h"

/* expm of the augmented system is accurate to ~1e-13 relative; the simulator's modal form to ~1e-12. */
#define LINEAR_STEP_RTOL 1e-9
/* A piecewise-linear curve on a step input is exact at any rate; only crossing instants (resolved to
 * 1e-14 of a step) and rounding differ. */
#define RATE_INDEPENDENCE_RTOL 1e-9
/* Quintic Hermite road at 1 kHz for a 20 Hz sweep: error ~ (w h)^6 / 46080 ~ 1e-10 of the amplitude. */
#define SWEEP_ORDER5_RTOL 1e-8
/* Simpson's rule at 100 kHz over the kinks of F v: about 1e-8 of the energy turned over. */
#define ENERGY_RTOL 1e-6

static const double c_ref = 2113.62; /* thesis Table 3.2 [N s/m] */

static void quarter2(ds_model *m)
{
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_error err;
    assert_int_equal(ds_model_build(m, &v, &err), DS_OK);
}

static void knee_curve(ds_damper *d)
{
    ds_damper_side reb = {3000.0, 1200.0, 0.1};
    ds_damper_side com = {1500.0, 600.0, 0.08};
    ds_error err;
    assert_int_equal(ds_damper_knee(d, &reb, &com, &err), DS_OK);
}

static ds_channels *run(const ds_model *m, const ds_damper *d, const ds_road *r, double duration, double rate,
                        unsigned substeps, unsigned order)
{
    ds_damper dd[DS_MAX_MOUNTS] = {*d, *d};
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = duration;
    opt.rate = rate;
    opt.substeps = substeps;
    opt.input_order = order;
    ds_channels *ch = NULL;
    ds_error err;
    ds_status st = ds_simulate(m, dd, m->n_mounts, r, &opt, &ch, &err);
    if (st != DS_OK) {
        print_error("ds_simulate: %s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    return ch;
}

/* Reference: x(t) = expm([[A, B0 a],[0, 0]] t) [x0; 1] with x0 = B1 a (the impulse of the road-rate terms). */
static void expm_step_reference(const ds_model *m, double c, double a, double t, double x[])
{
    double cm[DS_MAX_MOUNTS] = {c, c};
    double A[DS_MAX_STATE][DS_MAX_STATE], B0[DS_MAX_STATE][DS_MAX_WHEELS], B1[DS_MAX_STATE][DS_MAX_WHEELS];
    double b[DS_MAX_STATE];
    ds_model_state_space(m, cm, NULL, A, B0, B1, b);
    size_t n = 2 * m->dof;
    gsl_matrix *Ma = gsl_matrix_calloc(n + 1, n + 1);
    gsl_matrix *E = gsl_matrix_alloc(n + 1, n + 1);
    for (size_t i = 0; i < n; i++) {
        for (size_t k = 0; k < n; k++) {
            gsl_matrix_set(Ma, i, k, A[i][k] * t);
        }
        double f = 0.0;
        for (size_t w = 0; w < m->n_wheels; w++) {
            f += B0[i][w] * a;
        }
        gsl_matrix_set(Ma, i, n, f * t);
    }
    assert_int_equal(gsl_linalg_exponential_ss(Ma, E, GSL_PREC_DOUBLE), 0);
    for (size_t i = 0; i < n; i++) {
        double s = gsl_matrix_get(E, i, n);
        for (size_t k = 0; k < n; k++) {
            double x0 = 0.0;
            for (size_t w = 0; w < m->n_wheels; w++) {
                x0 += B1[k][w] * a;
            }
            s += gsl_matrix_get(E, i, k) * x0;
        }
        x[i] = s;
    }
    gsl_matrix_free(Ma);
    gsl_matrix_free(E);
}

static void check_linear_step_against_expm(ds_model_kind kind)
{
    ds_vehicle v;
    ds_vehicle_default(&v, kind);
    ds_model m;
    ds_error err;
    assert_int_equal(ds_model_build(&m, &v, &err), DS_OK);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, c_ref, &err), DS_OK);
    ds_road r;
    double a = 0.0437;
    assert_int_equal(ds_road_step(&r, a, 0.0, &err), DS_OK);
    ds_channels *ch = run(&m, &d, &r, 3.0, 1000.0, 1, 5);
    const double *t = ds_channels_get(ch, "time");
    const char *q0 = kind == DS_MODEL_QUARTER1 || kind == DS_MODEL_QUARTER2 ? "body_displacement"
                                                                            : "bounce_displacement";
    const double *xs = ds_channels_get(ch, q0);
    assert_non_null(xs);
    for (size_t i = 0; i < ch->n; i += 37) {
        double x[DS_MAX_STATE];
        expm_step_reference(&m, c_ref, a, t[i], x);
        ds_check_weighted(xs[i], x[0], LINEAR_STEP_RTOL, LINEAR_STEP_RTOL * a, "%s body at t = %g",
                          ds_model_kind_name(kind), t[i]);
        if (m.dof > 1) {
            const char *wname = kind == DS_MODEL_QUARTER2 ? "wheel_velocity" : "left_wheel_velocity";
            const double *xu = ds_channels_get(ch, wname);
            size_t iu = kind == DS_MODEL_QUARTER2 ? 1 : 2;
            ds_check_weighted(xu[i], x[m.dof + iu], LINEAR_STEP_RTOL, LINEAR_STEP_RTOL * 1.0,
                              "%s wheel velocity at t = %g", ds_model_kind_name(kind), t[i]);
        }
    }
    ds_channels_free(ch);
}

static void linear_step_matches_matrix_exponential_quarter2(void **state)
{
    (void)state;
    check_linear_step_against_expm(DS_MODEL_QUARTER2);
}

static void linear_step_matches_matrix_exponential_quarter1(void **state)
{
    (void)state;
    check_linear_step_against_expm(DS_MODEL_QUARTER1);
}

static void linear_step_matches_matrix_exponential_half_roll(void **state)
{
    (void)state;
    check_linear_step_against_expm(DS_MODEL_HALF_ROLL);
}

static void knee_step_does_not_depend_on_recording_rate(void **state)
{
    (void)state;
    ds_model m;
    quarter2(&m);
    ds_damper d;
    knee_curve(&d);
    ds_road r;
    ds_error err;
    assert_int_equal(ds_road_step(&r, 0.05, 0.0, &err), DS_OK);
    ds_channels *a = run(&m, &d, &r, 2.0, 1000.0, 1, 5);
    ds_channels *b = run(&m, &d, &r, 2.0, 3000.0, 1, 5);
    const char *names[] = {"body_displacement", "wheel_displacement", "body_acceleration", "damper_force"};
    for (size_t c = 0; c < 4; c++) {
        const double *ya = ds_channels_get(a, names[c]);
        const double *yb = ds_channels_get(b, names[c]);
        double scale = 0.0;
        for (size_t i = 0; i < a->n; i++) {
            scale = fmax(scale, fabs(ya[i]));
        }
        for (size_t i = 0; i < a->n; i++) {
            ds_check_abs(ya[i], yb[3 * i], RATE_INDEPENDENCE_RTOL * scale, "%s at sample %zu", names[c], i);
        }
    }
    ds_channels_free(a);
    ds_channels_free(b);
}

static void knee_step_crosses_breakpoints(void **state)
{
    (void)state;
    ds_model m;
    quarter2(&m);
    ds_damper d;
    knee_curve(&d);
    ds_road r;
    ds_error err;
    assert_int_equal(ds_road_step(&r, 0.05, 0.0, &err), DS_OK);
    ds_damper dd[1] = {d};
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 2.0;
    ds_sim *s = ds_sim_alloc(&m, dd, 1, &r, &opt, &err);
    assert_non_null(s);
    ds_channels *ch = NULL;
    assert_int_equal(ds_sim_run(s, &ch, &err), DS_OK);
    ds_sim_stats st;
    ds_sim_get_stats(s, &st);
    /* A 5 cm step drives the damper well past both knees and through zero several times. */
    assert_true(st.crossings >= 6);
    assert_true(st.regions == 4);
    const double *v = ds_channels_get(ch, "damper_velocity");
    const double *f = ds_channels_get(ch, "damper_force");
    for (size_t i = 0; i < ch->n; i++) {
        ds_check_weighted(f[i], ds_damper_force(&d, v[i]), 1e-12, 1e-9, "force on the curve at %zu", i);
    }
    ds_channels_free(ch);
    ds_sim_free(s);
}

/* Max |a - b| over the common samples of two sweep runs, relative to max |b|. */
static double sweep_error(const ds_channels *a, const ds_channels *b, const char *name)
{
    const double *ya = ds_channels_get(a, name);
    const double *yb = ds_channels_get(b, name);
    double e = 0.0, s = 0.0;
    for (size_t i = 0; i < a->n; i++) {
        e = fmax(e, fabs(ya[i] - yb[i]));
        s = fmax(s, fabs(yb[i]));
    }
    return e / s;
}

static void sweep_road_representation_converges(void **state)
{
    (void)state;
    ds_model m;
    quarter2(&m);
    ds_damper d;
    ds_error err;
    assert_int_equal(ds_damper_linear(&d, c_ref, &err), DS_OK);
    ds_road r;
    /* 10-20 Hz: the hardest part of the thesis's sweep for a 1 kHz recording. */
    assert_int_equal(ds_road_sweep(&r, 10.0, 20.0, 2.0, DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT, 0.01, &err), DS_OK);
    ds_channels *ref = run(&m, &d, &r, 2.0, 1000.0, 16, 5);
    ds_channels *o5 = run(&m, &d, &r, 2.0, 1000.0, 1, 5);
    ds_channels *o3 = run(&m, &d, &r, 2.0, 1000.0, 1, 3);
    ds_channels *o3h = run(&m, &d, &r, 2.0, 1000.0, 2, 3);
    double e5 = sweep_error(o5, ref, "body_acceleration");
    double e3 = sweep_error(o3, ref, "body_acceleration");
    double e3h = sweep_error(o3h, ref, "body_acceleration");
    assert_true(e5 < SWEEP_ORDER5_RTOL);
    /* cubic Hermite: halving the step cuts the error by about 2^4 */
    double ratio = e3 / e3h;
    assert_true(ratio > 10.0 && ratio < 24.0);
    assert_true(e5 < e3);
    ds_channels_free(ref);
    ds_channels_free(o5);
    ds_channels_free(o3);
    ds_channels_free(o3h);
}

/* Simpson's rule on n (odd) samples at spacing h. */
static double simpson(const double y[], size_t n, double h)
{
    double s = y[0] + y[n - 1];
    for (size_t i = 1; i + 1 < n; i++) {
        s += (i % 2 ? 4.0 : 2.0) * y[i];
    }
    return s * h / 3.0;
}

/* Stored energy of the quarter car at sample i: both masses, the spring and the tyre. */
static double stored_energy(const ds_vehicle *v, const ds_channels *ch, size_t i)
{
    double xs = ds_channels_get(ch, "body_displacement")[i];
    double vs = ds_channels_get(ch, "body_velocity")[i];
    double xu = ds_channels_get(ch, "wheel_displacement")[i];
    double vu = ds_channels_get(ch, "wheel_velocity")[i];
    double y = ds_channels_get(ch, "road")[i];
    return 0.5 * v->m_s * vs * vs + 0.5 * v->m_u * vu * vu + 0.5 * v->k_s * (xs - xu) * (xs - xu) +
           0.5 * v->k_t * (xu - y) * (xu - y);
}

/* Work done by the road from t_start on = change of stored energy + damper and tyre dissipation.
 * The window must hold a smooth road (Simpson's rule is not split at road kinks). */
static void check_energy(const ds_road *r, double duration, double t_start)
{
    ds_model m;
    quarter2(&m);
    ds_damper d;
    knee_curve(&d);
    double rate = 100000.0;
    ds_channels *ch = run(&m, &d, r, duration, rate, 1, 5);
    size_t i0 = (size_t)llround(t_start * rate);
    size_t n = (ch->n - i0) % 2 ? ch->n - i0 : ch->n - i0 - 1;
    assert_true(n >= 3);
    const double *yd = ds_channels_get(ch, "road_velocity") + i0;
    const double *vu = ds_channels_get(ch, "wheel_velocity") + i0;
    const double *fd = ds_channels_get(ch, "damper_force") + i0;
    const double *vd = ds_channels_get(ch, "damper_velocity") + i0;
    const double *ft = ds_channels_get(ch, "tyre_force") + i0;
    double *p_road = calloc(n, sizeof *p_road);
    double *p_damp = calloc(n, sizeof *p_damp);
    double *p_tyre = calloc(n, sizeof *p_tyre);
    const ds_vehicle *v = &m.vehicle;
    for (size_t i = 0; i < n; i++) {
        p_road[i] = ft[i] * yd[i];
        p_damp[i] = fd[i] * vd[i];
        double rel = vu[i] - yd[i];
        p_tyre[i] = v->c_t * rel * rel;
    }
    double h = 1.0 / rate;
    double w_road = simpson(p_road, n, h);
    double w_damp = simpson(p_damp, n, h);
    double w_tyre = simpson(p_tyre, n, h);
    double stored = stored_energy(v, ch, i0 + n - 1) - stored_energy(v, ch, i0);
    assert_true(w_damp > 0.0); /* the damper dissipates */
    double turnover = fabs(w_road) + w_damp + w_tyre + fabs(stored);
    ds_check_abs(stored + w_damp + w_tyre - w_road, 0.0, ENERGY_RTOL * turnover,
                 "road work - stored - dissipated (road %g J, damper %g J, tyre %g J, stored %g J)", w_road, w_damp,
                 w_tyre, stored);
    free(p_road);
    free(p_damp);
    free(p_tyre);
    ds_channels_free(ch);
}

static void energy_balances_on_a_ramped_step(void **state)
{
    (void)state;
    ds_road r;
    ds_error err;
    assert_int_equal(ds_road_step(&r, 0.05, 0.02, &err), DS_OK);
    check_energy(&r, 2.0, 0.02); /* after the ramp: the stored energy decays into the dampers */
}

static void energy_balances_on_a_sweep(void **state)
{
    (void)state;
    ds_road r;
    ds_error err;
    assert_int_equal(ds_road_sweep(&r, 0.5, 15.0, 6.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, &err), DS_OK);
    check_energy(&r, 5.9, 0.0); /* inside the sweep, where the road is smooth */
}

/* While the road ramps up, ydot = A / ramp is constant, so the road's work over [0, ramp] is Simpson's rule on
 * F_tyre ydot with the left-hand limits at t = ramp (the sample there already holds ydot = 0): the tyre force
 * and the tyre damping lose the c_t ydot jump at that instant. */
static void energy_balances_while_the_road_ramps(void **state)
{
    (void)state;
    ds_model m;
    quarter2(&m);
    ds_damper d;
    knee_curve(&d);
    ds_road r;
    ds_error err;
    double a = 0.05, ramp = 0.02, rate = 100000.0;
    assert_int_equal(ds_road_step(&r, a, ramp, &err), DS_OK);
    ds_channels *ch = run(&m, &d, &r, 0.1, rate, 1, 5);
    size_t n = (size_t)llround(ramp * rate) + 1; /* samples 0..ramp: an even number of intervals */
    const ds_vehicle *v = &m.vehicle;
    const double *vu = ds_channels_get(ch, "wheel_velocity");
    const double *fd = ds_channels_get(ch, "damper_force");
    const double *vd = ds_channels_get(ch, "damper_velocity");
    const double *ft = ds_channels_get(ch, "tyre_force");
    double *p_road = calloc(n, sizeof *p_road), *p_damp = calloc(n, sizeof *p_damp), *p_tyre = calloc(n, sizeof *p_tyre);
    double yd = a / ramp;
    for (size_t i = 0; i < n; i++) {
        double f_tyre = i + 1 < n ? ft[i] : ft[i] + v->c_t * yd; /* left-hand limit at the ramp's end */
        double rel = vu[i] - yd;
        p_road[i] = f_tyre * yd;
        p_damp[i] = fd[i] * vd[i];
        p_tyre[i] = v->c_t * rel * rel;
    }
    double h = 1.0 / rate;
    double w_road = simpson(p_road, n, h), w_damp = simpson(p_damp, n, h), w_tyre = simpson(p_tyre, n, h);
    double stored = stored_energy(v, ch, n - 1) - stored_energy(v, ch, 0);
    assert_true(w_road > 0.0);
    double turnover = w_road + fabs(w_damp) + w_tyre + fabs(stored);
    ds_check_abs(stored + w_damp + w_tyre - w_road, 0.0, ENERGY_RTOL * turnover,
                 "ramp: road work - stored - dissipated (road %g J, damper %g J, tyre %g J, stored %g J)", w_road, w_damp,
                 w_tyre, stored);
    free(p_road);
    free(p_damp);
    free(p_tyre);
    ds_channels_free(ch);
}

/* The non-linear curve on a sweep: one step per sample against eight, the road represented to 6th order in
 * both, so they agree to the road representation's error plus rounding. */
static void knee_sweep_converges_with_substeps(void **state)
{
    (void)state;
    ds_model m;
    quarter2(&m);
    ds_damper d;
    knee_curve(&d);
    ds_road r;
    ds_error err;
    assert_int_equal(ds_road_sweep(&r, 0.5, 20.0, 20.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, &err), DS_OK);
    ds_channels *a = run(&m, &d, &r, 20.0, 1000.0, 1, 5);
    ds_channels *b = run(&m, &d, &r, 20.0, 1000.0, 8, 5);
    const char *names[] = {"body_displacement", "wheel_displacement", "body_acceleration", "damper_force"};
    for (size_t c = 0; c < 4; c++) {
        double e = sweep_error(a, b, names[c]);
        assert_true(e < SWEEP_ORDER5_RTOL);
    }
    ds_channels_free(a);
    ds_channels_free(b);
}

static void undamped_car_conserves_energy(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    v.c_t = 0.0;
    ds_model m;
    ds_error err;
    assert_int_equal(ds_model_build(&m, &v, &err), DS_OK);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 0.0, &err), DS_OK);
    ds_road r;
    assert_int_equal(ds_road_step(&r, 0.03, 0.0, &err), DS_OK);
    ds_channels *ch = run(&m, &d, &r, 20.0, 500.0, 1, 5);
    const double *xs = ds_channels_get(ch, "body_displacement");
    const double *vs = ds_channels_get(ch, "body_velocity");
    const double *xu = ds_channels_get(ch, "wheel_displacement");
    const double *vu = ds_channels_get(ch, "wheel_velocity");
    double e0 = 0.5 * v.k_t * 0.03 * 0.03; /* the step loads the tyre spring at t = 0+ */
    for (size_t i = 0; i < ch->n; i += 101) {
        double rel_u = xu[i] - 0.03;
        double e = 0.5 * v.m_s * vs[i] * vs[i] + 0.5 * v.m_u * vu[i] * vu[i] +
                   0.5 * v.k_s * (xs[i] - xu[i]) * (xs[i] - xu[i]) + 0.5 * v.k_t * rel_u * rel_u;
        ds_check_rel(e, e0, 1e-10, "energy at sample %zu", i);
    }
    ds_channels_free(ch);
}

static void anti_phase_roll_sweep_leaves_bounce_at_rest(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    ds_model m;
    ds_error err;
    assert_int_equal(ds_model_build(&m, &v, &err), DS_OK);
    ds_damper d; /* linear: an asymmetric curve would couple roll into bounce (F(v) + F(-v) != 0) */
    assert_int_equal(ds_damper_linear(&d, c_ref, &err), DS_OK);
    ds_road r;
    assert_int_equal(ds_road_sweep(&r, 0.5, 5.0, 4.0, DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT, 0.02, &err), DS_OK);
    r.anti_phase = 1;
    ds_channels *ch = run(&m, &d, &r, 4.0, 1000.0, 1, 5);
    const double *x = ds_channels_get(ch, "bounce_displacement");
    const double *phi = ds_channels_get(ch, "roll");
    double xmax = 0.0, phimax = 0.0;
    for (size_t i = 0; i < ch->n; i++) {
        xmax = fmax(xmax, fabs(x[i]));
        phimax = fmax(phimax, fabs(phi[i]));
    }
    assert_true(phimax > 1e-3);
    assert_true(xmax < 1e-12);
    ds_channels_free(ch);
}

static void half_pitch_rear_wheel_sees_the_step_after_the_wheelbase_delay(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_PITCH);
    ds_model m;
    ds_error err;
    assert_int_equal(ds_model_build(&m, &v, &err), DS_OK);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, c_ref, &err), DS_OK);
    ds_road r;
    assert_int_equal(ds_road_step(&r, 0.02, 0.0, &err), DS_OK);
    ds_channels *ch = run(&m, &d, &r, 1.0, 1000.0, 1, 5);
    const double *yr = ds_channels_get(ch, "rear_road");
    const double *t = ds_channels_get(ch, "time");
    double delay = (v.a_1 + v.a_2) / v.speed;
    for (size_t i = 0; i < ch->n; i++) {
        double expect = t[i] >= delay - 1e-12 ? 0.02 : 0.0;
        ds_check_abs(yr[i], expect, 0.0, "rear road at t = %g", t[i]);
    }
    ds_channels_free(ch);
}

static void bad_options_are_named(void **state)
{
    (void)state;
    ds_model m;
    quarter2(&m);
    ds_damper d[1];
    ds_error err;
    assert_int_equal(ds_damper_linear(&d[0], c_ref, &err), DS_OK);
    ds_road r;
    assert_int_equal(ds_road_step(&r, 0.05, 0.0, &err), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.rate = -3.0;
    assert_null(ds_sim_alloc(&m, d, 1, &r, &opt, &err));
    assert_int_equal(err.code, DS_EINVAL);
    assert_string_equal(err.param, "rate");
    ds_sim_options_default(&opt);
    opt.duration = 0.0;
    assert_null(ds_sim_alloc(&m, d, 1, &r, &opt, &err));
    assert_string_equal(err.param, "duration");
    ds_sim_options_default(&opt);
    opt.duration = 1e9;
    assert_null(ds_sim_alloc(&m, d, 1, &r, &opt, &err));
    assert_int_equal(err.code, DS_ETOOBIG);
    ds_sim_options_default(&opt);
    assert_null(ds_sim_alloc(&m, d, 2, &r, &opt, &err));
    assert_int_equal(err.code, DS_EBADLEN);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(linear_step_matches_matrix_exponential_quarter2),
        cmocka_unit_test(linear_step_matches_matrix_exponential_quarter1),
        cmocka_unit_test(linear_step_matches_matrix_exponential_half_roll),
        cmocka_unit_test(knee_step_does_not_depend_on_recording_rate),
        cmocka_unit_test(knee_step_crosses_breakpoints),
        cmocka_unit_test(sweep_road_representation_converges),
        cmocka_unit_test(energy_balances_on_a_ramped_step),
        cmocka_unit_test(energy_balances_on_a_sweep),
        cmocka_unit_test(energy_balances_while_the_road_ramps),
        cmocka_unit_test(knee_sweep_converges_with_substeps),
        cmocka_unit_test(undamped_car_conserves_energy),
        cmocka_unit_test(anti_phase_roll_sweep_leaves_bounce_at_rest),
        cmocka_unit_test(half_pitch_rear_wheel_sees_the_step_after_the_wheelbase_delay),
        cmocka_unit_test(bad_options_are_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
