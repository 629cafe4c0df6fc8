/* bench_fullcar.c: the full car beside the quarter car. One 200 s log sweep (0.1-20 Hz, constant velocity
 * 0.3 m/s) recorded at 1 kHz with the asymmetric knee curve (rebound 3000/1200/0.1, compression
 * 1500/600/0.1) at every mount: the 2-DoF quarter car (state 4) and the 7-DoF full car (state 14, four
 * knee curves, the rear on the front's road a wheelbase later), medians of repeated runs and their ratio
 * (aim: under 10x). The sweep the user runs is `dampspec simulate --model full --sweep ...`.
 * SPDX-License-Identifier: MIT */
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>

#include <dampspec/dampspec.h>

#include "bench_timer.h"

#define REPEATS 7

/* Median wall time of REPEATS runs of the model; the last run's stats and samples. */
static int time_runs(const ds_model *m, const ds_damper d[], const ds_road *r, const ds_sim_options *opt,
                     double *median, ds_sim_stats *stats, size_t *samples)
{
    double times[REPEATS];
    ds_error err;
    for (size_t k = 0; k < REPEATS; k++) {
        double t0 = bench_now();
        ds_sim *s = ds_sim_alloc(m, d, m->n_mounts, r, opt, &err);
        ds_channels *c = NULL;
        if (s == NULL || ds_sim_run(s, &c, &err) != DS_OK) {
            fprintf(stderr, "bench_fullcar: %s\n", err.msg);
            return 1;
        }
        times[k] = bench_now() - t0;
        ds_sim_get_stats(s, stats);
        *samples = c->n;
        ds_sim_free(s);
        ds_channels_free(c);
    }
    *median = bench_median(times, REPEATS);
    return 0;
}

int main(void)
{
    gsl_set_error_handler_off();
    ds_error err;
    ds_vehicle vq, vf;
    ds_vehicle_default(&vq, DS_MODEL_QUARTER2);
    ds_vehicle_default(&vf, DS_MODEL_FULL);
    ds_model mq, mf;
    ds_damper d[DS_MAX_MOUNTS];
    ds_road r;
    ds_damper_side reb = {3000.0, 1200.0, 0.1}, com = {1500.0, 600.0, 0.1};
    if (ds_model_build(&mq, &vq, &err) || ds_model_build(&mf, &vf, &err) || ds_damper_knee(&d[0], &reb, &com, &err) ||
        ds_road_sweep(&r, 0.1, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, &err)) {
        fprintf(stderr, "bench_fullcar: %s\n", err.msg);
        return 1;
    }
    for (size_t j = 1; j < DS_MAX_MOUNTS; j++) {
        d[j] = d[0];
    }
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 200.0;
    opt.rate = 1000.0;
    double tq, tf;
    ds_sim_stats sq, sf;
    size_t nq, nf;
    if (time_runs(&mq, d, &r, &opt, &tq, &sq, &nq) || time_runs(&mf, d, &r, &opt, &tf, &sf, &nf)) {
        return 1;
    }
    printf("fullcar: 200 s log sweep 0.1-20 Hz, 0.3 m/s, knee curve at every mount, 1 kHz, median of %d runs\n",
           REPEATS);
    printf("  quarter2 (state 4,  1 mount):  %8.2f ms, %6.1f ns per sample, %zu crossings, %zu regions\n", 1e3 * tq,
           1e9 * tq / (double)nq, sq.crossings, sq.regions);
    printf("  full     (state 14, 4 mounts): %8.2f ms, %6.1f ns per sample, %zu crossings, %zu regions\n", 1e3 * tf,
           1e9 * tf / (double)nf, sf.crossings, sf.regions);
    printf("  full / quarter2: %.2fx (aim: under 10x)\n", tf / tq);
    return 0;
}
