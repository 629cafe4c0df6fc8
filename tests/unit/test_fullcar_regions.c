/* test_fullcar_regions.c: the exact integrator on the whole car with non-linear curves at all four corners.
 * A full car (CoG off centre, anti-roll bars, its own springs and wheels per axle) with different knee
 * curves front and rear, and with 255-point dyno tables at every corner (about 4e9 region codes, which a
 * dense region table could not hold), simulated by the library against an independent integration of
 * its equations written out here from the corner forces: GSL's rk8pd at tight tolerances with each
 * damper held on one straight piece of its curve, every breakpoint crossing located by bisection on the
 * step (event location) and the rear axle's road delayed by the wheelbase / speed, on a step and a sweep.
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
 * step) and crossing instants (to 1e-15 s) put its own error far below this bar (the 1e-6). */
#define TOL_TRAJECTORY                                                                                                 \
    1e-6 /* measured (largest difference / peak over the 14 states): knee step 1.4e-12,                                \
            knee sweep 1.9e-12, tables 1.3e-9 (the reference's thousands of bisected                                   \
            crossings); the sweep was 2.2e-5 while a delayed wheel's event could be taken                              \
            on the wrong side of itself by rounding (sim.c wheel_jet) */

#define NS 14      /* state: q = [x, theta, phi, x_fl, x_fr, x_rl, x_rr] and its rates */
#define MAX_BP 256 /* breakpoints of one reference curve */
#define TABLE_POINTS 255

static const double TWO_PI = 6.283185307179586476925286766559;

/* A piecewise-linear curve written out from its definition (not from the library's derived form):
 * breakpoints b[0..nb) and on piece p (between b[p-1] and b[p]) F = s[p] v + o[p]. */
typedef struct curve {
    size_t nb;
    double b[MAX_BP];
    double s[MAX_BP + 1], o[MAX_BP + 1];
} curve;

/* Knee curve per direction: F = ls v up to the knee, then hs beyond; compression mirrored. */
static void knee_curve(curve *c, double ls_r, double hs_r, double kn_r, double ls_c, double hs_c, double kn_c)
{
    c->nb = 3;
    c->b[0] = -kn_c;
    c->b[1] = 0.0;
    c->b[2] = kn_r;
    c->s[0] = hs_c;
    c->o[0] = -ls_c * kn_c + hs_c * kn_c; /* through (-kn_c, -ls_c kn_c) */
    c->s[1] = ls_c;
    c->o[1] = 0.0;
    c->s[2] = ls_r;
    c->o[2] = 0.0;
    c->s[3] = hs_r;
    c->o[3] = ls_r * kn_r - hs_r * kn_r;
}

/* A table: the line through neighbouring points, the end segments extended. */
static void table_curve(curve *c, const double v[], const double f[], size_t n)
{
    c->nb = n - 2;
    for (size_t i = 1; i + 1 < n; i++) {
        c->b[i - 1] = v[i];
    }
    for (size_t p = 0; p + 1 < n; p++) {
        c->s[p] = (f[p + 1] - f[p]) / (v[p + 1] - v[p]);
        c->o[p] = f[p] - c->s[p] * v[p];
    }
}

static int piece_of(const curve *c, double v)
{
    size_t lo = 0, hi = c->nb; /* count of breakpoints <= v */
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (c->b[mid] <= v) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    return (int)lo;
}

/* Road: a step of A at t = 0, or a log sweep f0 -> f1 over T at constant velocity V (zero after T). */
typedef struct road_def {
    int sweep;
    double A, f0, f1, T, V;
} road_def;

/* The road at t on the branch that holds at t_branch (an instant inside the same interval between road
 * events): a step that ends on an event sees the limit from its own side, as the exact solution does. */
static void road_at(const road_def *r, double t, double t_branch, double *y, double *yd)
{
    *y = 0.0;
    *yd = 0.0;
    if (t_branch < 0.0) {
        return;
    }
    if (!r->sweep) {
        *y = r->A;
        return;
    }
    if (t_branch >= r->T) {
        return;
    }
    const double lr = log(r->f1 / r->f0);
    const double f = r->f0 * exp(lr * t / r->T);
    const double phi = TWO_PI * r->f0 * r->T / lr * (exp(lr * t / r->T) - 1.0);
    const double amp = r->V / (TWO_PI * f);
    *y = amp * sin(phi);
    *yd = -amp * lr / r->T * sin(phi) + amp * TWO_PI * f * cos(phi);
}

typedef struct full_sys {
    const ds_vehicle *v;
    double xc[4], yc[4]; /* corner positions: forward of and left of the CoG [m] */
    double k[4], mu[4], delay[4];
    const curve *d[4];
    int piece[4];
    const road_def *road;
    double t_branch; /* an instant inside the current interval between road events [s] */
} full_sys;

static void setup(full_sys *h, const ds_vehicle *v, const curve *d[4], const road_def *road)
{
    memset(h, 0, sizeof *h);
    h->v = v;
    h->road = road;
    const double wheelbase_delay = (v->a + v->b) / v->speed;
    for (size_t c = 0; c < 4; c++) {
        const int front = c < 2, left = c % 2 == 0;
        const double track = front ? v->t_f : v->t_r;
        h->xc[c] = front ? v->a : -v->b;
        h->yc[c] = (left ? 0.5 : -0.5) * track - v->y_cg;
        h->k[c] = front ? v->k_front : v->k_rear;
        h->mu[c] = front ? v->mu_front : v->mu_rear;
        h->delay[c] = front ? 0.0 : wheelbase_delay;
        h->d[c] = d[c];
    }
}

/* Suspension extension at each corner (body point x - x_c theta + y_c phi above its wheel) and its rate. */
static void deflections(const full_sys *h, const double y[NS], double s[4], double sd[4])
{
    for (size_t c = 0; c < 4; c++) {
        s[c] = y[0] - h->xc[c] * y[1] + h->yc[c] * y[2] - y[3 + c];
        sd[c] = y[7] - h->xc[c] * y[8] + h->yc[c] * y[9] - y[10 + c];
    }
}

/* Corner force f_c = k_c s_c + F_c(sd_c) pulls body and wheel together. Body: m xdd = -sum f_c,
 * I_y thdd = sum x_c f_c, I_x phdd = -sum y_c f_c - sum_axles arb r; wheel c: mu_c xdd_c = f_c +
 * k_t (y_c - x_c) + c_t (ydot_c - xdot_c) + the bar's share: r = phi - (x_left - x_right) / track is the
 * body's roll relative to the axle's wheels, potential arb r^2 / 2, so the left wheel gets +arb r / track
 * and the right -arb r / track. */
static int rhs(double t, const double y[], double dy[], void *params)
{
    const full_sys *h = params;
    const ds_vehicle *v = h->v;
    double s[4], sd[4], f[4];
    deflections(h, y, s, sd);
    double qdd[7] = {0};
    for (size_t c = 0; c < 4; c++) {
        const curve *d = h->d[c];
        const int p = h->piece[c];
        f[c] = h->k[c] * s[c] + d->s[p] * sd[c] + d->o[p];
        qdd[0] -= f[c];
        qdd[1] += h->xc[c] * f[c];
        qdd[2] -= h->yc[c] * f[c];
        double r, rd;
        road_at(h->road, t - h->delay[c], h->t_branch - h->delay[c], &r, &rd);
        qdd[3 + c] = f[c] + v->k_t * (r - y[3 + c]) + v->c_t * (rd - y[10 + c]);
    }
    const double arb[2] = {v->arb_front, v->arb_rear}, track[2] = {v->t_f, v->t_r};
    for (size_t a = 0; a < 2; a++) {
        const double rel = y[2] - (y[3 + 2 * a] - y[4 + 2 * a]) / track[a];
        qdd[2] -= arb[a] * rel;
        qdd[3 + 2 * a] += arb[a] * rel / track[a];
        qdd[4 + 2 * a] -= arb[a] * rel / track[a];
    }
    const double mass[7] = {v->m, v->i_y, v->i_x, h->mu[0], h->mu[1], h->mu[2], h->mu[3]};
    for (size_t i = 0; i < 7; i++) {
        dy[i] = y[7 + i];
        dy[7 + i] = qdd[i] / mass[i];
    }
    return GSL_SUCCESS;
}

static int left_piece(const full_sys *h, const double y[NS])
{
    double s[4], sd[4];
    deflections(h, y, s, sd);
    for (size_t c = 0; c < 4; c++) {
        if (piece_of(h->d[c], sd[c]) != h->piece[c]) {
            return 1;
        }
    }
    return 0;
}

/* Pieces at an instant where a damper may sit on a breakpoint (rest, a road event): the piece its
 * velocity is in, or at a breakpoint exactly the one its acceleration moves it into. */
static void choose_pieces(full_sys *h, double t, const double y[NS])
{
    double s[4], sd[4], acc[4], dy[NS], a14[NS] = {0};
    deflections(h, y, s, sd);
    for (size_t c = 0; c < 4; c++) {
        h->piece[c] = piece_of(h->d[c], sd[c]);
    }
    rhs(t, y, dy, h);
    memcpy(a14 + 7, dy + 7, 7 * sizeof a14[0]);
    deflections(h, a14, s, acc);
    for (size_t c = 0; c < 4; c++) {
        const int p = h->piece[c];
        if (p > 0 && sd[c] == h->d[c]->b[p - 1] && acc[c] < 0.0) {
            h->piece[c] = p - 1;
        }
    }
}

/* Integrate to each recording instant, stopping at the road's discontinuities (each axle's step, or its
 * sweep's start and end); a step after which a damper has left its piece is replaced by the step to the
 * crossing, found by bisection on the step length (rk8pd single steps from the step's start). */
static void reference(full_sys *h, double rate, size_t n, double *out)
{
    gsl_odeiv2_system sys = {rhs, NULL, NS, h};
    gsl_odeiv2_step *st = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, NS);
    gsl_odeiv2_control *ctl = gsl_odeiv2_control_standard_new(1e-15, 1e-13, 1.0, 1.0);
    gsl_odeiv2_evolve *ev = gsl_odeiv2_evolve_alloc(NS);
    double events[4];
    size_t n_events = 0;
    events[n_events++] = h->delay[2]; /* rear axle's step or sweep start */
    if (h->road->sweep) {
        events[n_events++] = h->road->T;
        events[n_events++] = h->road->T + h->delay[2];
    }
    double y[NS] = {0}, t = 0.0, hstep = 1e-5;
    h->t_branch = 0.5 * events[0];
    choose_pieces(h, 0.0, y);
    memcpy(out, y, sizeof y);
    for (size_t k = 1; k < n; k++) {
        const double target = (double)k / rate;
        while (t < target) {
            double stop = target, next = INFINITY;
            for (size_t e = 0; e < n_events; e++) {
                if (events[e] > t && events[e] < next) {
                    next = events[e];
                }
            }
            stop = next < stop ? next : stop;
            h->t_branch = isfinite(next) ? 0.5 * (t + next) : t + 1.0;
            double t0 = t, y0[NS];
            memcpy(y0, y, sizeof y0);
            int status = gsl_odeiv2_evolve_apply(ev, ctl, st, &sys, &t, stop, &hstep, y);
            assert_int_equal(status, GSL_SUCCESS);
            if (!left_piece(h, y)) {
                if (t == next) {
                    /* a road event: the input changes there; the branch after it decides the pieces */
                    double after = INFINITY;
                    for (size_t e = 0; e < n_events; e++) {
                        if (events[e] > t && events[e] < after) {
                            after = events[e];
                        }
                    }
                    h->t_branch = isfinite(after) ? 0.5 * (t + after) : t + 1.0;
                    choose_pieces(h, t, y);
                    gsl_odeiv2_evolve_reset(ev);
                }
                continue;
            }
            double lo = 0.0, hi = t - t0, yc[NS], yerr[NS];
            while (hi - lo > 1e-15) {
                double mid = 0.5 * (lo + hi);
                memcpy(yc, y0, sizeof yc);
                gsl_odeiv2_step_reset(st);
                assert_int_equal(gsl_odeiv2_step_apply(st, t0, mid, yc, yerr, NULL, NULL, &sys), GSL_SUCCESS);
                if (left_piece(h, yc)) {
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
            double s[4], sd[4];
            deflections(h, y, s, sd);
            for (size_t c = 0; c < 4; c++) {
                h->piece[c] = piece_of(h->d[c], sd[c]);
            }
            gsl_odeiv2_evolve_reset(ev);
        }
        memcpy(out + NS * k, y, sizeof y);
    }
    gsl_odeiv2_evolve_free(ev);
    gsl_odeiv2_control_free(ctl);
    gsl_odeiv2_step_free(st);
}

/* The car: off-centre CoG, its own axle springs, wheels and bars; speed 24 m/s (delay 0.11 s). */
static void car(ds_vehicle *v)
{
    ds_vehicle_default(v, DS_MODEL_FULL);
    v->m = 1688.4;
    v->i_x = 571.3;
    v->i_y = 2390.7;
    v->a = 1.17;
    v->b = 1.47;
    v->t_f = 1.56;
    v->t_r = 1.52;
    v->y_cg = 0.027;
    v->k_front = 27400.0;
    v->k_rear = 23100.0;
    v->mu_front = 44.6;
    v->mu_rear = 39.8;
    v->arb_front = 14200.0;
    v->arb_rear = 5300.0;
    v->speed = 24.0;
}

/* Simulate with the library and compare every coordinate and rate with the reference, relative to
 * each channel's peak. Returns the library's stats. */
static void compare(const ds_vehicle *v, const ds_damper lib[4], const curve *ref[4], const road_def *rd,
                    double duration, ds_sim_stats *stats)
{
    ds_model md;
    assert_int_equal(ds_model_build(&md, v, NULL), DS_OK);
    ds_road road;
    if (rd->sweep) {
        assert_int_equal(ds_road_sweep(&road, rd->f0, rd->f1, rd->T, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, rd->V, NULL),
                         DS_OK);
    } else {
        assert_int_equal(ds_road_step(&road, rd->A, 0.0, NULL), DS_OK);
    }
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = duration;
    ds_sim *s = ds_sim_alloc(&md, lib, 4, &road, &opt, NULL);
    assert_non_null(s);
    ds_channels *ch = NULL;
    assert_int_equal(ds_sim_run(s, &ch, NULL), DS_OK);
    ds_sim_get_stats(s, stats);
    ds_sim_free(s);
    const size_t n = ch->n;
    double *out = malloc(n * NS * sizeof *out);
    assert_non_null(out);
    full_sys h;
    setup(&h, v, ref, rd);
    reference(&h, opt.rate, n, out);
    static const char *const names[NS] = {"bounce_displacement",
                                          "pitch",
                                          "roll",
                                          "fl_wheel_displacement",
                                          "fr_wheel_displacement",
                                          "rl_wheel_displacement",
                                          "rr_wheel_displacement",
                                          "bounce_velocity",
                                          "pitch_rate",
                                          "roll_rate",
                                          "fl_wheel_velocity",
                                          "fr_wheel_velocity",
                                          "rl_wheel_velocity",
                                          "rr_wheel_velocity"};
    for (size_t c = 0; c < NS; c++) {
        const double *x = ds_channels_get(ch, names[c]);
        assert_non_null(x);
        double peak = 0.0, worst = 0.0;
        for (size_t i = 0; i < n; i++) {
            peak = fmax(peak, fabs(out[NS * i + c]));
            worst = fmax(worst, fabs(x[i] - out[NS * i + c]));
        }
        assert_true(peak > 0.0);
        ds_check_abs(worst / peak, 0.0, TOL_TRAJECTORY, "%s %s: largest difference / peak",
                     rd->sweep ? "sweep" : "step", names[c]);
    }
    free(out);
    ds_channels_free(ch);
}

/* Front: firm rebound, soft compression; rear: softer, its knees elsewhere. */
static void knee_pair(ds_damper lib[4], curve ref[2])
{
    ds_damper_side fr = {3300.0, 1250.0, 0.11}, fc = {1700.0, 650.0, 0.07};
    ds_damper_side rr = {2500.0, 900.0, 0.06}, rc = {1300.0, 720.0, 0.13};
    assert_int_equal(ds_damper_knee(&lib[0], &fr, &fc, NULL), DS_OK);
    assert_int_equal(ds_damper_knee(&lib[2], &rr, &rc, NULL), DS_OK);
    lib[1] = lib[0];
    lib[3] = lib[2];
    knee_curve(&ref[0], fr.ls, fr.hs, fr.knee, fc.ls, fc.hs, fc.knee);
    knee_curve(&ref[1], rr.ls, rr.hs, rr.knee, rc.ls, rc.hs, rc.knee);
}

static void knee_curves_front_and_rear_step_matches_event_located_rk8pd(void **state)
{
    (void)state;
    ds_vehicle v;
    car(&v);
    ds_damper lib[4];
    curve kc[2];
    knee_pair(lib, kc);
    const curve *ref[4] = {&kc[0], &kc[0], &kc[1], &kc[1]};
    road_def rd = {0, 0.047, 0, 0, 0, 0};
    ds_sim_stats st;
    compare(&v, lib, ref, &rd, 2.5, &st);
    assert_true(st.crossings > 20); /* the knees are crossed, front and rear */
}

static void knee_curves_front_and_rear_sweep_matches_event_located_rk8pd(void **state)
{
    (void)state;
    ds_vehicle v;
    car(&v);
    ds_damper lib[4];
    curve kc[2];
    knee_pair(lib, kc);
    const curve *ref[4] = {&kc[0], &kc[0], &kc[1], &kc[1]};
    road_def rd = {1, 0.0, 0.5, 12.0, 8.0, 0.3};
    ds_sim_stats st;
    compare(&v, lib, ref, &rd, 9.0, &st);
    assert_true(st.crossings > 200);
}

/* Dyno tables of 255 points (254 breakpoints, 255 pieces) at every corner, different per axle: a dense
 * table of every combination would need 255^4 = 4.2e9 entries; the run visits a few thousand. */
static void dyno_tables(ds_damper lib[4], curve ref[2])
{
    static double v[TABLE_POINTS], f[2][TABLE_POINTS];
    for (size_t i = 0; i < TABLE_POINTS; i++) {
        v[i] = i == (TABLE_POINTS - 1) / 2 ? 0.0 : -1.5 + 3.0 * (double)i / (double)(TABLE_POINTS - 1);
        const double x = v[i];
        /* digressive curves, firmer in rebound; front and rear differ */
        f[0][i] = x > 0.0 ? 2900.0 * x / (1.0 + x / 0.21) : 1450.0 * x / (1.0 - x / 0.33);
        f[1][i] = x > 0.0 ? 2300.0 * x / (1.0 + x / 0.17) : 1650.0 * x / (1.0 - x / 0.26);
    }
    assert_int_equal(ds_damper_table(&lib[0], v, f[0], TABLE_POINTS, NULL), DS_OK);
    assert_int_equal(ds_damper_table(&lib[2], v, f[1], TABLE_POINTS, NULL), DS_OK);
    lib[1] = lib[0];
    lib[3] = lib[2];
    table_curve(&ref[0], v, f[0], TABLE_POINTS);
    table_curve(&ref[1], v, f[1], TABLE_POINTS);
}

static void dyno_tables_at_four_corners_step_matches_event_located_rk8pd(void **state)
{
    (void)state;
    ds_vehicle v;
    car(&v);
    ds_damper lib[4];
    curve tc[2];
    dyno_tables(lib, tc);
    const curve *ref[4] = {&tc[0], &tc[0], &tc[1], &tc[1]};
    road_def rd = {0, 0.047, 0, 0, 0, 0};
    ds_sim_stats st;
    compare(&v, lib, ref, &rd, 1.5, &st);
    assert_true(st.crossings > 1000);
    assert_true(st.region_flushes > 0); /* more regions than the cache holds: it started afresh */
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(knee_curves_front_and_rear_step_matches_event_located_rk8pd),
        cmocka_unit_test(knee_curves_front_and_rear_sweep_matches_event_located_rk8pd),
        cmocka_unit_test(dyno_tables_at_four_corners_step_matches_event_located_rk8pd),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
