/* test_quasilinear.c: the self-consistent (quasi-linear) frequency response and the effective damping ratio.
 * Truths: a linear car's quasi-linear response is its ordinary response (ds_frf_compute_linear); a
 * non-linear car's solution satisfies its own definition, V_j = w Y |travel_j| with c_eq,j = c_eq(V_j),
 * checked on the returned response (a different path from the solver's reduced Woodbury form); the exact
 * simulation's swept-sine estimate of the reference car with a knee curve, within a measured bound; the
 * effective zeta of a linear car is its pole's zeta; every error path.
 * SPDX-License-Identifier: MIT */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/equiv.h>
#include <dampspec/metrics.h>
#include <dampspec/sim.h>
#include <dampspec/spectral.h>

#include "ds_check.h"

/* Linear car: the root solve is exact in V (the bracket is 1e-14 wide) and the response then goes
 * through the same solver as the reference with identical coefficients. */
#define LINEAR_RTOL 1e-12
/* Self-consistency of the root: V is bracketed to 1e-14 relative; |travel| depends smoothly on V. */
#define ROOT_RTOL 1e-11
/* Quasi-linear against the exact swept-sine estimate (reference car, knee 3000,1200,0.1 /
 * 1500,600,0.1, 200 s log sweep 0.1-20 Hz, constant velocity, 1 kHz). Measured (this code, 2026-12):
 *   0.3 m/s: thesis bands 0.5-1, 1-3, 3-8, 8-15 Hz within 0.94 % (acceleration 1-3 Hz), +-10 %
 *            power-mean smoothing within 2.8 % (2.26 Hz); bin by bin up to 34 %;
 *   0.1 m/s: bands within 0.83 %, smoothed within 1.75 % (3.35 Hz).
 * Bin by bin the exact estimate of any non-linear car ripples (an asymmetric linear curve, where the
 * quasi-linear response is exact in its fundamental, ripples by 23 % at 0.05 m/s): the harmonics the
 * curve makes at one instant of the sweep land on the bins the sweep passes later. So the bound is on
 * the smoothed and band values. The bars leave about 1.3x room. */
#define BAND_BAR 0.0125
#define SMOOTH_BAR 0.036
#define SMOOTH_FRAC 0.10
/* The linearisation at v = 0 misses by 47 % (smoothed) at 0.3 m/s: the comparison can tell them apart. */
#define LINEAR_AT_ZERO_MISS 0.40

static const double TWO_PI = 6.283185307179586476925286766559;
static const ds_damper_side KNEE_R = {.ls = 3000.0, .hs = 1200.0, .knee = 0.1};
static const ds_damper_side KNEE_C = {.ls = 1500.0, .hs = 600.0, .knee = 0.1};

static ds_model quarter2(void)
{
    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER2);
    ds_model m;
    assert_int_equal(ds_model_build(&m, &veh, NULL), DS_OK);
    return m;
}

static ds_damper knee(void)
{
    ds_damper d;
    assert_int_equal(ds_damper_knee(&d, &KNEE_R, &KNEE_C, NULL), DS_OK);
    return d;
}

static double road_height(const ds_road_law *law, double f)
{
    return law->law == DS_AMPLITUDE_VELOCITY ? law->amplitude / (TWO_PI * f) : law->amplitude;
}

static void linear_car_quasilinear_response_is_the_linear_response(void **state)
{
    (void)state;
    const ds_model m = quarter2();
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 2113.62, NULL), DS_OK);
    double f[40];
    assert_int_equal(ds_frf_log_grid(0.317, 23.9, 40, f, NULL), DS_OK);
    ds_frf_point ql[40], ref[40];
    double V[40], c[40];
    const ds_road_law law = {DS_AMPLITUDE_DISPLACEMENT, 0.0137, 0};
    assert_int_equal(ds_frf_quasilinear(&m, &d, 1, &law, f, 40, ql, V, c, NULL), DS_OK);
    assert_int_equal(ds_frf_compute(&m, &d, 1, 0, f, 40, ref, NULL, NULL), DS_OK);
    for (size_t i = 0; i < 40; i++) {
        ds_check_rel(c[i], 2113.62, 64.0 * DBL_EPSILON, "c_eq at %g Hz", f[i]);
        for (size_t r = 0; r < m.dof; r++) {
            ds_check_rel(ql[i].q_re[r], ref[i].q_re[r], LINEAR_RTOL, "Re q%zu at %g Hz", r, f[i]);
            ds_check_rel(ql[i].q_im[r], ref[i].q_im[r], LINEAR_RTOL, "Im q%zu at %g Hz", r, f[i]);
        }
        const double w = TWO_PI * f[i];
        ds_check_rel(V[i], w * law.amplitude * hypot(ref[i].travel_re[0], ref[i].travel_im[0]), ROOT_RTOL,
                     "V at %g Hz", f[i]);
    }
}

/* Check the definition on the returned response, mount by mount. */
static void check_self_consistent(const ds_model *m, const ds_damper d[], const ds_road_law *law, const double f[],
                                  size_t n)
{
    const size_t nm = m->n_mounts;
    ds_frf_point *pt = malloc(n * sizeof *pt);
    double *V = malloc(n * nm * sizeof *V), *c = malloc(n * nm * sizeof *c);
    ds_error err;
    assert_int_equal(ds_frf_quasilinear(m, d, nm, law, f, n, pt, V, c, &err), DS_OK);
    for (size_t i = 0; i < n; i++) {
        const double w = TWO_PI * f[i], Y = road_height(law, f[i]);
        for (size_t j = 0; j < nm; j++) {
            const double v = w * Y * hypot(pt[i].travel_re[j], pt[i].travel_im[j]);
            ds_check_rel(V[i * nm + j], v, ROOT_RTOL, "mount %zu V at %g Hz", j, f[i]);
            double ce = NAN;
            assert_int_equal(ds_damper_equivalent(&d[j], DS_EQUIV_HARMONIC, V[i * nm + j], &ce, NULL), DS_OK);
            ds_check_rel(c[i * nm + j], ce, 0.0, "mount %zu c_eq at %g Hz", j, f[i]);
        }
        /* The response is the linear one at those coefficients. */
        ds_frf_point ref;
        assert_int_equal(ds_frf_compute_linear(m, &c[i * nm], law->anti_phase, &f[i], 1, &ref, NULL), DS_OK);
        ds_check_rel(pt[i].q_re[0], ref.q_re[0], 0.0, "Re q0 at %g Hz", f[i]);
    }
    free(pt);
    free(V);
    free(c);
}

static void knee_response_satisfies_its_definition(void **state)
{
    (void)state;
    const ds_model m = quarter2();
    const ds_damper d = knee();
    double f[61];
    assert_int_equal(ds_frf_log_grid(0.21, 27.3, 61, f, NULL), DS_OK);
    const ds_road_law vel = {DS_AMPLITUDE_VELOCITY, 0.3, 0}, disp = {DS_AMPLITUDE_DISPLACEMENT, 0.0213, 0};
    check_self_consistent(&m, &d, &vel, f, 61);
    check_self_consistent(&m, &d, &disp, f, 61);
    /* A small road: the damper stays below its knees and the response is the asymmetric low-speed car's. */
    const ds_road_law tiny = {DS_AMPLITUDE_VELOCITY, 0.004, 0};
    ds_frf_point pt[61], ref[61];
    double V[61];
    assert_int_equal(ds_frf_quasilinear(&m, &d, 1, &tiny, f, 61, pt, V, NULL, NULL), DS_OK);
    const double c_ls = 0.5 * (KNEE_R.ls + KNEE_C.ls);
    assert_int_equal(ds_frf_compute_linear(&m, &c_ls, 0, f, 61, ref, NULL), DS_OK);
    for (size_t i = 0; i < 61; i++) {
        assert_true(V[i] < KNEE_R.knee);
        ds_check_rel(pt[i].q_re[0], ref[i].q_re[0], LINEAR_RTOL, "below the knee at %g Hz", f[i]);
    }
}

static void half_and_full_car_mounts_are_each_self_consistent(void **state)
{
    (void)state;
    const ds_model_kind kinds[] = {DS_MODEL_HALF_ROLL, DS_MODEL_HALF_PITCH, DS_MODEL_FULL};
    ds_damper d[DS_MAX_MOUNTS];
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        /* A different curve at every mount, so no symmetry hides a mount mixed up with another. */
        const ds_damper_side r2 = {.ls = 2713.9 + 311.0 * (double)j, .hs = 911.3, .knee = 0.0613 + 0.011 * (double)j};
        const ds_damper_side c2 = {.ls = 1402.1, .hs = 488.7 + 57.0 * (double)j, .knee = 0.137};
        assert_int_equal(ds_damper_knee(&d[j], &r2, &c2, NULL), DS_OK);
    }
    d[0] = knee();
    double f[37];
    assert_int_equal(ds_frf_log_grid(0.27, 19.7, 37, f, NULL), DS_OK);
    for (size_t k = 0; k < 3; k++) {
        ds_vehicle veh;
        ds_vehicle_default(&veh, kinds[k]);
        ds_model m;
        assert_int_equal(ds_model_build(&m, &veh, NULL), DS_OK);
        for (int ap = 0; ap < 2; ap++) {
            const ds_road_law law = {DS_AMPLITUDE_VELOCITY, 0.23, ap};
            check_self_consistent(&m, d, &law, f, 37);
        }
    }
}

/* The power mean of |H|^2 over bins within +-frac of f (relative), as a ratio b / a. */
static double smoothed_ratio(const double f[], const double a[], const double b[], size_t n, size_t i, double frac)
{
    double pa = 0.0, pb = 0.0;
    for (size_t k = 0; k < n; k++) {
        if (fabs(f[k] / f[i] - 1.0) <= frac) {
            pa += a[k] * a[k];
            pb += b[k] * b[k];
        }
    }
    return sqrt(pb / pa);
}

static void quasilinear_response_is_close_to_the_exact_sweep_estimate(void **state)
{
    (void)state;
    const ds_model m = quarter2();
    const ds_damper d = knee();
    const double vels[] = {0.3, 0.1};
    for (size_t iv = 0; iv < 2; iv++) {
        ds_road road;
        assert_int_equal(ds_road_sweep(&road, 0.1, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, vels[iv], NULL),
                         DS_OK);
        ds_sim_options opt;
        ds_sim_options_default(&opt);
        opt.duration = ds_metrics_sweep_duration(&m, &d, 1, &road);
        ds_channels *ch = NULL;
        assert_int_equal(ds_simulate(&m, &d, 1, &road, &opt, &ch, NULL), DS_OK);
        ds_spectral_options so;
        ds_spectral_options_default(&so);
        so.fmin_hz = 0.5;
        so.fmax_hz = 15.0;
        ds_spectral *sp = ds_spectral_alloc(ch->n, &so, NULL);
        assert_non_null(sp);
        const size_t nb = ds_spectral_bins(sp);
        double *f = malloc(nb * sizeof *f), *ex = malloc(nb * sizeof *ex), *ea = malloc(nb * sizeof *ea);
        double *qx = malloc(nb * sizeof *qx), *qa = malloc(nb * sizeof *qa), *lx = malloc(nb * sizeof *lx);
        ds_frf_point *pt = malloc(nb * sizeof *pt);
        assert_int_equal(ds_spectral_frequencies(sp, f, nb, NULL), DS_OK);
        assert_int_equal(ds_spectral_set_run_input(sp, &m, &road, ch, "road", NULL), DS_OK);
        assert_int_equal(ds_spectral_estimate_run(sp, &m, &d, &road, ch, "body_displacement", ex, NULL, NULL, nb, NULL),
                         DS_OK);
        assert_int_equal(ds_spectral_estimate_run(sp, &m, &d, &road, ch, "body_acceleration", ea, NULL, NULL, nb, NULL),
                         DS_OK);
        ds_road_law law;
        assert_int_equal(ds_road_law_from_sweep(&law, &road, NULL), DS_OK);
        assert_int_equal(ds_frf_quasilinear(&m, &d, 1, &law, f, nb, pt, NULL, NULL, NULL), DS_OK);
        for (size_t i = 0; i < nb; i++) {
            const double w = TWO_PI * f[i];
            qx[i] = hypot(pt[i].q_re[0], pt[i].q_im[0]);
            qa[i] = w * w * qx[i];
        }
        assert_int_equal(ds_frf_compute(&m, &d, 1, 0, f, nb, pt, NULL, NULL), DS_OK);
        for (size_t i = 0; i < nb; i++) {
            lx[i] = hypot(pt[i].q_re[0], pt[i].q_im[0]);
        }
        /* The thesis's bands (from 0.5 Hz): the RMS of |H| over the band's bins. */
        const double lo[] = {0.5, 1.0, 3.0, 8.0}, hi[] = {1.0, 3.0, 8.0, 15.0};
        for (size_t b = 0; b < 4; b++) {
            double px = 0.0, pqx = 0.0, pa = 0.0, pqa = 0.0;
            for (size_t k = 0; k < nb; k++) {
                if (f[k] >= lo[b] && f[k] <= hi[b]) {
                    px += ex[k] * ex[k];
                    pqx += qx[k] * qx[k];
                    pa += ea[k] * ea[k];
                    pqa += qa[k] * qa[k];
                }
            }
            ds_check_abs(sqrt(pqx / px), 1.0, BAND_BAR, "%g m/s: body displacement band %g-%g Hz", vels[iv], lo[b],
                         hi[b]);
            ds_check_abs(sqrt(pqa / pa), 1.0, BAND_BAR, "%g m/s: body acceleration band %g-%g Hz", vels[iv], lo[b],
                         hi[b]);
        }
        double worst_lin = 0.0;
        for (size_t i = 0; i < nb; i++) {
            if (f[i] * (1.0 - SMOOTH_FRAC) < 0.5 || f[i] * (1.0 + SMOOTH_FRAC) > 15.0) {
                continue;
            }
            ds_check_abs(smoothed_ratio(f, ex, qx, nb, i, SMOOTH_FRAC), 1.0, SMOOTH_BAR,
                         "%g m/s: smoothed body displacement at %g Hz", vels[iv], f[i]);
            ds_check_abs(smoothed_ratio(f, ea, qa, nb, i, SMOOTH_FRAC), 1.0, SMOOTH_BAR,
                         "%g m/s: smoothed body acceleration at %g Hz", vels[iv], f[i]);
            worst_lin = fmax(worst_lin, fabs(smoothed_ratio(f, ex, lx, nb, i, SMOOTH_FRAC) - 1.0));
        }
        if (iv == 0) {
            assert_true(worst_lin > LINEAR_AT_ZERO_MISS);
        }
        free(f);
        free(ex);
        free(ea);
        free(qx);
        free(qa);
        free(lx);
        free(pt);
        ds_spectral_free(sp);
        ds_channels_free(ch);
    }
}

/* Linear car: the pole pair read at the quasi-linear peak is the car's own pole, whatever the road. */
static void effective_zeta_of_a_linear_car_is_its_pole_zeta(void **state)
{
    (void)state;
    const ds_model m = quarter2();
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 2113.62, NULL), DS_OK);
    ds_modes mo;
    assert_int_equal(ds_modes_compute(&m, &d, 1, &mo, NULL), DS_OK);
    const ds_road_law law = {DS_AMPLITUDE_VELOCITY, 0.3, 0};
    ds_equiv_zeta z;
    ds_error err;
    assert_int_equal(ds_equiv_zeta_compute(&m, &d, 1, &law, DS_RESONANCE_BODY, &z, &err), DS_OK);
    ds_check_rel(z.zeta, ds_modes_find(&mo, "body")->zeta, LINEAR_RTOL, "body zeta");
    assert_string_equal(z.mode.label, "body");
    /* The transmissibility peaks below f_n for this much damping (the damper's zero shifts it too). */
    assert_true(z.f_peak_hz > 0.8 && z.f_peak_hz < ds_modes_find(&mo, "body")->f_n);
    assert_int_equal(ds_equiv_zeta_compute(&m, &d, 1, &law, DS_RESONANCE_WHEEL_HOP, &z, &err), DS_OK);
    ds_check_rel(z.zeta, ds_modes_find(&mo, "wheel_hop")->zeta, LINEAR_RTOL, "wheel-hop zeta");

    /* The half-power reading agrees with the pole where the car is a lightly damped single resonance:
     * quarter1 at zeta ~ 0.02, where the width of the (c s + k)/(m s^2 + c s + k) peak is 2 zeta up to
     * relative terms of O(zeta^2) (measured 8.0e-4 = 2.0 zeta^2; bar 5 zeta^2). */
    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER1);
    ds_model m1;
    assert_int_equal(ds_model_build(&m1, &veh, NULL), DS_OK);
    assert_int_equal(ds_damper_linear(&d, 126.1, NULL), DS_OK);
    assert_int_equal(ds_modes_compute(&m1, &d, 1, &mo, NULL), DS_OK);
    assert_int_equal(ds_equiv_zeta_compute(&m1, &d, 1, &law, DS_RESONANCE_BODY, &z, &err), DS_OK);
    ds_check_rel(z.zeta, mo.mode[0].zeta, LINEAR_RTOL, "quarter1 pole zeta");
    ds_check_rel(z.zeta_half_power, mo.mode[0].zeta, 5.0 * mo.mode[0].zeta * mo.mode[0].zeta, "quarter1 half-power zeta");
}

/* A knee curve at 0.3 m/s runs beyond its knee at resonance: the effective zeta is below the v = 0
 * one and equals the pole of the car with the c_eq reported. */
static void effective_zeta_of_a_knee_curve_uses_the_peak_amplitude(void **state)
{
    (void)state;
    const ds_model m = quarter2();
    const ds_damper d = knee();
    const ds_road_law law = {DS_AMPLITUDE_VELOCITY, 0.3, 0};
    ds_equiv_zeta z;
    assert_int_equal(ds_equiv_zeta_compute(&m, &d, 1, &law, DS_RESONANCE_BODY, &z, NULL), DS_OK);
    ds_modes m0, mq;
    assert_int_equal(ds_modes_compute(&m, &d, 1, &m0, NULL), DS_OK);
    assert_true(z.zeta < 0.6 * ds_modes_find(&m0, "body")->zeta);
    double c = NAN;
    assert_int_equal(ds_damper_equivalent(&d, DS_EQUIV_HARMONIC, z.v_amp[0], &c, NULL), DS_OK);
    ds_check_rel(z.c_eq[0], c, 0.0, "c_eq at the peak");
    assert_int_equal(ds_modes_compute_linear(&m, &c, &mq, NULL), DS_OK);
    ds_check_rel(z.zeta, ds_modes_find(&mq, "body")->zeta, 0.0, "pole of the c_eq car");
    /* The peak is a maximum of the quasi-linear body response: its neighbours are lower. */
    double f3[3] = {z.f_peak_hz * 0.999, z.f_peak_hz, z.f_peak_hz * 1.001};
    ds_frf_point pt[3];
    assert_int_equal(ds_frf_quasilinear(&m, &d, 1, &law, f3, 3, pt, NULL, NULL, NULL), DS_OK);
    const double a0 = hypot(pt[0].q_re[0], pt[0].q_im[0]), a1 = hypot(pt[1].q_re[0], pt[1].q_im[0]);
    const double a2 = hypot(pt[2].q_re[0], pt[2].q_im[0]);
    assert_true(a1 >= a0 && a1 >= a2);
    ds_check_rel(z.peak, a1, 1e-12, "peak magnitude");
}

static void bad_inputs_name_their_parameter(void **state)
{
    (void)state;
    const ds_model m = quarter2();
    const ds_damper d = knee();
    double f[2] = {1.3, 2.7};
    ds_frf_point pt[2];
    pt[0].f_hz = 99.0;
    ds_error err;
    ds_road_law law = {DS_AMPLITUDE_VELOCITY, 0.0, 0};
    assert_int_equal(ds_frf_quasilinear(&m, &d, 1, &law, f, 2, pt, NULL, NULL, &err), DS_EINVAL);
    assert_string_equal(err.param, "velocity");
    law.law = DS_AMPLITUDE_DISPLACEMENT;
    law.amplitude = NAN;
    assert_int_equal(ds_frf_quasilinear(&m, &d, 1, &law, f, 2, pt, NULL, NULL, &err), DS_EINVAL);
    assert_string_equal(err.param, "amplitude");
    law.amplitude = 0.01;
    f[1] = -2.0;
    assert_int_equal(ds_frf_quasilinear(&m, &d, 1, &law, f, 2, pt, NULL, NULL, &err), DS_EINVAL);
    assert_string_equal(err.param, "f_hz");
    assert_int_equal(ds_frf_quasilinear(&m, &d, 1, NULL, f, 2, pt, NULL, NULL, &err), DS_EINVAL);
    assert_int_equal(ds_frf_quasilinear(&m, &d, 2, &law, f, 2, pt, NULL, NULL, &err), DS_EBADLEN);
    assert_true(pt[0].f_hz == 99.0);

    ds_road road;
    assert_int_equal(ds_road_step(&road, 0.05, 0.0, NULL), DS_OK);
    assert_int_equal(ds_road_law_from_sweep(&law, &road, &err), DS_EINVAL);
    assert_string_equal(err.param, "road");

    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER1);
    ds_model m1;
    assert_int_equal(ds_model_build(&m1, &veh, NULL), DS_OK);
    ds_equiv_zeta z;
    law.amplitude = 0.02;
    assert_int_equal(ds_equiv_zeta_compute(&m1, &d, 1, &law, DS_RESONANCE_WHEEL_HOP, &z, &err), DS_EINVAL);
    assert_string_equal(err.param, "which");
    assert_int_equal(ds_equiv_zeta_compute(&m, &d, 1, &law, (ds_equiv_resonance)5, &z, &err), DS_EINVAL);
    /* Dampers so stiff that the wheel-hop pair is over-damped: no oscillatory wheel mode to read. */
    ds_damper stiff;
    assert_int_equal(ds_damper_linear(&stiff, 40000.0, NULL), DS_OK);
    const ds_status st = ds_equiv_zeta_compute(&m, &stiff, 1, &law, DS_RESONANCE_WHEEL_HOP, &z, &err);
    assert_int_equal(st, DS_ENUMERIC);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(linear_car_quasilinear_response_is_the_linear_response),
        cmocka_unit_test(knee_response_satisfies_its_definition),
        cmocka_unit_test(half_and_full_car_mounts_are_each_self_consistent),
        cmocka_unit_test(quasilinear_response_is_close_to_the_exact_sweep_estimate),
        cmocka_unit_test(effective_zeta_of_a_linear_car_is_its_pole_zeta),
        cmocka_unit_test(effective_zeta_of_a_knee_curve_uses_the_peak_amplitude),
        cmocka_unit_test(bad_inputs_name_their_parameter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
