/* bench_doe.c: wall time of the thesis's 2^3 sweep DoE (issue 4): factors HS 500:2000, LS 1500:4000 N s/m,
 * knee 0.05:0.15 m/s on the quarter2 reference car, a 200 s log sweep 0.1-20 Hz at constant velocity
 * 0.3 m/s plus 10 s ring-out at 1 kHz, every default band response (16: body and wheel displacement and
 * acceleration, time_rms in 0:1 1:3 3:8 8:15 Hz). Median over repetitions at 1 thread and at every core.
 * SPDX-License-Identifier: MIT */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <dampspec/doe.h>

#include "bench_timer.h"

#include <gsl/gsl_errno.h>

#define REPS 7

int main(void)
{
    gsl_set_error_handler_off();
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model model;
    ds_damper base;
    ds_damper_side side = {2113.62, 1000.0, 0.1};
    ds_road road;
    ds_sim_options opt;
    ds_error err;
    ds_error_clear(&err);
    if (ds_model_build(&model, &v, &err) || ds_damper_knee(&base, &side, &side, &err) ||
        ds_road_sweep(&road, 0.1, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, &err)) {
        fprintf(stderr, "bench_doe: %s\n", err.msg);
        return 1;
    }
    ds_sim_options_default(&opt);
    opt.duration = 210.0;
    ds_metric m[64];
    size_t n_m = ds_metrics_default(&model, &road, m, 64);
    ds_doe_factor f[3];
    if (ds_doe_factor_parse("hs=500:2000", DS_MODEL_QUARTER2, &f[0], &err) ||
        ds_doe_factor_parse("ls=1500:4000", DS_MODEL_QUARTER2, &f[1], &err) ||
        ds_doe_factor_parse("knee=0.05:0.15", DS_MODEL_QUARTER2, &f[2], &err)) {
        fprintf(stderr, "bench_doe: %s\n", err.msg);
        return 1;
    }
    /* One run split into its parts: simulation, then the responses from the channels. */
    double t_sim[REPS], t_resp[REPS];
    double values[64];
    for (int r = 0; r < REPS; r++) {
        ds_channels *ch = NULL;
        double t0 = (1e3 * bench_now());
        if (ds_simulate(&model, &base, 1, &road, &opt, &ch, &err) != DS_OK) {
            fprintf(stderr, "bench_doe: %s\n", err.msg);
            return 1;
        }
        double t1 = (1e3 * bench_now());
        if (ds_metrics_from_channels(&model, &base, 1, &road, ch, m, n_m, values, &err) != DS_OK) {
            fprintf(stderr, "bench_doe: %s\n", err.msg);
            return 1;
        }
        double t2 = (1e3 * bench_now());
        t_sim[r] = t1 - t0;
        t_resp[r] = t2 - t1;
        ds_channels_free(ch);
    }
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    unsigned threads[2] = {1, cores > 0 ? (unsigned)cores : 1u};
    double t_doe[2][REPS];
    for (int k = 0; k < 2; k++) {
        for (int r = 0; r < REPS; r++) {
            ds_doe_options o;
            ds_doe_options_default(&o);
            o.threads = threads[k];
            ds_doe_result *res = NULL;
            double t0 = (1e3 * bench_now());
            if (ds_doe_simulate(f, 3, &v, &base, &road, &opt, m, n_m, &o, &res, &err) != DS_OK) {
                fprintf(stderr, "bench_doe: %s\n", err.msg);
                return 1;
            }
            t_doe[k][r] = (1e3 * bench_now()) - t0;
            ds_doe_result_free(res);
        }
    }
    double ms_sim = bench_median(t_sim, REPS), ms_resp = bench_median(t_resp, REPS);
    double ms1 = bench_median(t_doe[0], REPS), msn = bench_median(t_doe[1], REPS);
    printf("bench_doe: 2^3 sweep DoE, quarter2, 200 s log sweep 0.1-20 Hz + 10 s, 1 kHz, %zu responses, "
           "median of %d\n",
           n_m, REPS);
    printf("  one run: simulation %.2f ms, responses %.2f ms\n", ms_sim, ms_resp);
    printf("  whole DoE (8 runs): 1 thread %.1f ms, %u threads %.1f ms, speed-up %.2f\n", ms1, threads[1], msn,
           ms1 / msn);
    return 0;
}
