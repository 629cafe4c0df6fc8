/* bench_stream.c: the cost of `dampspec simulate --json` (summary only) on a 200 s, 1 kHz log sweep
 * (0.1-20 Hz, 0.3 m/s) of the reference car with the knee curve 3000,1200,0.1 / 1500,600,0.1, against the
 * work floor of the same number of samples: one 4x4 affine update per sample (x = Phi x + g y + h ydot),
 * alone and with the road evaluated and a region test (DESIGN's floor). Reported, as medians of repeated
 * runs: the floor, the stored path (ds_simulate, then the summary from the channels: the command before the
 * streaming path), the streamed path (ds_sim_run_observed into ds_stream, nothing stored), and the command
 * itself as a user runs it (argument 1: the dampspec executable; default build/dampspec), with the ratios.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include <dampspec/dampspec.h>
#include <dampspec/json.h>
#include <dampspec/json_doc.h>
#include <dampspec/json_stream.h>
#include <dampspec/stream.h>

#include "bench_timer.h"

#define REPEATS 9

static volatile double sink;

/* The floor: one 4x4 affine update per sample; with_road adds the road jet and a region test. */
static double floor_run(const ds_road *road, size_t n, double rate, int with_road)
{
    /* A stable transition (any 4x4 will do for the cost; this one keeps the state bounded). */
    double Phi[4][4] = {{0.999, 1e-3, 0.0, 0.0}, {-0.02, 0.998, 1e-3, 0.0}, {0.0, -0.01, 0.997, 1e-3},
                        {0.0, 0.0, -0.03, 0.996}};
    double g[4] = {1e-4, 2e-4, 3e-4, 4e-4}, h[4] = {1e-5, 2e-5, 3e-5, 4e-5};
    double x[4] = {0.0, 0.0, 0.0, 0.0};
    size_t inside = 0;
    const double t0 = bench_now();
    for (size_t i = 0; i < n; i++) {
        double y = 1e-3, yd = 1e-3;
        if (with_road) {
            ds_road_jet j;
            ds_road_eval(road, (double)i / rate, &j);
            y = j.y;
            yd = j.ydot;
        }
        double xn[4];
        for (size_t r = 0; r < 4; r++) {
            xn[r] = Phi[r][0] * x[0] + Phi[r][1] * x[1] + Phi[r][2] * x[2] + Phi[r][3] * x[3] + g[r] * y + h[r] * yd;
        }
        memcpy(x, xn, sizeof x);
        if (with_road) {
            const double v = x[2] - x[3];
            inside += v < 0.1 && v > -0.1;
        }
    }
    const double dt = bench_now() - t0;
    sink = x[0] + (double)inside;
    return dt;
}

static double stored_run(const ds_model *m, const ds_damper *d, const ds_road *road, const ds_sim_options *opt)
{
    const double t0 = bench_now();
    ds_channels *ch = NULL;
    ds_error err;
    if (ds_simulate(m, d, 1, road, opt, &ch, &err) != DS_OK) {
        fprintf(stderr, "bench_stream: %s\n", err.msg);
        exit(1);
    }
    json_t *doc = ds_json_simulate_doc(m, d, road, opt, ch, NULL);
    char *text = ds_json_dumps(doc, 2);
    const double dt = bench_now() - t0;
    sink = (double)strlen(text);
    free(text);
    json_decref(doc);
    ds_channels_free(ch);
    return dt;
}

static double streamed_run(const ds_model *m, const ds_damper *d, const ds_road *road, const ds_sim_options *opt)
{
    const double t0 = bench_now();
    ds_error err;
    ds_sim *sim = ds_sim_alloc(m, d, 1, road, opt, &err);
    ds_stream *st = sim ? ds_stream_alloc(sim, m, d, 1, road, opt, NULL, &err) : NULL;
    if (st == NULL || ds_stream_run(st, sim, &err) != DS_OK) {
        fprintf(stderr, "bench_stream: %s\n", err.msg);
        exit(1);
    }
    json_t *doc = ds_json_simulate_stream_doc(m, d, road, opt, st);
    char *text = ds_json_dumps(doc, 2);
    const double dt = bench_now() - t0;
    sink = (double)strlen(text);
    free(text);
    json_decref(doc);
    ds_stream_free(st);
    ds_sim_free(sim);
    return dt;
}

/* The command as a user runs it, stdout and stderr to /dev/null. NaN if it cannot be run. */
static double command_run(const char *exe)
{
    const double t0 = bench_now();
    pid_t pid = fork();
    if (pid == 0) {
        if (freopen("/dev/null", "w", stdout) == NULL || freopen("/dev/null", "w", stderr) == NULL) {
            _exit(127);
        }
        execl(exe, exe, "simulate", "--sweep", "0.1:20:200", "--velocity", "0.3", "--rebound", "3000,1200,0.1",
              "--compression", "1500,600,0.1", "--duration", "200", "--json", (char *)NULL);
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        return NAN;
    }
    return bench_now() - t0;
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    const char *exe = argc > 1 ? argv[1] : "build/dampspec";
    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER2);
    ds_model m;
    ds_damper d;
    ds_road road;
    ds_error err;
    const ds_damper_side reb = {3000.0, 1200.0, 0.1}, com = {1500.0, 600.0, 0.1};
    if (ds_model_build(&m, &veh, &err) || ds_damper_knee(&d, &reb, &com, &err) ||
        ds_road_sweep(&road, 0.1, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, &err)) {
        fprintf(stderr, "bench_stream: %s\n", err.msg);
        return 1;
    }
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 200.0;
    const size_t n = 200001;
    double t_aff[REPEATS], t_floor[REPEATS], t_stored[REPEATS], t_stream[REPEATS], t_cmd[REPEATS];
    /* Interleaved, so a change of machine load touches every figure alike. */
    for (size_t r = 0; r < REPEATS; r++) {
        t_aff[r] = floor_run(&road, n, opt.rate, 0);
        t_floor[r] = floor_run(&road, n, opt.rate, 1);
        t_stored[r] = stored_run(&m, &d, &road, &opt);
        t_stream[r] = streamed_run(&m, &d, &road, &opt);
        t_cmd[r] = command_run(exe);
    }
    const double aff = bench_median(t_aff, REPEATS), fl = bench_median(t_floor, REPEATS);
    const double stored = bench_median(t_stored, REPEATS), streamed = bench_median(t_stream, REPEATS);
    const double cmd = bench_median(t_cmd, REPEATS);
    printf("simulate --json summary: 200 s log sweep 0.1-20 Hz at 0.3 m/s, quarter2, knee 3000,1200,0.1 / "
           "1500,600,0.1, 1 kHz (%zu samples), medians of %d\n",
           n, REPEATS);
    printf("  floor, one 4x4 affine update per sample      %8.2f ms  (%5.1f ns/sample)\n", 1e3 * aff, 1e9 * aff / n);
    printf("  floor + road + region test per sample        %8.2f ms  (%5.1f ns/sample)\n", 1e3 * fl, 1e9 * fl / n);
    printf("  stored channels + summary (before)           %8.2f ms  = %5.1f x affine floor, %5.1f x road floor\n",
           1e3 * stored, stored / aff, stored / fl);
    printf("  streamed summary (after)                     %8.2f ms  = %5.1f x affine floor, %5.1f x road floor\n",
           1e3 * streamed, streamed / aff, streamed / fl);
    if (isfinite(cmd)) {
        printf("  %s simulate ... --json (process)   %8.2f ms  = %5.1f x affine floor, %5.1f x road floor\n", exe,
               1e3 * cmd, cmd / aff, cmd / fl);
    } else {
        printf("  %s: not runnable here, command not timed (pass the dampspec executable)\n", exe);
    }
    return 0;
}
