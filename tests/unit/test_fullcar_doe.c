/* test_fullcar_doe.c: a 2^3 DoE on front/rear damper factors (front.ls, rear.ls, front.hs) of the full car
 * on the road as driven (the pitch excitation: the rear meets the front's road a wheelbase later). The runs
 * are rebuilt here by hand (each corner's knee curve from the factor settings, the compression/rebound
 * ratio of the base kept), simulated, their band RMS taken over the samples whose sweep frequency lies in
 * the band, and the effects recomputed as mean(+1) - mean(-1); the library's ranking, signs and readings
 * must agree, and the physics of the signs is checked: more front damping (low- or high-speed) lowers
 * the body's pitch, more than more rear damping does.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dampspec/damper.h>
#include <dampspec/doe.h>
#include <dampspec/metrics.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>

#include "ds_check.h"

/* The same simulations and sums in another order: rounding. */
#define TOL_EFFECT 1e-10

static const double F0 = 0.5, F1 = 6.0, T = 12.0, V = 0.2, LO = 0.5, HI = 3.0;

/* Base knee curve at every corner: rebound 3000/1200/0.1, compression 1500/600/0.1. */
static ds_damper_side base_reb(void)
{
    return (ds_damper_side){3000.0, 1200.0, 0.1};
}

static ds_damper_side base_comp(void)
{
    return (ds_damper_side){1500.0, 600.0, 0.1};
}

/* RMS of x over the samples whose log-sweep frequency f0 (f1/f0)^(t/T) lies in [lo, hi). */
static double band_rms(const ds_channels *ch, const char *name)
{
    const double *x = ds_channels_get(ch, name);
    assert_non_null(x);
    double s = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < ch->n; i++) {
        double t = (double)i / ch->rate;
        if (t > T) {
            break;
        }
        double f = F0 * pow(F1 / F0, t / T);
        if (f >= LO && f < HI) {
            s += x[i] * x[i];
            n++;
        }
    }
    return sqrt(s / (double)n);
}

static void front_rear_doe_on_the_pitch_excitation(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_FULL);
    v.a = 1.1; /* a car with distinct axles: the front nearer the CoG */
    v.b = 1.5;
    v.i_y = 2400.0;
    v.k_rear = 26000.0;
    ds_model md;
    assert_int_equal(ds_model_build(&md, &v, NULL), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_sweep(&road, F0, F1, T, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, V, NULL), DS_OK);
    ds_doe_factor f[3];
    const char *texts[3] = {"front.ls=1000:3000", "rear.ls=1000:3000", "front.hs=500:2000"};
    for (size_t i = 0; i < 3; i++) {
        assert_int_equal(ds_doe_factor_parse(texts[i], DS_MODEL_FULL, &f[i], NULL), DS_OK);
    }
    assert_string_equal(f[0].label, "FRONT.LS");
    assert_string_equal(f[1].mount, "rear");
    ds_damper base[4];
    ds_damper_side reb = base_reb(), comp = base_comp();
    for (size_t j = 0; j < 4; j++) {
        assert_int_equal(ds_damper_knee(&base[j], &reb, &comp, NULL), DS_OK);
    }
    const char *resp_text[2] = {"pitch.time_rms@0.5:3", "bounce_acceleration.time_rms@0.5:3"};
    const char *resp_channel[2] = {"pitch", "bounce_acceleration"};
    ds_metric resp[2];
    for (size_t j = 0; j < 2; j++) {
        assert_int_equal(ds_metric_parse(resp_text[j], &md, &road, &resp[j], NULL), DS_OK);
    }
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = T;
    opt.rate = 500.0;
    ds_doe_options dopt;
    ds_doe_options_default(&dopt);
    dopt.threads = 1;
    ds_doe_result *r = NULL;
    ds_error err;
    ds_error_clear(&err);
    /* The DoE on the named pitch excitation (--excitation pitch), the runs by hand on the road as driven:
     * the two are one input (the front-rear phase of pitch is the wheelbase delay). */
    ds_road pitch_road = road;
    pitch_road.excitation = DS_EXCITE_PITCH;
    assert_int_equal(ds_doe_simulate_mounts(f, 3, &v, base, 4, &pitch_road, &opt, resp, 2, &dopt, &r, &err), DS_OK);

    /* The runs by hand. */
    double y[8][2], v_front = 0.0, v_rear = 0.0;
    for (size_t run = 0; run < 8; run++) {
        const double fls = ds_doe_coded(run, 0) > 0 ? 3000.0 : 1000.0;
        const double rls = ds_doe_coded(run, 1) > 0 ? 3000.0 : 1000.0;
        const double fhs = ds_doe_coded(run, 2) > 0 ? 2000.0 : 500.0;
        /* both-direction factors keep the base's compression/rebound ratio (1/2 for ls and hs) */
        ds_damper_side fr = {fls, fhs, 0.1}, fc = {0.5 * fls, 0.5 * fhs, 0.1};
        ds_damper_side rr = {rls, 1200.0, 0.1}, rc = {0.5 * rls, 600.0, 0.1};
        ds_damper d[4];
        assert_int_equal(ds_damper_knee(&d[0], &fr, &fc, NULL), DS_OK);
        d[1] = d[0];
        assert_int_equal(ds_damper_knee(&d[2], &rr, &rc, NULL), DS_OK);
        d[3] = d[2];
        ds_channels *ch = NULL;
        assert_int_equal(ds_simulate(&md, d, 4, &road, &opt, &ch, NULL), DS_OK);
        for (size_t j = 0; j < 2; j++) {
            y[run][j] = band_rms(ch, resp_channel[j]);
            ds_check_rel(r->values[run * 2 + j], y[run][j], TOL_EFFECT, "run %zu %s", run + 1, resp_text[j]);
        }
        if (run == 0) { /* every factor low: where the damper motion of pitch sits */
            v_front = band_rms(ch, "fl_damper_velocity");
            v_rear = band_rms(ch, "rl_damper_velocity");
        }
        ds_channels_free(ch);
    }
    /* Effects mean(+1) - mean(-1) of every column, and the readings' words follow their signs. */
    for (size_t j = 0; j < 2; j++) {
        for (size_t c = 0; c < 7; c++) {
            double e = 0.0;
            for (size_t run = 0; run < 8; run++) {
                e += 0.25 * ds_doe_sign(run, c) * y[run][j];
            }
            const ds_doe_effect *ef = &r->effects[j * 7 + c];
            ds_check_abs(ef->effect, e, TOL_EFFECT * fabs(y[0][j]), "%s column %zu", resp_text[j], c);
            char text[256];
            ds_doe_sign_text(r, j, c, text, sizeof text);
            if (c == 0 || c == 1 || c == 3) {
                const char *verb = e > 0.0 ? " raises " : " lowers ";
                assert_non_null(strstr(text, verb));
                assert_non_null(strstr(text, f[c == 3 ? 2 : c].label));
            }
        }
    }
    /* Physics (docs/examples.md): every damping factor lowers the body's pitch in 0.5-3 Hz (columns A
     * front.ls, B rear.ls, C front.hs): more damping takes more energy out of the motion. The front dampers
     * move faster than the rear ones there (the front axle meets the road first and its corners travel
     * further in the lower body mode), so a front slope acts on more damper power (c v^2) than the rear
     * one; their velocities are mostly above the 0.1 m/s knee, so the high-speed slope counts most. The
     * FRONT.LS*FRONT.HS interaction (column AC) is positive: each front slope helps less when the other is
     * already high (diminishing returns: the firmer front moves slower). */
    assert_true(v_front > 1.2 * v_rear);
    assert_true(v_front > 3.0 * 0.1);
    const ds_doe_effect *pitch = &r->effects[0];
    assert_true(pitch[0].effect < 0.0);
    assert_true(pitch[1].effect < 0.0);
    assert_true(pitch[3].effect < 0.0);
    assert_true(fabs(pitch[0].effect) > fabs(pitch[1].effect));
    assert_true(fabs(pitch[3].effect) > fabs(pitch[1].effect));
    assert_true(pitch[4].effect > 0.0);
    /* The Pareto order is the order of the recomputed magnitudes. */
    for (size_t j = 0; j < 2; j++) {
        size_t order[7];
        assert_int_equal(ds_doe_pareto_order(r, j, order, 7, NULL), DS_OK);
        for (size_t i = 1; i < 7; i++) {
            double prev = 0.0, cur = 0.0;
            for (size_t run = 0; run < 8; run++) {
                prev += 0.25 * ds_doe_sign(run, order[i - 1]) * y[run][j];
                cur += 0.25 * ds_doe_sign(run, order[i]) * y[run][j];
            }
            assert_true(fabs(prev) >= fabs(cur));
        }
    }
    char reading[256];
    ds_doe_sign_text(r, 0, 0, reading, sizeof reading);
    assert_string_equal(reading, "raising FRONT.LS lowers pitch time RMS in 0.5-3 Hz");
    ds_doe_result_free(r);
}

static void mount_factors_reach_only_their_mounts(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_FULL);
    ds_doe_factor f[2];
    assert_int_equal(ds_doe_factor_parse("rr.ls=1000:3000", DS_MODEL_FULL, &f[0], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("left.knee=0.05:0.2", DS_MODEL_FULL, &f[1], NULL), DS_OK);
    assert_string_equal(f[1].label, "LEFT.KP");
    ds_damper base[4], out[4];
    ds_damper_side reb = base_reb(), comp = base_comp();
    for (size_t j = 0; j < 4; j++) {
        assert_int_equal(ds_damper_knee(&base[j], &reb, &comp, NULL), DS_OK);
    }
    const double x[2] = {2500.0, 0.15};
    ds_vehicle vo;
    assert_int_equal(ds_doe_apply_mounts(f, 2, x, &v, base, 4, &vo, out, NULL), DS_OK);
    /* fl, rl: knee 0.15 (left); rr: ls 2500; fr: the base */
    assert_true(out[0].knee_rebound == 0.15 && out[2].knee_rebound == 0.15);
    assert_true(out[1].knee_rebound == 0.1 && out[3].knee_rebound == 0.1);
    ds_check_rel(ds_damper_force(&out[3], 0.05), 2500.0 * 0.05, 1e-15, "rr force at 0.05 m/s");
    ds_check_rel(ds_damper_force(&out[1], 0.05), 3000.0 * 0.05, 1e-15, "fr force at 0.05 m/s");
    /* refusals */
    ds_doe_factor g;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_doe_factor_parse("middle.ls=1:2", DS_MODEL_FULL, &g, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "fl fr rl rr front rear left right all"));
    ds_error_clear(&err);
    assert_int_equal(ds_doe_factor_parse("front.ls=1:2", DS_MODEL_HALF_ROLL, &g, &err), DS_EINVAL);
    ds_error_clear(&err);
    assert_int_equal(ds_doe_factor_parse("front.k-front=1:2", DS_MODEL_FULL, &g, &err), DS_EINVAL);
    /* the same quantity on two qualifiers is fine, twice on one is not */
    ds_doe_factor two[2];
    assert_int_equal(ds_doe_factor_parse("front.ls=1000:2000", DS_MODEL_FULL, &two[0], NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("rear.ls=1000:2000", DS_MODEL_FULL, &two[1], NULL), DS_OK);
    assert_int_equal(ds_doe_factors_check(two, 2, NULL), DS_OK);
    assert_int_equal(ds_doe_factor_parse("front.ls_rebound=1000:2000", DS_MODEL_FULL, &two[1], NULL), DS_OK);
    assert_int_equal(ds_doe_factors_check(two, 2, NULL), DS_EINVAL);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(front_rear_doe_on_the_pitch_excitation),
        cmocka_unit_test(mount_factors_reach_only_their_mounts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
