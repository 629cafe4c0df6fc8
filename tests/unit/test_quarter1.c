/* test_quarter1.c: the 1-DoF car against its closed forms: omega_n = sqrt(k/m), zeta = c/(2 sqrt(k m)),
 * the zero-free form's overshoot and peak time (thesis eqs. 2.19-2.20, corrected) against stepinfo of its
 * exact step response, and the base-excited car's simulated step against the closed form with the zero.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>

#include <dampspec/dampspec.h>

#include "ds_check.h"

#define CLOSED_FORM_RTOL 1e-13   /* sqrt and a quotient: a few ulp */
#define SAMPLED_PEAK_RTOL 1e-7   /* the peak of a smooth response sampled at 100 kHz: (w dt)^2 / 8 */
#define SAMPLED_TIME_ATOL 1e-5   /* half a sample at 100 kHz [s] */
#define SIMULATED_RTOL 1e-9      /* exact integrator against the closed form */

static const double m_s = 512.7, k_s = 19873.4, c_s = 1733.21; /* high-entropy, not the reference car */

static void quarter1(ds_model *model, ds_damper *d)
{
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER1);
    v.m_s = m_s;
    v.k_s = k_s;
    ds_error err;
    assert_int_equal(ds_model_build(model, &v, &err), DS_OK);
    assert_int_equal(ds_damper_linear(d, c_s, &err), DS_OK);
}

static void modes_match_the_closed_form(void **state)
{
    (void)state;
    ds_model model;
    ds_damper d;
    quarter1(&model, &d);
    ds_modes modes;
    ds_error err;
    assert_int_equal(ds_modes_compute(&model, &d, 1, &modes, &err), DS_OK);
    assert_int_equal(modes.n, 1);
    ds_check_rel(modes.mode[0].omega_n, sqrt(k_s / m_s), CLOSED_FORM_RTOL, "omega_n");
    ds_check_rel(modes.mode[0].zeta, c_s / (2.0 * sqrt(k_s * m_s)), CLOSED_FORM_RTOL, "zeta");
}

/* The zero-free step y = 1 - e^{-a t}(cos wd t + (a/wd) sin wd t), written from the mode's pole. */
static void zero_free_overshoot_matches_its_sampled_step(void **state)
{
    (void)state;
    ds_model model;
    ds_damper d;
    quarter1(&model, &d);
    ds_modes modes;
    ds_error err;
    assert_int_equal(ds_modes_compute(&model, &d, 1, &modes, &err), DS_OK);
    double a = -modes.mode[0].re, wd = modes.mode[0].im;
    size_t n = 300001;
    double dt = 1e-5;
    double *t = malloc(n * sizeof *t), *y = malloc(n * sizeof *y);
    for (size_t i = 0; i < n; i++) {
        t[i] = (double)i * dt;
        y[i] = 1.0 - exp(-a * t[i]) * (cos(wd * t[i]) + a / wd * sin(wd * t[i]));
    }
    ds_stepinfo info;
    assert_int_equal(ds_stepinfo_compute(t, y, n, 1.0, &info, &err), DS_OK);
    ds_second_order so;
    ds_modes_second_order(modes.mode[0].omega_n, modes.mode[0].zeta, &so);
    ds_check_rel(so.overshoot_pct, info.overshoot_pct, SAMPLED_PEAK_RTOL, "zero-free overshoot");
    ds_check_abs(so.peak_time, info.peak_time, SAMPLED_TIME_ATOL, "zero-free peak time");
    free(t);
    free(y);
}

/* The base-excited car x = 1 - e^{-a t}(cos wd t - (a/wd) sin wd t) overshoots more than the zero-free form. */
static void base_excited_step_matches_the_form_with_the_zero(void **state)
{
    (void)state;
    ds_model model;
    ds_damper d;
    quarter1(&model, &d);
    ds_road r;
    ds_error err;
    assert_int_equal(ds_road_step(&r, 1.0, 0.0, &err), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 2.0;
    ds_channels *ch = NULL;
    assert_int_equal(ds_simulate(&model, &d, 1, &r, &opt, &ch, &err), DS_OK);
    double w = sqrt(k_s / m_s), zeta = c_s / (2.0 * sqrt(k_s * m_s));
    double a = zeta * w, wd = w * sqrt(1.0 - zeta * zeta);
    const double *t = ds_channels_get(ch, "time");
    const double *x = ds_channels_get(ch, "body_displacement");
    for (size_t i = 0; i < ch->n; i += 7) {
        double expect = 1.0 - exp(-a * t[i]) * (cos(wd * t[i]) - a / wd * sin(wd * t[i]));
        ds_check_weighted(x[i], expect, SIMULATED_RTOL, SIMULATED_RTOL, "x(%g)", t[i]);
    }
    ds_stepinfo info;
    assert_int_equal(ds_stepinfo_compute(t, x, ch->n, 1.0, &info, &err), DS_OK);
    ds_second_order so;
    ds_modes_second_order(w, zeta, &so);
    assert_true(info.overshoot_pct > so.overshoot_pct + 1.0);
    ds_channels_free(ch);
}

static void second_order_handles_overdamping_and_bad_input(void **state)
{
    (void)state;
    ds_second_order so;
    ds_modes_second_order(7.3, 1.2, &so);
    ds_check_abs(so.overshoot_pct, 0.0, 0.0, "no overshoot past critical damping");
    assert_true(isinf(so.peak_time));
    ds_modes_second_order(-1.0, 0.3, &so);
    assert_true(isnan(so.overshoot_pct));
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(modes_match_the_closed_form),
        cmocka_unit_test(zero_free_overshoot_matches_its_sampled_step),
        cmocka_unit_test(base_excited_step_matches_the_form_with_the_zero),
        cmocka_unit_test(second_order_handles_overdamping_and_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
