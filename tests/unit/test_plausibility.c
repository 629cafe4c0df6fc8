/* test_plausibility.c: the implausible-input warnings (plausibility.h): none on the thesis's reference
 * cars of every model; each unit slip raises its own warning, and the value it reports equals a closed
 * form (1-DoF omega_n = sqrt(k/m), zeta = c / (2 sqrt(k m)); the constant-velocity sweep's start
 * amplitude V / (2 pi f0)); limits are inclusive.
 * SPDX-License-Identifier: MIT */
#include "ds_check.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dampspec/dampspec.h>

/* Eigenvalues of a 2x2 companion system: a few ulps of omega_n. */
#define TOL_MODE 1e-12
#define PI 3.14159265358979323846

static void check_ok(ds_status st, const ds_error *err)
{
    if (st != DS_OK) {
        fprintf(stderr, "unexpected failure: %s (%s)\n", err->msg, ds_status_str(st));
    }
    assert_int_equal(st, DS_OK);
}

/* Warnings of the car of kind with the parameters name[k] = value[k], damper d at every mount, road r. */
static ds_warnings check(ds_model_kind kind, const char *name, double value, const ds_damper *d, const ds_road *r)
{
    ds_vehicle v;
    ds_vehicle_default(&v, kind);
    ds_error err;
    ds_error_clear(&err);
    if (name != NULL) {
        check_ok(ds_vehicle_set(&v, name, value, &err), &err);
    }
    ds_model m;
    check_ok(ds_model_build(&m, &v, &err), &err);
    ds_damper dampers[DS_MAX_MOUNTS];
    for (size_t j = 0; j < m.n_mounts; j++) {
        dampers[j] = *d;
    }
    ds_warnings w;
    check_ok(ds_plausibility_check(&m, dampers, m.n_mounts, r, &w, &err), &err);
    return w;
}

static ds_damper linear(double c)
{
    ds_damper d;
    ds_error err;
    check_ok(ds_damper_linear(&d, c, &err), &err);
    return d;
}

static const ds_warning *only(const ds_warnings *w, const char *code)
{
    for (size_t k = 0; k < w->n; k++) {
        fprintf(stderr, "  warning %s: %s\n", w->w[k].code, w->w[k].msg);
    }
    assert_int_equal(w->n, 1);
    assert_string_equal(w->w[0].code, code);
    return &w->w[0];
}

static void test_reference_cars_raise_none(void **state)
{
    (void)state;
    const ds_damper d = linear(2113.62);
    ds_road step;
    ds_error err;
    check_ok(ds_road_step(&step, 0.05, 0.0, &err), &err);
    for (int k = 0; k < DS_MODEL_COUNT; k++) {
        const ds_warnings w = check((ds_model_kind)k, NULL, 0.0, &d, &step);
        if (w.n != 0) {
            fprintf(stderr, "%s: %s\n", ds_model_kind_name((ds_model_kind)k), w.w[0].msg);
        }
        assert_int_equal(w.n, 0);
    }
    /* The thesis's knee curve (knees at 0.1 m/s) is plausible too. */
    ds_damper knee;
    const ds_damper_side reb = {3000, 1200, 0.1}, comp = {1500, 600, 0.1};
    check_ok(ds_damper_knee(&knee, &reb, &comp, &err), &err);
    assert_int_equal(check(DS_MODEL_QUARTER2, NULL, 0.0, &knee, NULL).n, 0);
}

/* A spring rate 100 times too large: the 1-DoF body frequency is sqrt(k/m) / (2 pi), ten times the
 * reference's 1.14 Hz (the damper ten times stiffer too, so that zeta stays the reference's). */
static void test_body_frequency(void **state)
{
    (void)state;
    const double m_s = 439.38, k = 100.0 * 22589.2;
    const ds_damper d = linear(10.0 * 2113.62);
    const ds_warnings w = check(DS_MODEL_QUARTER1, "ks", k, &d, NULL);
    const ds_warning *x = only(&w, "body_f_n");
    ds_check_rel(x->value, sqrt(k / m_s) / (2.0 * PI), TOL_MODE, "body f_n");
    assert_non_null(strstr(x->msg, "N/m"));
}

/* Damping typed in N s/mm: zeta = c / (2 sqrt(k m)) of the 1-DoF car. */
static void test_body_zeta(void **state)
{
    (void)state;
    const double m_s = 439.38, k = 22589.2, c = 2.11362;
    const ds_damper d = linear(c);
    const ds_warnings w = check(DS_MODEL_QUARTER1, NULL, 0.0, &d, NULL);
    const ds_warning *x = only(&w, "body_zeta");
    ds_check_rel(x->value, c / (2.0 * sqrt(k * m_s)), TOL_MODE, "body zeta");
    assert_non_null(strstr(x->msg, "N s/mm"));
}

/* A spring rate typed in N/mm makes the body over-damped: no oscillatory body mode is left. */
static void test_body_over_damped(void **state)
{
    (void)state;
    const ds_damper d = linear(2113.62);
    const ds_warnings w = check(DS_MODEL_QUARTER2, "ks", 22.5892, &d, NULL);
    only(&w, "body_over_damped");
}

/* A tyre rate typed in N/mm: the wheel-hop pair turns real and the car rides on its soft tyre as one
 * mass, at about sqrt(k_t / (m_s + m_u)) / (2 pi) = 0.10 Hz: that mode is the body's, and implausible. */
static void test_soft_tyre(void **state)
{
    (void)state;
    const ds_damper d = linear(2113.62);
    const ds_warnings w = check(DS_MODEL_QUARTER2, "kt", 200.0, &d, NULL);
    const ds_warning *x = only(&w, "body_f_n");
    assert_string_equal(x->param, "body_and_wheel_on_tyre");
    assert_true(x->value < 0.5);
}

/* A heavy unsprung mass with a soft tyre puts the wheel hop below 5 Hz while the body stays plausible:
 * quarter2 undamped wheel frequency about sqrt((k_s + k_t) / m_u) / (2 pi). */
static void test_wheel_frequency(void **state)
{
    (void)state;
    const ds_damper d = linear(2113.62);
    const ds_warnings w = check(DS_MODEL_QUARTER2, "mu", 400.0, &d, NULL);
    int found = 0;
    for (size_t k = 0; k < w.n; k++) {
        fprintf(stderr, "  %s\n", w.w[k].msg);
        found |= strcmp(w.w[k].code, "wheel_f_n") == 0;
    }
    assert_true(found);
}

static void test_knees(void **state)
{
    (void)state;
    ds_error err;
    ds_damper d;
    const ds_damper_side mm = {3000, 1200, 100.0}, ok = {1500, 600, 0.1}, tiny = {1500, 600, 0.0005};
    check_ok(ds_damper_knee(&d, &mm, &ok, &err), &err);
    ds_warnings w = check(DS_MODEL_QUARTER2, NULL, 0.0, &d, NULL);
    const ds_warning *x = only(&w, "knee");
    assert_int_equal(x->value, 100.0);
    assert_non_null(strstr(x->msg, "rebound"));
    assert_non_null(strstr(x->msg, "mm/s"));
    check_ok(ds_damper_knee(&d, &ok, &tiny, &err), &err);
    w = check(DS_MODEL_QUARTER2, NULL, 0.0, &d, NULL);
    x = only(&w, "knee");
    assert_non_null(strstr(x->msg, "compression"));
    /* The limits themselves are plausible. */
    const ds_damper_side hi = {3000, 1200, DS_PLAUSIBLE_KNEE_MAX}, lo = {1500, 600, DS_PLAUSIBLE_KNEE_MIN};
    check_ok(ds_damper_knee(&d, &hi, &lo, &err), &err);
    assert_int_equal(check(DS_MODEL_QUARTER2, NULL, 0.0, &d, NULL).n, 0);
}

static void test_step(void **state)
{
    (void)state;
    ds_error err;
    ds_road r;
    const ds_damper d = linear(2113.62);
    check_ok(ds_road_step(&r, -0.5, 0.0, &err), &err);
    ds_warnings w = check(DS_MODEL_QUARTER2, NULL, 0.0, &d, &r);
    assert_int_equal(only(&w, "step")->value, -0.5);
    check_ok(ds_road_step(&r, DS_PLAUSIBLE_STEP_MAX, 0.0, &err), &err);
    assert_int_equal(check(DS_MODEL_QUARTER2, NULL, 0.0, &d, &r).n, 0);
}

/* A constant-velocity sweep asks for V / (2 pi f0) at its start: 0.477 m for 0.3 m/s at 0.1 Hz. */
static void test_sweep_amplitude(void **state)
{
    (void)state;
    ds_error err;
    ds_road r;
    const ds_damper d = linear(2113.62);
    check_ok(ds_road_sweep(&r, 0.1, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, &err), &err);
    ds_warnings w = check(DS_MODEL_QUARTER2, NULL, 0.0, &d, &r);
    ds_check_rel(only(&w, "sweep_amplitude")->value, 0.3 / (2.0 * PI * 0.1), 1e-15, "start amplitude");
    ds_check_rel(ds_plausibility_sweep_amplitude(&r), 0.3 / (2.0 * PI * 0.1), 1e-15, "start amplitude");
    check_ok(ds_road_sweep(&r, 1.0, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, &err), &err);
    assert_int_equal(check(DS_MODEL_QUARTER2, NULL, 0.0, &d, &r).n, 0);
    check_ok(ds_road_sweep(&r, 1.0, 20.0, 200.0, DS_SWEEP_LINEAR, DS_AMPLITUDE_DISPLACEMENT, 0.15, &err), &err);
    w = check(DS_MODEL_QUARTER2, NULL, 0.0, &d, &r);
    assert_int_equal(only(&w, "sweep_amplitude")->value, 0.15);
    ds_road s;
    check_ok(ds_road_step(&s, 0.05, 0.0, &err), &err);
    assert_true(isnan(ds_plausibility_sweep_amplitude(&s)));
}

static void test_bad_arguments(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    ds_model m;
    ds_error err;
    check_ok(ds_model_build(&m, &v, &err), &err);
    const ds_damper d = linear(2113.62);
    ds_warnings w;
    assert_int_equal(ds_plausibility_check(&m, &d, 1, NULL, &w, &err), DS_EBADLEN);
    assert_int_equal(ds_plausibility_check(NULL, &d, 1, NULL, &w, NULL), DS_EINVAL);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_cars_raise_none),
        cmocka_unit_test(test_body_frequency),
        cmocka_unit_test(test_body_zeta),
        cmocka_unit_test(test_body_over_damped),
        cmocka_unit_test(test_soft_tyre),
        cmocka_unit_test(test_wheel_frequency),
        cmocka_unit_test(test_knees),
        cmocka_unit_test(test_step),
        cmocka_unit_test(test_sweep_amplitude),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
