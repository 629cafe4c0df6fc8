/* test_stepinfo.c: step metrics against the under-damped 2nd-order step in closed form
 * y = 1 - e^{-zeta w t}(cos(wd t) + zeta/sqrt(1-zeta^2) sin(wd t)): overshoot and peak time from their
 * formulas, rise and settling times from bisection on the closed form (not on the samples), plus
 * run-level metrics on hand-made channels of a quarter car and a half-roll car.
 * SPDX-License-Identifier: MIT */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <dampspec/damper.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/stepinfo.h>

#include "ds_check.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define RATE 10000.0  /* [Hz] sampling of the closed form (the brief's 10 kHz) */
#define H (1.0 / RATE)
#define ZETA 0.3183
#define WN 8.6081     /* [rad/s] */
#define DURATION 6.0  /* [s]: settles (4/(zeta wn) ~ 1.5 s) well inside */
/* Bisection on the closed form to this absolute time accuracy [s]; far below the sampling effects. */
#define BISECT_TOL 1e-13

static double wd(void)
{
    return WN * sqrt(1.0 - ZETA * ZETA);
}

static double step2(double t)
{
    const double r = ZETA / sqrt(1.0 - ZETA * ZETA);
    return 1.0 - exp(-ZETA * WN * t) * (cos(wd() * t) + r * sin(wd() * t));
}

/* Derivatives of the closed form: y' = (wn^2/wd) e^{-zeta wn t} sin(wd t), and y'' by differentiating it. */
static double step2_d1(double t)
{
    return WN * WN / wd() * exp(-ZETA * WN * t) * sin(wd() * t);
}

static double step2_d2(double t)
{
    const double e = exp(-ZETA * WN * t);
    return WN * WN / wd() * e * (wd() * cos(wd() * t) - ZETA * WN * sin(wd() * t));
}

/* Root of g(t) = y(t) - level on [a, b], with a sign change, by bisection. */
static double bisect(double a, double b, double level)
{
    double ga = step2(a) - level;
    while (b - a > BISECT_TOL) {
        const double m = 0.5 * (a + b);
        const double gm = step2(m) - level;
        if ((gm > 0) == (ga > 0)) {
            a = m;
            ga = gm;
        } else {
            b = m;
        }
    }
    return 0.5 * (a + b);
}

/* Linear interpolation of a crossing between samples misplaces it by at most h^2/8 |y''|/|y'|;
 * twice that covers the variation of y'' and y' over the interval. */
static double crossing_tol(double tc)
{
    return 2.0 * H * H / 8.0 * fabs(step2_d2(tc)) / fabs(step2_d1(tc)) + BISECT_TOL;
}

typedef struct {
    size_t n;
    double *t, *y;
} record;

static record sample(double scale)
{
    record r;
    r.n = (size_t)(DURATION * RATE) + 1;
    r.t = malloc(r.n * sizeof *r.t);
    r.y = malloc(r.n * sizeof *r.y);
    assert_non_null(r.t);
    assert_non_null(r.y);
    for (size_t i = 0; i < r.n; i++) {
        r.t[i] = (double)i / RATE;
        r.y[i] = scale * step2(r.t[i]);
    }
    return r;
}

static void release(record *r)
{
    free(r->t);
    free(r->y);
}

static void overshoot_and_peak_time_match_closed_form(void **state)
{
    (void)state;
    record r = sample(1.0);
    ds_stepinfo info;
    ds_error err;
    assert_int_equal(ds_stepinfo_compute(r.t, r.y, r.n, 1.0, &info, &err), DS_OK);
    /* DESIGN 5: the thesis misprints eq. 2.19; the overshoot is 100 exp(-zeta pi / sqrt(1 - zeta^2)) %. */
    const double os = 100.0 * exp(-ZETA * M_PI / sqrt(1.0 - ZETA * ZETA));
    const double tp = M_PI / wd();
    /* The sampled peak lies within h/2 of tp, so it is low by at most |y''(tp)| (h/2)^2 / 2. */
    const double peak_tol = 0.5 * WN * WN * (1.0 + os / 100.0) * (0.5 * H) * (0.5 * H);
    ds_check_abs(info.overshoot_pct, os, 100.0 * peak_tol, "overshoot %%");
    ds_check_abs(info.peak, 1.0 + os / 100.0, peak_tol, "peak");
    ds_check_abs(info.peak_time, tp, 0.5 * H + 1e-12, "peak time pi/wd");
    ds_check_rel(info.final, 1.0, 0.0, "final");
    ds_check_abs(info.undershoot_pct, 0.0, 0.0, "no undershoot");
    assert_int_equal(info.settled, 1);
    release(&r);
}

static void rise_and_settling_times_match_bisection_on_the_closed_form(void **state)
{
    (void)state;
    record r = sample(1.0);
    ds_stepinfo info;
    assert_int_equal(ds_stepinfo_compute(r.t, r.y, r.n, 1.0, &info, NULL), DS_OK);
    /* Rise: the response increases monotonically on (0, pi/wd), so each level is crossed once there. */
    const double tp = M_PI / wd();
    const double t10 = bisect(0.0, tp, 0.1), t90 = bisect(0.0, tp, 0.9);
    ds_check_abs(info.rise_time, t90 - t10, crossing_tol(t10) + crossing_tol(t90), "rise time");
    /* Settling: walk back from the end on a 1 ms grid (the band is crossed at most twice per period of
     * 2 pi/wd = 0.77 s) to the last instant outside +-2 %, then bisect on the edge crossed. */
    double a = DURATION;
    while (fabs(step2(a) - 1.0) <= 0.02) {
        a -= 1e-3;
    }
    const double edge = step2(a) > 1.0 ? 1.02 : 0.98;
    const double ts = bisect(a, a + 1e-3, edge);
    ds_check_abs(info.settling_time, ts, crossing_tol(ts), "settling time");
    release(&r);
}

static void negative_step_gives_mirrored_metrics(void **state)
{
    (void)state;
    record up = sample(1.0), down = sample(-0.0437);
    ds_stepinfo a, b;
    assert_int_equal(ds_stepinfo_compute(up.t, up.y, up.n, 1.0, &a, NULL), DS_OK);
    assert_int_equal(ds_stepinfo_compute(down.t, down.y, down.n, -0.0437, &b, NULL), DS_OK);
    /* Scaling by -0.0437 rounds each sample once: metrics agree to a few ulps of their own size. */
    ds_check_rel(b.overshoot_pct, a.overshoot_pct, 1e-12, "overshoot");
    ds_check_rel(b.rise_time, a.rise_time, 1e-9, "rise time");
    ds_check_rel(b.settling_time, a.settling_time, 1e-9, "settling time");
    ds_check_rel(b.peak_time, a.peak_time, 0.0, "peak time");
    ds_check_rel(b.peak, -0.0437 * a.peak, 1e-15, "signed peak");
    release(&up);
    release(&down);
}

static void undershoot_and_rise_follow_matlab_on_a_dip(void **state)
{
    (void)state;
    /* A response that dips first: the rise starts at the last 10 % crossing before reaching 90 %. */
    const double t[] = {0.0, 1.0, 2.0, 3.0, 4.0};
    const double y[] = {0.0, -0.2, 0.5, 1.0, 1.0};
    ds_stepinfo info;
    assert_int_equal(ds_stepinfo_compute(t, y, 5, 1.0, &info, NULL), DS_OK);
    ds_check_rel(info.undershoot_pct, 20.0, 1e-14, "undershoot");
    const double t90 = 2.0 + 0.4 / 0.5, t10 = 1.0 + 0.3 / 0.7;
    ds_check_rel(info.rise_time, t90 - t10, 1e-14, "rise time from last 10 %% crossing");
    /* Last sample outside the band is t = 2 (0.5); the exit on the lower edge 0.98 is at 2 + 0.48/0.5. */
    ds_check_rel(info.settling_time, 2.0 + 0.48 / 0.5, 1e-14, "settling time");
}

static void unfinished_responses_report_nan(void **state)
{
    (void)state;
    const double t[] = {0.0, 0.1, 0.2, 0.3};
    const double slow[] = {0.0, 0.3, 0.6, 0.85};
    ds_stepinfo info;
    assert_int_equal(ds_stepinfo_compute(t, slow, 4, 1.0, &info, NULL), DS_OK);
    assert_true(isnan(info.rise_time));
    assert_true(isnan(info.settling_time));
    assert_int_equal(info.settled, 0);
    const double flat[] = {1.001, 0.999, 1.0, 1.01};
    assert_int_equal(ds_stepinfo_compute(t, flat, 4, 1.0, &info, NULL), DS_OK);
    ds_check_abs(info.settling_time, 0.0, 0.0, "inside the band from the start");
    assert_int_equal(info.settled, 1);
    ds_check_abs(info.rise_time, 0.0, 0.0, "starts above 90 %%");
}

static void expect_einval(ds_status s, const ds_error *err, const char *param, const char *needle)
{
    assert_int_equal(s, DS_EINVAL);
    assert_string_equal(err->param, param);
    if (strstr(err->msg, needle) == NULL) {
        print_error("message '%s' lacks '%s'\n", err->msg, needle);
        fail();
    }
}

static void bad_records_are_refused_naming_the_parameter(void **state)
{
    (void)state;
    const double t[] = {0.0, 0.1, 0.1};
    const double y[] = {0.0, 0.5, NAN};
    const double t_ok[] = {0.0, 0.1, 0.2};
    const double y_ok[] = {0.0, 0.5, 1.0};
    ds_stepinfo info, before;
    memset(&info, 0x77, sizeof info);
    before = info;
    ds_error err;
    expect_einval(ds_stepinfo_compute(t_ok, y_ok, 1, 1.0, &info, &err), &err, "n", "1 samples");
    expect_einval(ds_stepinfo_compute(t_ok, y_ok, 3, 0.0, &info, &err), &err, "y_final", "final value 0");
    expect_einval(ds_stepinfo_compute(t, y_ok, 3, 1.0, &info, &err), &err, "t", "t[2] = 0.1 s");
    expect_einval(ds_stepinfo_compute(t_ok, y, 3, 1.0, &info, &err), &err, "y", "y[2] = nan");
    expect_einval(ds_stepinfo_compute(NULL, y_ok, 3, 1.0, &info, &err), &err, "t", "NULL");
    assert_int_equal(memcmp(&info, &before, sizeof info), 0);
}

/* ---- run-level metrics on hand-made channels ------------------------------------------------------ */

typedef struct {
    ds_channels ch;
    size_t cap;
} chan_builder;

static void chan_init(chan_builder *b, size_t n, size_t cap)
{
    memset(b, 0, sizeof *b);
    b->ch.n = n;
    b->ch.rate = RATE;
    b->cap = cap;
    b->ch.data = calloc(n * cap, sizeof(double));
    assert_non_null(b->ch.data);
}

static double *chan_add(chan_builder *b, const char *name, const char *unit)
{
    assert_true(b->ch.n_ch < b->cap);
    const size_t c = b->ch.n_ch++;
    b->ch.name[c] = name;
    b->ch.unit[c] = unit;
    return b->ch.data + c * b->ch.n;
}

/* Add the spring k (c.q - d.y)^2 / 2 to K and Kt: K += k c c^T, Kt += k c d^T. */
static void add_spring(ds_model *m, double k, const double c[], const double d[])
{
    for (size_t i = 0; i < m->dof; i++) {
        for (size_t j = 0; j < m->dof; j++) {
            m->K[i][j] += k * c[i] * c[j];
        }
        for (size_t w = 0; w < m->n_wheels; w++) {
            m->Kt[i][w] += k * c[i] * d[w];
        }
    }
}

static ds_model quarter2_by_hand(void)
{
    /* Reference quarter car (DESIGN 5): k_s 22589.2 N/m, k_t 200000 N/m. */
    ds_model m;
    memset(&m, 0, sizeof m);
    m.kind = DS_MODEL_QUARTER2;
    m.dof = 2;
    m.n_wheels = 1;
    m.n_mounts = 1;
    m.has_tyre = 1;
    const double spring[] = {1.0, -1.0}, tyre[] = {0.0, 1.0}, none[] = {0.0}, road[] = {1.0};
    add_spring(&m, 22589.2, spring, none);
    add_spring(&m, 200000.0, tyre, road);
    m.coord[0] = "body";
    m.coord[1] = "wheel";
    m.mount[0] = "";
    m.wheel[0] = "";
    return m;
}

/* Sampled mean square vs its Euler-Maclaurin expansion to h^2: the O(h^4) rest and the quadrature's
 * 1e-13 leave ~1e-12; 1e-10 is the bar (without the h^2 term the gap is 5e-8, so the test has teeth). */
#define RMS_RTOL 1e-10

static double acc_squared(double t, void *params)
{
    (void)params;
    return step2_d2(t) * step2_d2(t);
}

static void quarter_car_metrics_use_the_step_height_as_final(void **state)
{
    (void)state;
    const double A = 0.0613;
    const size_t n = (size_t)(DURATION * RATE) + 1;
    chan_builder b;
    chan_init(&b, n, 12);
    double *t = chan_add(&b, "time", "s");
    double *x = chan_add(&b, "body_displacement", "m");
    double *acc = chan_add(&b, "body_acceleration", "m/s^2");
    double *xu = chan_add(&b, "wheel_displacement", "m");
    double *accu = chan_add(&b, "wheel_acceleration", "m/s^2");
    double *travel = chan_add(&b, "travel", "m");
    double *vel = chan_add(&b, "damper_velocity", "m/s");
    double *force = chan_add(&b, "damper_force", "N");
    for (size_t i = 0; i < n; i++) {
        t[i] = (double)i / RATE;
        x[i] = A * step2(t[i]);
        acc[i] = A * step2_d2(t[i]);
        xu[i] = A * step2(3.1 * t[i]);
        accu[i] = A * 3.1 * 3.1 * step2_d2(3.1 * t[i]);
        travel[i] = x[i] - xu[i];
        vel[i] = A * (step2_d1(t[i]) - 3.1 * step2_d1(3.1 * t[i]));
        force[i] = 2113.62 * vel[i];
    }
    travel[1234] = -0.0917; /* known extremes planted in the records */
    travel[4321] = 0.0533;
    const ds_model m = quarter2_by_hand();
    ds_step_metrics sm;
    ds_error err;
    assert_int_equal(ds_step_metrics_compute(&m, &b.ch, A, &sm, &err), DS_OK);
    assert_int_equal(sm.n_bodies, 2);
    assert_int_equal(sm.n_mounts, 1);
    assert_string_equal(sm.body[0].name, "body");
    assert_string_equal(sm.body[1].name, "wheel");
    /* Static equilibrium K q = Kt y solved by LU: the step height to rounding. */
    ds_check_rel(sm.body[0].info.final, A, 8 * DBL_EPSILON, "body final");
    ds_check_rel(sm.body[1].info.final, A, 8 * DBL_EPSILON, "wheel final");
    const double os = 100.0 * exp(-ZETA * M_PI / sqrt(1.0 - ZETA * ZETA));
    const double peak_tol = 0.5 * WN * WN * (1.0 + os / 100.0) * (0.5 * H) * (0.5 * H);
    ds_check_abs(sm.body[0].info.overshoot_pct, os, 100.0 * peak_tol + 1e-9, "body overshoot");
    /* y''(0) = wn^2 is the largest acceleration of the 2nd-order step, sampled exactly at t = 0. */
    ds_check_rel(sm.body[0].peak_acceleration, A * WN * WN, 1e-14, "peak body acceleration");
    ds_check_abs(sm.body[0].peak_acceleration_time, 0.0, 0.0, "at t = 0");
    assert_true(isnan(sm.body[0].peak_jerk)); /* no jerk channel recorded */
    ds_check_rel(sm.body[1].peak_acceleration, A * 3.1 * 3.1 * WN * WN, 1e-14, "peak wheel acceleration");
    ds_check_rel(sm.mount[0].travel_min, -0.0917, 0.0, "travel min");
    ds_check_rel(sm.mount[0].travel_max, 0.0533, 0.0, "travel max");
    assert_string_equal(sm.mount[0].name, "");
    ds_check_rel(sm.mount[0].force_max, 2113.62 * sm.mount[0].velocity_max, 1e-15, "force follows velocity");
    /* RMS acceleration is the root mean square of the n samples. Against the integral: by Euler-Maclaurin
     * h sum f_i = I + h (f(0) + f(T))/2 + h^2/12 (f'(T) - f'(0)) + O(h^4), with I = int_0^T (A y'')^2 dt by
     * GSL quadrature and f'(0) = 2 y''(0) y'''(0) A^2 = -4 zeta wn^5 A^2 (f'(T) ~ 0, the response has died). */
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(100);
    gsl_function fn = {.function = acc_squared, .params = NULL};
    double I, abserr;
    assert_int_equal(gsl_integration_qag(&fn, 0.0, DURATION, 0.0, 1e-13, 100, GSL_INTEG_GAUSS61, ws, &I, &abserr),
                     GSL_SUCCESS);
    gsl_integration_workspace_free(ws);
    const double fd0 = -4.0 * ZETA * pow(WN, 5) * A * A;
    const double mean =
        (A * A * I + H * 0.5 * (acc[0] * acc[0] + acc[n - 1] * acc[n - 1]) - H * H / 12.0 * fd0) / (DURATION + H);
    ds_check_rel(sm.body[0].rms_acceleration, sqrt(mean), RMS_RTOL, "rms body acceleration");

    /* A missing channel is bad input naming that channel. */
    b.ch.name[2] = "body_accel";
    expect_einval(ds_step_metrics_compute(&m, &b.ch, A, &sm, &err), &err, "body_acceleration", "missing");
    expect_einval(ds_step_metrics_compute(&m, &b.ch, 0.0, &sm, &err), &err, "amplitude", "0 m");
    free(b.ch.data);
}

/* Half-roll car [x, phi, x_1, x_2] built from its springs: suspension k at b_1 (left) and -b_2 (right),
 * tyres k_t, anti-roll bar k_r on phi - (x_1 - x_2)/(b_1 + b_2). */
static ds_model half_roll_by_hand(double b1, double b2)
{
    ds_model m;
    memset(&m, 0, sizeof m);
    m.kind = DS_MODEL_HALF_ROLL;
    m.dof = 4;
    m.n_wheels = 2;
    m.n_mounts = 2;
    m.has_tyre = 1;
    const double none[] = {0.0, 0.0};
    const double left[] = {1.0, b1, -1.0, 0.0}, right[] = {1.0, -b2, 0.0, -1.0};
    const double tyre1[] = {0.0, 0.0, 1.0, 0.0}, tyre2[] = {0.0, 0.0, 0.0, 1.0};
    const double road1[] = {1.0, 0.0}, road2[] = {0.0, 1.0};
    const double bar[] = {0.0, 1.0, -1.0 / (b1 + b2), 1.0 / (b1 + b2)};
    add_spring(&m, 22589.2, left, none);
    add_spring(&m, 22589.2, right, none);
    add_spring(&m, 200000.0, tyre1, road1);
    add_spring(&m, 200000.0, tyre2, road2);
    add_spring(&m, 15000.0, bar, none);
    m.coord[0] = "bounce";
    m.coord[1] = "roll";
    m.coord[2] = "left_wheel";
    m.coord[3] = "right_wheel";
    m.angular[1] = 1;
    m.mount[0] = "left";
    m.mount[1] = "right";
    m.wheel[0] = "left";
    m.wheel[1] = "right";
    return m;
}

static void half_roll_finals_come_from_the_static_equilibrium(void **state)
{
    (void)state;
    const double A = 0.0407, b1 = 0.7, b2 = 0.83;
    const double sign_r[] = {-1.0, 1.0}; /* anti-phase, then in-phase */
    for (size_t c = 0; c < 2; c++) {
        /* Rigid motion with every spring unloaded: x_w = y_w, x + b_1 phi = y_1, x - b_2 phi = y_2. */
        const double y1 = A, y2 = sign_r[c] * A;
        const double phi = (y1 - y2) / (b1 + b2), x = (b2 * y1 + b1 * y2) / (b1 + b2);
        const double finals[] = {x, phi, y1, y2};
        const size_t n = 30001; /* 3 s: settles (~1.5 s) inside */
        chan_builder b;
        chan_init(&b, n, 24);
        double *t = chan_add(&b, "time", "s");
        double *road[2] = {chan_add(&b, "left_road", "m"), chan_add(&b, "right_road", "m")};
        const char *disp[] = {"bounce_displacement", "roll", "left_wheel_displacement", "right_wheel_displacement"};
        const char *accn[] = {"bounce_acceleration", "roll_acceleration", "left_wheel_acceleration",
                              "right_wheel_acceleration"};
        double *q[4], *qa[4];
        for (size_t i = 0; i < 4; i++) {
            q[i] = chan_add(&b, disp[i], i == 1 ? "rad" : "m");
            qa[i] = chan_add(&b, accn[i], i == 1 ? "rad/s^2" : "m/s^2");
        }
        double *jerk = chan_add(&b, "bounce_jerk", "m/s^3");
        const char *mnt[] = {"left_travel", "left_damper_velocity", "left_damper_force", "right_travel",
                             "right_damper_velocity", "right_damper_force"};
        for (size_t k = 0; k < 6; k++) {
            double *p = chan_add(&b, mnt[k], "");
            for (size_t i = 0; i < n; i++) {
                p[i] = 0.01 * sin(0.001 * (double)(i * (k + 1)));
            }
        }
        for (size_t i = 0; i < n; i++) {
            t[i] = (double)i / RATE;
            road[0][i] = y1;
            road[1][i] = y2;
            for (size_t k = 0; k < 4; k++) {
                /* Roll on an in-phase step settles at 0: give it a decaying wobble instead. */
                const double shape = finals[k] != 0.0 ? finals[k] * step2(t[i]) : -0.0123 * exp(-t[i]) * sin(5.0 * t[i]);
                q[k][i] = shape;
                qa[k][i] = finals[k] * step2_d2(t[i]);
            }
            jerk[i] = (i == 777) ? -3.5 : 0.25;
        }
        const ds_model m = half_roll_by_hand(b1, b2);
        ds_step_metrics sm;
        ds_error err;
        assert_int_equal(ds_step_metrics_compute(&m, &b.ch, A, &sm, &err), DS_OK);
        assert_int_equal(sm.n_bodies, 4);
        assert_int_equal(sm.n_mounts, 2);
        assert_string_equal(sm.mount[1].name, "right");
        ds_check_rel(sm.body[0].peak_jerk, -3.5, 0.0, "signed peak jerk");
        assert_true(isnan(sm.body[1].peak_jerk));
        /* K here has entries up to 2e5 N/m and a 1/(b1+b2) bar lever: LU keeps 1e-12 of the static values. */
        for (size_t k = 0; k < 4; k++) {
            if (finals[k] != 0.0) {
                ds_check_rel(sm.body[k].info.final, finals[k], 1e-12, "case %zu coordinate %zu final", c, k);
                assert_true(sm.body[k].info.settled);
            }
        }
        if (c == 1) {
            /* In-phase: roll settles at 0, so only its peak is defined. */
            ds_check_abs(sm.body[1].info.final, 0.0, 1e-15, "roll final");
            assert_true(isnan(sm.body[1].info.overshoot_pct));
            assert_true(isnan(sm.body[1].info.rise_time));
            assert_true(sm.body[1].info.peak < 0.0);
        } else {
            assert_true(sm.body[1].info.final > 0.0);
            assert_true(sm.body[0].info.final > 0.0); /* b2 > b1: the bounce coordinate rises a little */
        }
        free(b.ch.data);
    }
}

/* End to end with the simulator (the channel names are the contract between sim.h and this analysis):
 * the 1-DoF car on an ideal step has the closed form of (c s + k)/(m s^2 + c s + k) (DESIGN 5, eq. 2.17
 * with the damper's zero): x = y2(t) + (c/k) y2'(t) with y2 the 2nd-order step above for this car's zeta, wn.
 * Its peak is where x' = 0: tan(wd t) = -2 zeta sqrt(1 - zeta^2)/(1 - 2 zeta^2). */
typedef struct {
    double zeta, wn, wd, ck;
} car1;

static double car1_x(const car1 *c, double t)
{
    const double r = c->zeta / sqrt(1.0 - c->zeta * c->zeta);
    const double e = exp(-c->zeta * c->wn * t);
    const double y2 = 1.0 - e * (cos(c->wd * t) + r * sin(c->wd * t));
    const double y2d = c->wn * c->wn / c->wd * e * sin(c->wd * t);
    return y2 + c->ck * y2d;
}

static double car1_bisect(const car1 *c, double a, double b, double level)
{
    double ga = car1_x(c, a) - level;
    while (b - a > BISECT_TOL) {
        const double m = 0.5 * (a + b);
        const double gm = car1_x(c, m) - level;
        if ((gm > 0) == (ga > 0)) {
            a = m;
            ga = gm;
        } else {
            b = m;
        }
    }
    return 0.5 * (a + b);
}

/* Sampling at 10 kHz: peak value within |x''| (h/2)^2 / 2 (|x''| < 60 m/s^2 per m here), peak time
 * within h/2, crossings within ~h^2 |x''|/|x'| (< 1e-6 s); the exact integrator adds ~1e-12. */
#define E2E_PEAK_ATOL (0.5 * 60.0 * 0.25 * H * H)
#define E2E_CROSSING_ATOL 1e-6

static void quarter1_step_metrics_match_the_closed_form_end_to_end(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER1);
    ds_model m;
    ds_error err;
    assert_int_equal(ds_model_build(&m, &v, &err), DS_OK);
    const double c = 2113.62, A = 0.0613;
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, c, &err), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_step(&road, A, 0.0, &err), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 5.0;
    opt.rate = RATE;
    ds_channels *ch = NULL;
    assert_int_equal(ds_simulate(&m, &d, 1, &road, &opt, &ch, &err), DS_OK);
    ds_step_metrics sm;
    assert_int_equal(ds_step_metrics_compute(&m, ch, A, &sm, &err), DS_OK);
    ds_channels_free(ch);

    car1 cc;
    cc.wn = sqrt(v.k_s / v.m_s);
    cc.zeta = c / (2.0 * sqrt(v.k_s * v.m_s));
    cc.wd = cc.wn * sqrt(1.0 - cc.zeta * cc.zeta);
    cc.ck = c / v.k_s;
    const double z = cc.zeta;
    const double tp = (M_PI - atan2(2.0 * z * sqrt(1.0 - z * z), 1.0 - 2.0 * z * z)) / cc.wd;
    const double os = 100.0 * (car1_x(&cc, tp) - 1.0);
    assert_int_equal(sm.n_bodies, 1);
    ds_check_rel(sm.body[0].info.final, A, 8 * DBL_EPSILON, "final");
    ds_check_abs(sm.body[0].info.overshoot_pct, os, 100.0 * E2E_PEAK_ATOL, "overshoot of the car with its zero");
    ds_check_abs(sm.body[0].info.peak_time, tp, 0.5 * H + 1e-9, "peak time");
    const double t10 = car1_bisect(&cc, 0.0, tp, 0.1), t90 = car1_bisect(&cc, 0.0, tp, 0.9);
    ds_check_abs(sm.body[0].info.rise_time, t90 - t10, 2 * E2E_CROSSING_ATOL, "rise time");
    double a = 5.0;
    while (fabs(car1_x(&cc, a) - 1.0) <= 0.02) {
        a -= 1e-3;
    }
    const double ts = car1_bisect(&cc, a, a + 1e-3, car1_x(&cc, a) > 1.0 ? 1.02 : 0.98);
    ds_check_abs(sm.body[0].info.settling_time, ts, E2E_CROSSING_ATOL, "settling time");
    assert_int_equal(sm.n_mounts, 1);
    /* Travel x - y starts at -A (the road jumps, the body has not moved yet). */
    ds_check_rel(sm.mount[0].travel_min, -A, 1e-12, "travel min");
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(overshoot_and_peak_time_match_closed_form),
        cmocka_unit_test(rise_and_settling_times_match_bisection_on_the_closed_form),
        cmocka_unit_test(negative_step_gives_mirrored_metrics),
        cmocka_unit_test(undershoot_and_rise_follow_matlab_on_a_dip),
        cmocka_unit_test(unfinished_responses_report_nan),
        cmocka_unit_test(bad_records_are_refused_naming_the_parameter),
        cmocka_unit_test(quarter_car_metrics_use_the_step_height_as_final),
        cmocka_unit_test(half_roll_finals_come_from_the_static_equilibrium),
        cmocka_unit_test(quarter1_step_metrics_match_the_closed_form_end_to_end),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
