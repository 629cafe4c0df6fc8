/* bench_sim.c: time of one 200 s log sweep (0.1-20 Hz, constant velocity 0.3 m/s) of the 2-DoF reference
 * car with the non-linear asymmetric knee curve, recorded at 1 kHz: median of repeated runs and ns per
 * recorded sample; and, for scale, GSL's generic adaptive rk8pd integrator on the same equations at a
 * tight tolerance (stepping over the kinks), with its time and its largest difference from ours.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <dampspec/dampspec.h>

#include "bench_timer.h"

#define REPEATS 15

typedef struct generic_sys {
    const ds_vehicle *v;
    const ds_damper *d;
    const ds_road *r;
} generic_sys;

/* The 2-DoF quarter car written out directly (thesis eqs. 2.2-2.3 with c_t and F(v)). */
static int rhs(double t, const double x[], double dx[], void *params)
{
    const generic_sys *g = params;
    ds_road_jet j;
    ds_road_eval(g->r, t, &j);
    double v = x[2] - x[3];
    double f = ds_damper_force(g->d, v);
    double spring = g->v->k_s * (x[0] - x[1]);
    double tyre = g->v->k_t * (j.y - x[1]) + g->v->c_t * (j.ydot - x[3]);
    dx[0] = x[2];
    dx[1] = x[3];
    dx[2] = (-spring - f) / g->v->m_s;
    dx[3] = (spring + f + tyre) / g->v->m_u;
    return GSL_SUCCESS;
}

int main(int argc, char **argv)
{
    int generic = !(argc > 1 && argv[1][0] == '-' && argv[1][1] == 'q'); /* -q: ours only */
    gsl_set_error_handler_off();
    ds_error err;
    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER2);
    ds_model m;
    ds_damper d;
    ds_road r;
    ds_damper_side reb = {3000.0, 1200.0, 0.1}, com = {1500.0, 600.0, 0.1};
    if (ds_model_build(&m, &veh, &err) || ds_damper_knee(&d, &reb, &com, &err) ||
        ds_road_sweep(&r, 0.1, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, &err)) {
        fprintf(stderr, "bench_sim: %s\n", err.msg);
        return 1;
    }
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 200.0;
    opt.rate = 1000.0;

    double times[REPEATS];
    ds_channels *ch = NULL;
    ds_sim_stats stats = {0};
    for (size_t k = 0; k < REPEATS; k++) {
        double t0 = bench_now();
        ds_sim *s = ds_sim_alloc(&m, &d, 1, &r, &opt, &err);
        ds_channels *c = NULL;
        if (s == NULL || ds_sim_run(s, &c, &err) != DS_OK) {
            fprintf(stderr, "bench_sim: %s\n", err.msg);
            return 1;
        }
        times[k] = bench_now() - t0;
        ds_sim_get_stats(s, &stats);
        ds_sim_free(s);
        if (ch) {
            ds_channels_free(ch);
        }
        ch = c;
    }
    double t_ours = bench_median(times, REPEATS);
    printf("sim: 200 s log sweep 0.1-20 Hz, quarter2, asymmetric knee curve, 1 kHz (%zu samples, %zu crossings)\n",
           ch->n, stats.crossings);
    printf("  dampspec exact piecewise-linear: median %.2f ms over %d runs, %.1f ns per recorded sample\n",
           1e3 * t_ours, REPEATS, 1e9 * t_ours / (double)ch->n);

    /* Generic adaptive integrator for comparison, at the tolerance that brings it near our accuracy. */
    generic_sys g = {&veh, &d, &r};
    gsl_odeiv2_system sys = {rhs, NULL, 4, &g};
    const double tols[] = {1e-8, 1e-10};
    for (size_t it = 0; generic && it < 2; it++) {
        double gt[3];
        double maxdiff = 0.0, scale = 0.0;
        for (size_t k = 0; k < 3; k++) {
            gsl_odeiv2_driver *drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-4, tols[it], 0.0);
            double x[4] = {0, 0, 0, 0};
            double t = 0.0;
            const double *xs = ds_channels_get(ch, "body_displacement");
            double t0 = bench_now();
            for (size_t i = 1; i < ch->n; i++) {
                double ti = (double)i / opt.rate;
                if (gsl_odeiv2_driver_apply(drv, &t, ti, x) != GSL_SUCCESS) {
                    fprintf(stderr, "bench_sim: rk8pd failed at t = %g\n", t);
                    return 1;
                }
                if (k == 0) {
                    maxdiff = fmax(maxdiff, fabs(x[0] - xs[i]));
                    scale = fmax(scale, fabs(xs[i]));
                }
            }
            gt[k] = bench_now() - t0;
            gsl_odeiv2_driver_free(drv);
        }
        double t_gen = bench_median(gt, 3);
        printf("  GSL rk8pd adaptive, epsabs %.0e: median %.1f ms (%.0fx slower), max body difference %.2e of peak\n",
               tols[it], 1e3 * t_gen, t_gen / t_ours, maxdiff / scale);
    }
    ds_channels_free(ch);

    /* Convergence of the road representation inside a step: a 10-20 Hz log sweep of the linear car,
     * body acceleration against a reference with 64 substeps per 1 ms, at each recording rate and
     * Hermite order (sampled at the common 250 Hz instants). */
    ds_damper lin;
    ds_road fast;
    if (ds_damper_linear(&lin, 2113.62, &err) ||
        ds_road_sweep(&fast, 10.0, 20.0, 2.0, DS_SWEEP_LOG, DS_AMPLITUDE_DISPLACEMENT, 0.01, &err)) {
        fprintf(stderr, "bench_sim: %s\n", err.msg);
        return 1;
    }
    ds_sim_options ro;
    ds_sim_options_default(&ro);
    ro.duration = 2.0;
    ro.rate = 1000.0;
    ro.substeps = 64;
    ds_channels *ref = NULL;
    if (ds_simulate(&m, &lin, 1, &fast, &ro, &ref, &err) != DS_OK) {
        fprintf(stderr, "bench_sim: %s\n", err.msg);
        return 1;
    }
    const double *aref = ds_channels_get(ref, "body_acceleration");
    double scale = 0.0;
    for (size_t i = 0; i < ref->n; i++) {
        scale = fmax(scale, fabs(aref[i]));
    }
    printf("road representation, 10-20 Hz sweep, max body-acceleration error / peak:\n");
    printf("  %10s %12s %12s %12s\n", "rate [Hz]", "order 1", "order 3", "order 5");
    const double rates[] = {250.0, 500.0, 1000.0, 2000.0};
    const unsigned orders[] = {1, 3, 5};
    for (size_t ir = 0; ir < 4; ir++) {
        printf("  %10.0f", rates[ir]);
        for (size_t io = 0; io < 3; io++) {
            ds_sim_options o = ro;
            o.rate = rates[ir];
            o.substeps = 1;
            o.input_order = orders[io];
            ds_channels *c = NULL;
            if (ds_simulate(&m, &lin, 1, &fast, &o, &c, &err) != DS_OK) {
                fprintf(stderr, "bench_sim: %s\n", err.msg);
                return 1;
            }
            const double *a = ds_channels_get(c, "body_acceleration");
            size_t step = (size_t)llround(rates[ir] / 250.0), rstep = (size_t)llround(1000.0 / 250.0);
            double e = 0.0;
            for (size_t i = 0; i * step < c->n && i * rstep < ref->n; i++) {
                e = fmax(e, fabs(a[i * step] - aref[i * rstep]));
            }
            printf(" %12.2e", e / scale);
            ds_channels_free(c);
        }
        printf("\n");
    }
    ds_channels_free(ref);
    return 0;
}
