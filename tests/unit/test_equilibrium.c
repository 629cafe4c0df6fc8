/* test_equilibrium.c: the static equilibrium K q = Kt y_end (equilibrium.h) against closed forms: a quarter
 * car on a raised road stands raised by the same height, body and wheel (the springs carry what they
 * carried); a symmetric half car under heights +A / -A rolls rigidly by 2A/(b_1 + b_2) with its bounce at 0.
 * SPDX-License-Identifier: MIT */
#include <math.h>

#include <dampspec/equilibrium.h>

#include "ds_check.h"

#ifndef DS_SEE_FAIL
#define DS_SEE_FAIL 0
#endif
#define MOVE(tol) (DS_SEE_FAIL * 2.0 * (tol))

static const double TOL = 1e-14; /* one LU solve of a well-conditioned 2x2 or 4x4 system */

static void quarter_car_stands_raised_by_the_road(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_model m;
    ds_error err;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    assert_int_equal(ds_model_build(&m, &v, &err), DS_OK);
    double y[1] = {0.05}, q[DS_MAX_DOF];
    assert_int_equal(ds_model_static_equilibrium(&m, y, q, &err), DS_OK);
    ds_check_rel(q[0] + MOVE(TOL * 0.05), 0.05, TOL, "body");
    ds_check_rel(q[1], 0.05, TOL, "wheel");
}

static void half_car_rolls_rigidly_under_opposite_heights(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_model m;
    ds_error err;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    assert_int_equal(ds_model_build(&m, &v, &err), DS_OK);
    double b1 = 0, b2 = 0;
    assert_int_equal(ds_vehicle_get(&v, "b1", &b1, &err), DS_OK);
    assert_int_equal(ds_vehicle_get(&v, "b2", &b2, &err), DS_OK);
    double a = 0.02, y[2] = {a, -a}, q[DS_MAX_DOF];
    assert_int_equal(ds_model_static_equilibrium(&m, y, q, &err), DS_OK);
    ds_check_abs(q[0], 0.0, 1e-16, "bounce");
    ds_check_rel(fabs(q[1]) + MOVE(TOL), 2 * a / (b1 + b2), TOL, "roll angle");
    assert_int_equal(ds_model_static_equilibrium(&m, NULL, q, NULL), DS_EINVAL); /* status without err */
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(quarter_car_stands_raised_by_the_road),
        cmocka_unit_test(half_car_rolls_rigidly_under_opposite_heights),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
