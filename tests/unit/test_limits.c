/* test_limits.c: the car's limits in the exact simulator against independent truths. Tyre lift-off on a
 * drop deeper than the static tyre deflection against an integration of the same contact model by GSL's
 * rk8pd at 1e-13 with the contact switches located by bisection (written here, sharing no code with the
 * simulator); the total tyre load never below zero and the flight phases starting and ending where road and
 * wheel meet, on every model with tyres; the energy balance with flight and stops; stop travel against gap
 * + force / K with the stop force inferred from the body's equation of motion; the static loads; bad input.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <dampspec/damper.h>
#include <dampspec/limits.h>
#include <dampspec/model.h>
#include <dampspec/ride.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>

#include "ds_check.h"

/* rk8pd at epsabs = epsrel = 1e-13 and bisection to 1e-15 s against switches located to 1e-14 of a step.
 * The bar is 1e-6; measured 6e-16 s on the event times and 3e-15 of the static load on the loads,
 * so these keep a wide margin for other machines' rounding while still failing on any modelling change. */
#define EVENT_TIME_ATOL 1e-9
/* Peak landing load and the load history against the reference, relative to the static load. */
#define LOAD_RTOL 1e-6
/* A total load "never below zero": rounding of S + variation, a few ulps of the static load. */
#define LOAD_ROUNDING (1e-12)
/* Road and wheel meet at touch-down: the compression at the located instant, to rounding of metres. */
#define CONTACT_ATOL 1e-12
/* Simpson's rule at 100 kHz over the kinks of F v and the contact switches: about 1e-8 of the turnover. */
#define ENERGY_RTOL 1e-6
/* Stop force inferred from the body's equation of motion: rounding of N-sized terms over K [m]. */
#define STOP_TRAVEL_ATOL 1e-9

static const double c_ref = 2113.62; /* thesis Table 3.2 [N s/m] */

static void quarter2(ds_model *m, double c_t)
{
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    v.c_t = c_t;
    assert_int_equal(ds_model_build(m, &v, NULL), DS_OK);
}

static ds_channels *run(const ds_model *m, const ds_damper *d, const ds_road *r, const ds_sim_options *opt)
{
    ds_damper dd[DS_MAX_MOUNTS] = {*d, *d, *d, *d};
    ds_channels *ch = NULL;
    ds_error err;
    ds_status st = ds_simulate(m, dd, m->n_mounts, r, opt, &ch, &err);
    if (st != DS_OK) {
        print_error("ds_simulate: %s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    return ch;
}

/* ---- the reference: the same contact model integrated by GSL ---- */

typedef struct ref_car {
    double ms, mu, ks, kt, ct, c, S; /* S: static tyre load (m_s + m_u) g */
    double A, T;                     /* ramped step: y = A t / T on [0, T), A after */
    int contact;
} ref_car;

static void ref_road(const ref_car *p, double t, double *y, double *yd)
{
    if (t < p->T) {
        *y = p->A * t / p->T;
        *yd = p->A / p->T;
    } else {
        *y = p->A;
        *yd = 0.0;
    }
}

/* Total tyre load the linear tyre would carry, and k_t times its compression. */
static void ref_tyre(const ref_car *p, double t, const double s[], double *load, double *comp)
{
    double y, yd;
    ref_road(p, t, &y, &yd);
    *comp = p->S + p->kt * (y - s[1]);
    *load = *comp + p->ct * (yd - s[3]);
}

static int ref_rhs(double t, const double s[], double ds[], void *params)
{
    const ref_car *p = params;
    double load, comp;
    ref_tyre(p, t, s, &load, &comp);
    double tyre = p->contact ? load : 0.0; /* total load, >= 0 in contact */
    double spring = p->ks * (s[0] - s[1]) + p->c * (s[2] - s[3]);
    ds[0] = s[2];
    ds[1] = s[3];
    ds[2] = -spring / p->ms;
    ds[3] = (spring + tyre - p->S) / p->mu; /* deviations from static equilibrium: weight S - tyre unbalanced */
    return GSL_SUCCESS;
}

/* The switching function: in contact the load (leave when < 0); in flight min(load, k_t compression)
 * (land when > 0). */
static double ref_switch(const ref_car *p, double t, const double s[])
{
    double load, comp;
    ref_tyre(p, t, s, &load, &comp);
    return p->contact ? load : fmin(load, comp);
}

typedef struct ref_event {
    double t;
    int lift_off;
} ref_event;

/* Integrate s from t0 to t1 (no switch inside assumed). */
static void ref_advance(gsl_odeiv2_driver *d, double t0, double t1, double s[])
{
    if (t1 <= t0) {
        return;
    }
    gsl_odeiv2_driver_reset(d);
    double t = t0;
    assert_int_equal(gsl_odeiv2_driver_apply(d, &t, t1, s), GSL_SUCCESS);
}

/* Reference run at sample rate `rate` for `duration`: the total load at each sample and the events. The
 * road's ramp end T is a sample instant, so each sample interval has a smooth road. */
static size_t ref_run(ref_car *p, double duration, double rate, double load[], size_t n, ref_event ev[], size_t cap)
{
    gsl_odeiv2_system sys = {ref_rhs, NULL, 4, p};
    gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-6, 1e-13, 1e-13);
    assert_non_null(d);
    double s[4] = {0.0, 0.0, 0.0, 0.0};
    const double probe = 1e-5; /* switch search grid inside a sample interval [s] */
    size_t n_ev = 0;
    p->contact = 1;
    for (size_t i = 0; i < n; i++) {
        double ti = (double)i / rate;
        double l, c;
        ref_tyre(p, ti, s, &l, &c);
        load[i] = p->contact ? l : 0.0;
        if (i + 1 == n || ti >= duration) {
            break;
        }
        double t = ti, t1 = (double)(i + 1) / rate;
        while (t < t1) {
            double tn = fmin(t + probe, t1);
            double sn[4];
            memcpy(sn, s, sizeof sn);
            ref_advance(d, t, tn, sn);
            double g = ref_switch(p, tn, sn);
            int crossed = p->contact ? g < 0.0 : g > 0.0;
            if (!crossed) {
                memcpy(s, sn, sizeof sn);
                t = tn;
                continue;
            }
            /* Bisection on [t, tn]: integrate from (t, s) to the midpoint each time. */
            double lo = t, hi = tn;
            for (int it = 0; it < 80 && hi - lo > 1e-15; it++) {
                double mid = 0.5 * (lo + hi), sm[4];
                memcpy(sm, s, sizeof sm);
                ref_advance(d, t, mid, sm);
                double gm = ref_switch(p, mid, sm);
                if (p->contact ? gm < 0.0 : gm > 0.0) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            ref_advance(d, t, hi, s);
            t = hi;
            assert_true(n_ev < cap);
            ev[n_ev++] = (ref_event){hi, p->contact};
            p->contact = !p->contact;
        }
    }
    gsl_odeiv2_driver_free(d);
    return n_ev;
}

/* A drop of 0.08 m (3.4 x the static tyre deflection of 23.6 mm) ramped over 10 ms: the wheel cannot follow
 * and flies; flight phases and the peak landing load equal the reference. */
static void test_drop_flight_matches_reference(void **state)
{
    (void)state;
    ds_model m;
    quarter2(&m, 352.27);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, c_ref, NULL), DS_OK);
    ds_road r;
    assert_int_equal(ds_road_step(&r, -0.08, 0.01, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 1.0;
    opt.rate = 1000.0;
    opt.lift_off = 1;
    ds_channels *ch = run(&m, &d, &r, &opt);

    ds_static_state ss;
    ds_model_static_state(&m, &ss);
    ref_car p = {439.38, 42.27, 22589.2, 200000.0, 352.27, c_ref, (439.38 + 42.27) * DS_GRAVITY, -0.08, 0.01, 1};
    ds_check_rel(ss.tyre_load[0], p.S, 1e-15, "static tyre load");
    assert_true(-p.A > ss.tyre_deflection[0]);
    double *load = calloc(ch->n, sizeof *load);
    ref_event ev[32];
    size_t n_ev = ref_run(&p, opt.duration, opt.rate, load, ch->n, ev, 32);
    assert_true(n_ev >= 2);
    assert_int_equal(ch->n_events, n_ev);
    for (size_t e = 0; e < n_ev; e++) {
        assert_int_equal(ch->events[e].kind, ev[e].lift_off ? DS_EVENT_LIFT_OFF : DS_EVENT_TOUCH_DOWN);
        ds_check_abs(ch->events[e].t, ev[e].t, EVENT_TIME_ATOL, "event %zu time", e);
    }
    const double *f = ds_channels_get(ch, "tyre_force");
    double peak = 0.0, peak_ref = 0.0;
    for (size_t i = 0; i < ch->n; i++) {
        ds_check_abs(ss.tyre_load[0] + f[i], load[i], LOAD_RTOL * p.S, "total load at sample %zu", i);
        if ((double)i / opt.rate > ev[1].t) {
            peak = fmax(peak, ss.tyre_load[0] + f[i]);
            peak_ref = fmax(peak_ref, load[i]);
        }
    }
    ds_check_rel(peak, peak_ref, LOAD_RTOL, "peak landing load");
    assert_true(peak > p.S); /* the landing overshoots the static load */
    free(load);
    ds_channels_free(ch);
}

/* ---- every model with tyres on a rough road: loads, meeting points ---- */

static void check_contact_events(const ds_model *m, const ds_channels *ch, const ds_static_state *ss, int ct_zero)
{
    for (size_t e = 0; e < ch->n_events; e++) {
        const ds_limit_event *ev = &ch->events[e];
        if (ev->kind != DS_EVENT_LIFT_OFF && ev->kind != DS_EVENT_TOUCH_DOWN) {
            continue;
        }
        size_t w = ev->index;
        double comp = ss->tyre_deflection[w] + ev->y - ev->x;
        double load = ss->tyre_load[w] + m->k_tyre[w] * (ev->y - ev->x) + m->c_tyre[w] * (ev->ydot - ev->xdot);
        if (ct_zero) {
            /* Without tyre damping contact is compression: the wheel leaves and meets the road where they touch. */
            ds_check_abs(comp, 0.0, CONTACT_ATOL, "%s wheel %zu at %.9g s: compression", ds_model_kind_name(m->kind),
                         w, ev->t);
        } else if (ev->kind == DS_EVENT_TOUCH_DOWN && !(fabs(comp) <= CONTACT_ATOL)) {
            /* With tyre damping a wheel can stop pushing while still compressed (k_t d + c_t d' = 0 with d > 0);
             * it pushes again, without having left the road, where that load comes back through zero. */
            assert_true(comp > 0.0);
            ds_check_abs(load, 0.0, LOAD_ROUNDING * ss->tyre_load[w] * 1e3, "%s wheel %zu: touch-down load",
                         ds_model_kind_name(m->kind), w);
        }
        if (ev->kind == DS_EVENT_LIFT_OFF) {
            ds_check_abs(load, 0.0, LOAD_ROUNDING * ss->tyre_load[w] * 1e3, "%s wheel %zu lift-off load",
                         ds_model_kind_name(m->kind), w);
        }
    }
}

static void rough_road_run(ds_model_kind kind, double c_t)
{
    ds_vehicle v;
    ds_vehicle_default(&v, kind);
    v.c_t = c_t;
    ds_model m;
    assert_int_equal(ds_model_build(&m, &v, NULL), DS_OK);
    ds_damper d;
    ds_damper_side reb = {3000.0, 1200.0, 0.1};
    ds_damper_side com = {1500.0, 600.0, 0.08};
    assert_int_equal(ds_damper_knee(&d, &reb, &com, NULL), DS_OK);
    double gd0;
    assert_int_equal(ds_iso8608_class_gd0("F", &gd0, NULL), DS_OK);
    ds_road_lines *l = NULL;
    assert_int_equal(ds_road_lines_alloc(gd0, 2.0, 0.011, 2.83, 25.0, 1.0, 16, 7, DS_TRACKS_INDEPENDENT, 1.5, &l, NULL),
                     DS_OK);
    ds_road r;
    assert_int_equal(ds_road_random(&r, l, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 6.0;
    opt.rate = 1000.0;
    opt.lift_off = 1;
    ds_channels *ch = run(&m, &d, &r, &opt);
    ds_static_state ss;
    ds_model_static_state(&m, &ss);
    size_t lift_offs = 0;
    for (size_t e = 0; e < ch->n_events; e++) {
        lift_offs += ch->events[e].kind == DS_EVENT_LIFT_OFF;
    }
    assert_true(lift_offs >= 2); /* the road is rough enough to throw the wheels */
    for (size_t w = 0; w < m.n_wheels; w++) {
        char name[48];
        snprintf(name, sizeof name, "%s%styre_force", m.wheel[w], m.wheel[w][0] ? "_" : "");
        const double *f = ds_channels_get(ch, name);
        assert_non_null(f);
        for (size_t i = 0; i < ch->n; i++) {
            if (!(ss.tyre_load[w] + f[i] >= -LOAD_ROUNDING * ss.tyre_load[w])) {
                fail_msg("%s %s: total load %.17g N at sample %zu", ds_model_kind_name(kind), name,
                         ss.tyre_load[w] + f[i], i);
            }
        }
    }
    check_contact_events(&m, ch, &ss, c_t == 0.0);
    ds_channels_free(ch);
    ds_road_lines_free(l);
}

static void test_load_never_negative_every_model(void **state)
{
    (void)state;
    const ds_model_kind kinds[] = {DS_MODEL_QUARTER2, DS_MODEL_HALF_ROLL, DS_MODEL_HALF_PITCH, DS_MODEL_FULL};
    for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
        rough_road_run(kinds[k], 352.27);
        rough_road_run(kinds[k], 0.0);
    }
}

/* ---- energy with flight and stops (c_t = 0: the tyre force is continuous at touch-down) ---- */

static double simpson(const double y[], size_t n, double h)
{
    double s = y[0] + y[n - 1];
    for (size_t i = 1; i + 1 < n; i++) {
        s += (i % 2 ? 4.0 : 2.0) * y[i];
    }
    return s * h / 3.0;
}

static void test_energy_balances_with_flight_and_stops(void **state)
{
    (void)state;
    ds_model m;
    quarter2(&m, 0.0);
    ds_damper d;
    ds_damper_side reb = {3000.0, 1200.0, 0.1};
    ds_damper_side com = {1500.0, 600.0, 0.08};
    assert_int_equal(ds_damper_knee(&d, &reb, &com, NULL), DS_OK);
    ds_road r;
    assert_int_equal(ds_road_bump(&r, -0.12, 1.2, 20.0, 0.05, NULL), DS_OK); /* a smooth dip 0.12 m deep */
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 0.8;
    opt.rate = 100000.0;
    opt.lift_off = 1;
    opt.bump_gap = 0.03;
    opt.bump_k = 150000.0;
    opt.rebound_gap = 0.025;
    opt.rebound_k = 250000.0;
    ds_channels *ch = run(&m, &d, &r, &opt);
    size_t kinds[4] = {0};
    for (size_t e = 0; e < ch->n_events; e++) {
        kinds[ch->events[e].kind]++;
    }
    assert_true(kinds[DS_EVENT_LIFT_OFF] >= 1 && kinds[DS_EVENT_STOP_ENGAGE] >= 2);

    ds_static_state ss;
    ds_model_static_state(&m, &ss);
    const ds_vehicle *v = &m.vehicle;
    const double g = DS_GRAVITY;
    const double *xs = ds_channels_get(ch, "body_displacement"), *vs = ds_channels_get(ch, "body_velocity");
    const double *xu = ds_channels_get(ch, "wheel_displacement"), *vu = ds_channels_get(ch, "wheel_velocity");
    const double *y = ds_channels_get(ch, "road"), *yd = ds_channels_get(ch, "road_velocity");
    const double *fd = ds_channels_get(ch, "damper_force"), *vd = ds_channels_get(ch, "damper_velocity");
    const double *ft = ds_channels_get(ch, "tyre_force"), *tr = ds_channels_get(ch, "travel");
    size_t n = ch->n % 2 ? ch->n : ch->n - 1;
    assert_true(n >= 3);
    double *p_road = calloc(n, sizeof *p_road), *p_damp = calloc(n, sizeof *p_damp);
    assert_true(p_road != NULL && p_damp != NULL);
    double E[2];
    for (size_t i = 0; i < n; i++) {
        p_road[i] = (ss.tyre_load[0] + ft[i]) * yd[i]; /* the road pushes the tyre with the total load */
        p_damp[i] = fd[i] * vd[i];
        if (i == 0 || i == n - 1) {
            /* Total energy with gravity: kinetic, spring and tyre (compression from their static preloads,
             * the tyre only while compressed), stops past their gaps, and the weight's potential. */
            double comp_s = ss.spring_deflection[0] - tr[i];
            double comp_t = fmax(0.0, ss.tyre_deflection[0] + y[i] - xu[i]);
            double bump = fmax(0.0, -opt.bump_gap - tr[i]), rebound = fmax(0.0, tr[i] - opt.rebound_gap);
            E[i == 0 ? 0 : 1] = 0.5 * v->m_s * vs[i] * vs[i] + 0.5 * v->m_u * vu[i] * vu[i] +
                                0.5 * v->k_s * comp_s * comp_s + 0.5 * v->k_t * comp_t * comp_t +
                                0.5 * opt.bump_k * bump * bump + 0.5 * opt.rebound_k * rebound * rebound +
                                g * (v->m_s * xs[i] + v->m_u * xu[i]);
        }
    }
    double h = 1.0 / opt.rate;
    double w_road = simpson(p_road, n, h), w_damp = simpson(p_damp, n, h);
    double turnover = fabs(w_road) + fabs(w_damp);
    assert_true(turnover > 10.0);
    ds_check_abs(E[1] - E[0], w_road - w_damp, ENERGY_RTOL * turnover, "energy change = road work - damper loss");
    free(p_road);
    free(p_damp);
    ds_channels_free(ch);
}

/* ---- stops: travel never past gap + F / K ---- */

static void test_stop_travel_within_gap_plus_force(void **state)
{
    (void)state;
    ds_model m;
    quarter2(&m, 352.27);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 1500.0, NULL), DS_OK);
    ds_road r;
    assert_int_equal(ds_road_step(&r, 0.1, 0.02, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 1.5;
    opt.rate = 2000.0;
    opt.bump_gap = 0.03;
    opt.bump_k = 120000.0;
    opt.rebound_gap = 0.02;
    opt.rebound_k = 90000.0;
    ds_channels *ch = run(&m, &d, &r, &opt);
    const ds_vehicle *v = &m.vehicle;
    const double *as = ds_channels_get(ch, "body_acceleration"), *tr = ds_channels_get(ch, "travel");
    const double *fd = ds_channels_get(ch, "damper_force");
    size_t engaged[2] = {0, 0};
    for (size_t i = 0; i < ch->n; i++) {
        /* m_s a_s = -k_s travel - F_damper - F_stop: the stop force from the body's balance alone. */
        double f_stop = -v->m_s * as[i] - v->k_s * tr[i] - fd[i];
        double scale = v->m_s * fabs(as[i]) + v->k_s * fabs(tr[i]) + fabs(fd[i]);
        if (tr[i] < -opt.bump_gap) {
            engaged[0]++;
            ds_check_abs(-tr[i], opt.bump_gap - f_stop / opt.bump_k, STOP_TRAVEL_ATOL + 1e-14 * scale / opt.bump_k,
                         "bump travel at sample %zu", i);
        } else if (tr[i] > opt.rebound_gap) {
            engaged[1]++;
            ds_check_abs(tr[i], opt.rebound_gap + f_stop / opt.rebound_k,
                         STOP_TRAVEL_ATOL + 1e-14 * scale / opt.rebound_k, "rebound travel at sample %zu", i);
        } else {
            ds_check_abs(f_stop, 0.0, 1e-9 * scale, "no stop force inside the gaps at sample %zu", i);
        }
    }
    assert_true(engaged[0] > 0 && engaged[1] > 0);
    for (size_t e = 0; e < ch->n_events; e++) {
        const ds_limit_event *ev = &ch->events[e];
        double gap = ev->rebound ? opt.rebound_gap : -opt.bump_gap;
        ds_check_abs(ev->x, gap, CONTACT_ATOL, "stop event %zu travel at the gap", e);
    }
    ds_limit_summary ls;
    ds_ride_limit_summary(ch->events, ch->n_events, 0.0, opt.duration, &ls);
    assert_true(ls.stop_contacts[0][0] >= 1 && ls.stop_contacts[0][1] >= 1);
    ds_channels_free(ch);
}

/* Limits that are never reached change nothing: the same run to the last bit of the recorded values'
 * rounding (the regions differ only by their keys). */
static void test_unreached_limits_change_nothing(void **state)
{
    (void)state;
    ds_model m;
    quarter2(&m, 352.27);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, c_ref, NULL), DS_OK);
    ds_road r;
    assert_int_equal(ds_road_step(&r, 0.01, 0.0, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 1.0;
    ds_channels *a = run(&m, &d, &r, &opt);
    opt.lift_off = 1;
    opt.bump_gap = opt.rebound_gap = 0.5;
    opt.bump_k = opt.rebound_k = 1e5;
    ds_channels *b = run(&m, &d, &r, &opt);
    assert_int_equal(b->n_events, 0);
    for (size_t i = 0; i < a->n * a->n_ch; i++) {
        ds_check_abs(b->data[i], a->data[i], 1e-12 * (1.0 + fabs(a->data[i])), "value %zu", i);
    }
    ds_channels_free(a);
    ds_channels_free(b);
}

/* Static loads: every model's tyres carry its weight; the full car's elastic split solves K q0 = -g M e. */
static void test_static_loads_carry_the_weight(void **state)
{
    (void)state;
    for (int k = DS_MODEL_QUARTER2; k < DS_MODEL_COUNT; k++) {
        ds_vehicle v;
        ds_vehicle_default(&v, (ds_model_kind)k);
        if (k == DS_MODEL_FULL) {
            v.y_cg = 0.05; /* off-centre CoG: four different loads */
            v.a = 1.1;
        }
        ds_model m;
        assert_int_equal(ds_model_build(&m, &v, NULL), DS_OK);
        ds_static_state ss;
        ds_model_static_state(&m, &ss);
        double total = 0.0, weight = 0.0;
        for (size_t w = 0; w < m.n_wheels; w++) {
            total += ss.tyre_load[w];
            assert_true(ss.tyre_load[w] > 0.0);
        }
        for (size_t i = 0; i < m.dof; i++) {
            weight += m.angular[i] ? 0.0 : m.M[i][i] * DS_GRAVITY;
        }
        ds_check_rel(total, weight, 1e-12, "%s: tyre loads sum to the weight", ds_model_kind_name(m.kind));
    }
}

static void test_bad_limits_named(void **state)
{
    (void)state;
    ds_model m;
    quarter2(&m, 352.27);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, c_ref, NULL), DS_OK);
    ds_road r;
    assert_int_equal(ds_road_step(&r, 0.01, 0.0, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    ds_error err;
    opt.bump_k = -5.0;
    assert_null(ds_sim_alloc(&m, &d, 1, &r, &opt, &err));
    assert_string_equal(err.param, "bump_k");
    opt.bump_k = 1e5;
    opt.bump_gap = 0.0;
    assert_null(ds_sim_alloc(&m, &d, 1, &r, &opt, &err));
    assert_string_equal(err.param, "bump_gap");
    opt.bump_gap = 0.05;
    opt.rebound_k = 1e5;
    opt.rebound_gap = -0.01;
    assert_null(ds_sim_alloc(&m, &d, 1, &r, &opt, &err));
    assert_string_equal(err.param, "rebound_gap");
    ds_sim_options_default(&opt);
    opt.lift_off = 1;
    ds_vehicle v1;
    ds_vehicle_default(&v1, DS_MODEL_QUARTER1);
    ds_model m1;
    assert_int_equal(ds_model_build(&m1, &v1, NULL), DS_OK);
    assert_null(ds_sim_alloc(&m1, &d, 1, &r, &opt, &err));
    assert_string_equal(err.param, "lift_off");
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_drop_flight_matches_reference),
        cmocka_unit_test(test_load_never_negative_every_model),
        cmocka_unit_test(test_energy_balances_with_flight_and_stops),
        cmocka_unit_test(test_stop_travel_within_gap_plus_force),
        cmocka_unit_test(test_unreached_limits_change_nothing),
        cmocka_unit_test(test_static_loads_carry_the_weight),
        cmocka_unit_test(test_bad_limits_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
