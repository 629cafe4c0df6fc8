/* test_mount_dampers.c: a damper per mount. A half-roll car with different knee curves left and right
 * (and uneven geometry, wheels and an anti-roll bar) simulated by the library against an independent
 * integration of its equations of motion written out here (thesis eqs. 2.4-2.7 with the bar): GSL's
 * rk8pd at tight tolerances with each damper held on one straight piece of its curve and every
 * breakpoint crossing located by bisection on the step (event location), on a step and on a log sweep.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <dampspec/damper.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>

#include "ds_check.h"

/* The library is exact for piecewise-linear curves; the reference's tolerances (1e-13 relative per
 * step) and its crossing instants (to 1e-15 s) put its own error far below this bar. */
#define TOL_TRAJECTORY 1e-6 /* measured: at most 6.4e-13 of each channel's peak (step and sweep) */

static const double TWO_PI = 6.283185307179586476925286766559;

/* A knee curve per direction, written out: pieces 0..3 split at -knee_c, 0, knee_r. */
typedef struct knee {
    double ls_r, hs_r, knee_r, ls_c, hs_c, knee_c;
} knee;

static int piece_of(const knee *d, double v)
{
    return v < -d->knee_c ? 0 : v < 0.0 ? 1 : v < d->knee_r ? 2 : 3;
}

static double piece_force(const knee *d, int p, double v)
{
    switch (p) {
    case 0:
        return -d->ls_c * d->knee_c + d->hs_c * (v + d->knee_c);
    case 1:
        return d->ls_c * v;
    case 2:
        return d->ls_r * v;
    default:
        return d->ls_r * d->knee_r + d->hs_r * (v - d->knee_r);
    }
}

/* Road: an ideal step of height A at t = 0, or a log sweep f0 -> f1 over T at constant velocity V,
 * zero after T (DESIGN 1: y = A(f) sin(phi), phi = 2 pi int f, A = V / (2 pi f)). */
typedef struct road_def {
    int sweep;
    double A, f0, f1, T, V;
} road_def;

static void road_at(const road_def *r, double t, double *y, double *yd)
{
    if (!r->sweep) {
        *y = r->A;
        *yd = 0.0;
        return;
    }
    if (t >= r->T) {
        *y = 0.0;
        *yd = 0.0;
        return;
    }
    const double lr = log(r->f1 / r->f0);
    const double f = r->f0 * exp(lr * t / r->T);
    const double phi = TWO_PI * r->f0 * r->T / lr * (exp(lr * t / r->T) - 1.0);
    const double amp = r->V / (TWO_PI * f);
    *y = amp * sin(phi);
    *yd = -amp * lr / r->T * sin(phi) + amp * TWO_PI * f * cos(phi);
}

typedef struct half_roll_sys {
    const ds_vehicle *v;
    const knee *d[2];
    int piece[2];
    const road_def *road;
} half_roll_sys;

/* Suspension deflections (extension positive) and their rates: left x + b_1 phi - x_1, right
 * x - b_2 phi - x_2. */
static void deflections(const ds_vehicle *v, const double y[8], double s[2], double sd[2])
{
    s[0] = y[0] + v->b_1 * y[1] - y[2];
    s[1] = y[0] - v->b_2 * y[1] - y[3];
    sd[0] = y[4] + v->b_1 * y[5] - y[6];
    sd[1] = y[4] - v->b_2 * y[5] - y[7];
}

/* m xdd = -(k s_l + F_l) - (k s_r + F_r); I_x phidd = -b_1 (k s_l + F_l) + b_2 (k s_r + F_r) - k_r phi
 * - arb r; m_1 x1dd = k s_l + F_l + k_t (y - x_1) + arb r / t; m_2 x2dd = k s_r + F_r + k_t (y - x_2)
 * - arb r / t, with r = phi - (x_1 - x_2) / t the body roll relative to the wheels', t = b_1 + b_2. */
static int rhs(double t, const double y[], double dy[], void *params)
{
    const half_roll_sys *h = params;
    const ds_vehicle *v = h->v;
    double s[2], sd[2], road, road_d;
    deflections(v, y, s, sd);
    road_at(h->road, t, &road, &road_d);
    const double fl = v->k * s[0] + piece_force(h->d[0], h->piece[0], sd[0]);
    const double fr = v->k * s[1] + piece_force(h->d[1], h->piece[1], sd[1]);
    const double track = v->b_1 + v->b_2;
    const double rel = y[1] - (y[2] - y[3]) / track;
    for (size_t i = 0; i < 4; i++) {
        dy[i] = y[4 + i];
    }
    dy[4] = (-fl - fr) / v->m;
    dy[5] = (-v->b_1 * fl + v->b_2 * fr - v->k_r * y[1] - v->arb * rel) / v->i_x;
    dy[6] = (fl + v->k_t * (road - y[2]) + v->c_t * (road_d - y[6]) + v->arb * rel / track) / v->m_1;
    dy[7] = (fr + v->k_t * (road - y[3]) + v->c_t * (road_d - y[7]) - v->arb * rel / track) / v->m_2;
    return GSL_SUCCESS;
}

/* 1 if a damper's velocity has left its piece. */
static int left_piece(const half_roll_sys *h, const double y[8])
{
    double s[2], sd[2];
    deflections(h->v, y, s, sd);
    return piece_of(h->d[0], sd[0]) != h->piece[0] || piece_of(h->d[1], sd[1]) != h->piece[1];
}

/* Integrate to each recording instant; a step after which a damper has left its piece is replaced by
 * the step to the crossing, found by bisection on the step length (rk8pd single steps from the step's
 * start), and the damper moves to its neighbouring piece. Road discontinuities (the end of the sweep)
 * are recording instants of their own. out: n samples x 8 states at rate. */
static void reference(const ds_vehicle *v, const knee *dl, const knee *dr, const road_def *road, double rate,
                      size_t n, double *out)
{
    half_roll_sys h = {v, {dl, dr}, {1, 1}, road};
    gsl_odeiv2_system sys = {rhs, NULL, 8, &h};
    gsl_odeiv2_step *st = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 8);
    gsl_odeiv2_control *ctl = gsl_odeiv2_control_standard_new(1e-15, 1e-13, 1.0, 1.0);
    gsl_odeiv2_evolve *ev = gsl_odeiv2_evolve_alloc(8);
    double y[8] = {0}, t = 0.0, hstep = 1e-5;
    /* At rest at t = 0 every damper velocity is 0, a breakpoint: the damper takes the piece its motion
     * enters, by the sign of its acceleration (rebound side when it is 0). */
    {
        double dy[8], s[2], acc[2];
        rhs(0.0, y, dy, &h);
        double a8[8] = {0};
        memcpy(a8 + 4, dy + 4, 4 * sizeof a8[0]);
        deflections(v, a8, s, acc);
        h.piece[0] = acc[0] < 0.0 ? 1 : 2;
        h.piece[1] = acc[1] < 0.0 ? 1 : 2;
    }
    memcpy(out, y, sizeof y);
    for (size_t k = 1; k < n; k++) {
        const double target = (double)k / rate;
        while (t < target) {
            const double stop = road->sweep && t < road->T && road->T < target ? road->T : target;
            double t0 = t, y0[8];
            memcpy(y0, y, sizeof y0);
            int status = gsl_odeiv2_evolve_apply(ev, ctl, st, &sys, &t, stop, &hstep, y);
            assert_int_equal(status, GSL_SUCCESS);
            if (!left_piece(&h, y)) {
                continue;
            }
            /* bisect the step for the first instant a damper leaves its piece */
            double lo = 0.0, hi = t - t0, yc[8], yerr[8];
            while (hi - lo > 1e-15) {
                double mid = 0.5 * (lo + hi);
                memcpy(yc, y0, sizeof yc);
                gsl_odeiv2_step_reset(st);
                assert_int_equal(gsl_odeiv2_step_apply(st, t0, mid, yc, yerr, NULL, NULL, &sys), GSL_SUCCESS);
                if (left_piece(&h, yc)) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            memcpy(yc, y0, sizeof yc);
            gsl_odeiv2_step_reset(st);
            assert_int_equal(gsl_odeiv2_step_apply(st, t0, hi, yc, yerr, NULL, NULL, &sys), GSL_SUCCESS);
            memcpy(y, yc, sizeof y);
            t = t0 + hi;
            double s[2], sd[2];
            deflections(v, y, s, sd);
            h.piece[0] = piece_of(dl, sd[0]);
            h.piece[1] = piece_of(dr, sd[1]);
            gsl_odeiv2_evolve_reset(ev);
        }
        memcpy(out + 8 * k, y, sizeof y);
    }
    gsl_odeiv2_evolve_free(ev);
    gsl_odeiv2_control_free(ctl);
    gsl_odeiv2_step_free(st);
}

static void compare_run(int sweep)
{
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    v.m = 903.2;
    v.i_x = 790.4;
    v.m_1 = 41.3;
    v.m_2 = 45.9;
    v.k = 23800.0;
    v.b_1 = 0.66;
    v.b_2 = 0.74;
    v.k_r = 1500.0;
    v.arb = 8200.0;
    ds_model md;
    assert_int_equal(ds_model_build(&md, &v, NULL), DS_OK);
    const knee kl = {3000.0, 1200.0, 0.1, 1500.0, 600.0, 0.1};
    const knee kr = {2400.0, 900.0, 0.06, 1800.0, 700.0, 0.12};
    ds_damper d[2];
    ds_damper_side lr = {kl.ls_r, kl.hs_r, kl.knee_r}, lc = {kl.ls_c, kl.hs_c, kl.knee_c};
    ds_damper_side rr = {kr.ls_r, kr.hs_r, kr.knee_r}, rc = {kr.ls_c, kr.hs_c, kr.knee_c};
    assert_int_equal(ds_damper_knee(&d[0], &lr, &lc, NULL), DS_OK);
    assert_int_equal(ds_damper_knee(&d[1], &rr, &rc, NULL), DS_OK);
    road_def rd;
    ds_road road;
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    if (sweep) {
        rd = (road_def){1, 0.0, 0.5, 10.0, 8.0, 0.3};
        assert_int_equal(ds_road_sweep(&road, rd.f0, rd.f1, rd.T, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, rd.V, NULL),
                         DS_OK);
        opt.duration = 9.0;
    } else {
        rd = (road_def){0, 0.05, 0, 0, 0, 0};
        assert_int_equal(ds_road_step(&road, rd.A, 0.0, NULL), DS_OK);
        opt.duration = 3.0;
    }
    ds_channels *ch = NULL;
    assert_int_equal(ds_simulate(&md, d, 2, &road, &opt, &ch, NULL), DS_OK);
    size_t n = ch->n;
    double *ref = malloc(n * 8 * sizeof *ref);
    assert_non_null(ref);
    reference(&v, &kl, &kr, &rd, opt.rate, n, ref);
    const char *names[8] = {"bounce_displacement",   "roll",           "left_wheel_displacement",
                            "right_wheel_displacement", "bounce_velocity", "roll_rate",
                            "left_wheel_velocity",   "right_wheel_velocity"};
    for (size_t c = 0; c < 8; c++) {
        const double *x = ds_channels_get(ch, names[c]);
        assert_non_null(x);
        double peak = 0.0, worst = 0.0;
        for (size_t i = 0; i < n; i++) {
            peak = fmax(peak, fabs(ref[8 * i + c]));
            worst = fmax(worst, fabs(x[i] - ref[8 * i + c]));
        }
        ds_check_abs(worst / peak, 0.0, TOL_TRAJECTORY, "%s %s: largest difference / peak", sweep ? "sweep" : "step",
                     names[c]);
    }
    /* the two curves differ, and it shows: roll is excited although the road is the same under both wheels
     * and the car (apart from its curves and geometry) is near symmetric */
    const double *fl = ds_channels_get(ch, "left_damper_force"), *fr = ds_channels_get(ch, "right_damper_force");
    double diff = 0.0;
    for (size_t i = 0; i < n; i++) {
        diff = fmax(diff, fabs(fl[i] - fr[i]));
    }
    assert_true(diff > 100.0);
    free(ref);
    ds_channels_free(ch);
}

static void half_roll_different_curves_step_matches_event_located_rk8pd(void **state)
{
    (void)state;
    compare_run(0);
}

static void half_roll_different_curves_sweep_matches_event_located_rk8pd(void **state)
{
    (void)state;
    compare_run(1);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(half_roll_different_curves_step_matches_event_located_rk8pd),
        cmocka_unit_test(half_roll_different_curves_sweep_matches_event_located_rk8pd),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
