/* bench_sweep_analysis.c: time of one 200 s log sweep (0.1-20 Hz, constant velocity 0.3 m/s, 10 s
 * ring-out tail) of the 2-DoF reference car with the non-linear asymmetric knee curve (rebound 3000 N s/m
 * to 1200 N s/m past 0.1 m/s, compression 1500 to 600 N s/m past 0.1 m/s), recorded at 1 kHz, plus its
 * whole frequency-sector analysis: the estimate of every output channel, band tables (time and spectral
 * RMS, peaks), region occupancy and knee crossings. Medians over repeated runs, in ms.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>

#include <dampspec/bandrms.h>
#include <dampspec/dampspec.h>

#include "bench_timer.h"
#include <dampspec/spectral.h>

#define REPEATS 15

static const char *const channels[] = {
    "body_displacement", "body_acceleration", "wheel_displacement", "wheel_acceleration", "travel", "tyre_force"};
#define N_CH (sizeof channels / sizeof channels[0])

/* The whole analysis of one run; returns the number of knee crossings (so nothing is optimised away). */
static size_t analyse(const ds_model *model, const ds_road *road, const ds_damper *d, const ds_channels *ch,
                      ds_spectral_method method, double duration, double *checksum)
{
    ds_error err;
    ds_spectral_options opt;
    ds_spectral_options_default(&opt);
    opt.method = method;
    opt.rate = ch->rate;
    opt.fmin_hz = road->f0_hz;
    opt.fmax_hz = road->f1_hz;
    ds_spectral *sp = ds_spectral_alloc(ch->n, &opt, &err);
    if (sp == NULL) {
        fprintf(stderr, "bench: %s\n", err.msg);
        exit(1);
    }
    size_t nb = ds_spectral_bins(sp), n = ch->n;
    double *f = malloc(sizeof(double) * nb), *mag = malloc(sizeof(double) * nb), *ph = malloc(sizeof(double) * nb);
    double *coh = malloc(sizeof(double) * nb);
    double t_jump[DS_SPECTRAL_MAX_JUMPS];
    size_t n_jump = ds_spectral_run_jumps(model, road, duration, t_jump, DS_SPECTRAL_MAX_JUMPS);
    ds_spectral_frequencies(sp, f, nb, &err);
    if (method == DS_SPECTRAL_SWEEP) {
        ds_spectral_set_jumps(sp, t_jump, n_jump, &err);
    }
    if (ds_spectral_set_input(sp, ds_channels_get(ch, "road"), n, &err) != DS_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        exit(1);
    }
    ds_bands bands;
    ds_bandrms_default_bands(&bands);
    double acc = 0.0;
    for (size_t c = 0; c < N_CH; c++) {
        const double *y = ds_channels_get(ch, channels[c]);
        double trms[DS_BANDS_MAX], srms[DS_BANDS_MAX];
        ds_band_peak pk[DS_BANDS_MAX];
        ds_spectral_estimate(sp, y, n, mag, ph, coh, nb, &err);
        ds_bandrms_time(road, ch->rate, y, n, &bands, trms, bands.n, &err);
        ds_bandrms_spectral(f, mag, nb, &bands, srms, bands.n, &err);
        ds_bandrms_peaks(f, mag, nb, &bands, pk, bands.n, &err);
        acc += trms[1] + srms[1] + pk[1].mag;
    }
    const double *v = ds_channels_get(ch, "damper_velocity");
    ds_band_regions reg[DS_BANDS_MAX];
    ds_bandrms_regions(road, ch->rate, v, n, d, &bands, reg, bands.n, &err);
    size_t count = 0;
    double t_leave;
    ds_bandrms_knee_crossings(road, ch->rate, v, n, d, NULL, 0, &count, NULL, &err);
    ds_knee_crossing *kc = malloc(sizeof(ds_knee_crossing) * (count + 1));
    ds_bandrms_knee_crossings(road, ch->rate, v, n, d, kc, count, &count, &t_leave, &err);
    acc += reg[2].fraction[DS_REGION_HS_REBOUND] + t_leave;
    *checksum += acc;
    free(kc);
    free(f);
    free(mag);
    free(ph);
    free(coh);
    ds_spectral_free(sp);
    return count;
}

int main(void)
{
    gsl_set_error_handler_off();
    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER2);
    ds_model model;
    ds_damper d;
    ds_road road;
    ds_error err;
    ds_damper_side rebound = {3000.0, 1200.0, 0.1}, compression = {1500.0, 600.0, 0.1};
    if (ds_model_build(&model, &veh, &err) != DS_OK || ds_damper_knee(&d, &rebound, &compression, &err) != DS_OK ||
        ds_road_sweep(&road, 0.1, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.3, &err) != DS_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        return 1;
    }
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 210.0;
    opt.rate = 1000.0;
    double t_sim[REPEATS], t_sweep[REPEATS], t_welch[REPEATS], t_total[REPEATS];
    double checksum = 0.0;
    size_t crossings = 0, samples = 0;
    for (size_t r = 0; r < REPEATS; r++) {
        double t0 = bench_now();
        ds_channels *ch = NULL;
        if (ds_simulate(&model, &d, 1, &road, &opt, &ch, &err) != DS_OK) {
            fprintf(stderr, "bench: %s\n", err.msg);
            return 1;
        }
        double t1 = bench_now();
        crossings = analyse(&model, &road, &d, ch, DS_SPECTRAL_SWEEP, opt.duration, &checksum);
        double t2 = bench_now();
        analyse(&model, &road, &d, ch, DS_SPECTRAL_WELCH, opt.duration, &checksum);
        double t3 = bench_now();
        samples = ch->n;
        ds_channels_free(ch);
        t_sim[r] = 1e3 * (t1 - t0);
        t_sweep[r] = 1e3 * (t2 - t1);
        t_welch[r] = 1e3 * (t3 - t2);
        t_total[r] = 1e3 * (t2 - t0);
    }
    printf("bench_sweep_analysis: quarter2, knee curve rebound 3000,1200,0.1 / compression 1500,600,0.1 (N s/m, m/s),\n"
           "  log sweep 0.1-20 Hz over 200 s at 0.3 m/s, 210 s at 1 kHz (%zu samples), %zu knee crossings,\n"
           "  %zu channels estimated, 4 bands; median of %d runs (checksum %.6g)\n",
           samples, crossings, (size_t)N_CH, REPEATS, checksum);
    printf("  simulation                               %9.2f ms\n", bench_median(t_sim, REPEATS));
    printf("  analysis, sweep estimate (default)       %9.2f ms\n", bench_median(t_sweep, REPEATS));
    printf("  total, simulation + sweep analysis       %9.2f ms\n", bench_median(t_total, REPEATS));
    printf("  analysis, welch estimate (nfft 8192)     %9.2f ms\n", bench_median(t_welch, REPEATS));
    return 0;
}
