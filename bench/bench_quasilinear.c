/* bench_quasilinear.c: the quasi-linear (self-consistent harmonic-equivalent) frequency response of the
 * reference car with the knee curve rebound 3000,1200,0.1 / compression 1500,600,0.1, against the exact
 * simulation's swept-sine estimate (200 s log sweep 0.1-20 Hz at constant velocity, 1 kHz, rung out) and
 * the linearisation at v = 0, for body displacement and acceleration over 0.5-15 Hz, at road velocities
 * 0.3 and 0.1 m/s: deviations bin by bin, smoothed (power mean over +-10 % in frequency) and per thesis
 * band; the time of each (medians); and the figure (argument 1: its path; default
 * build/bench/quasilinear.png, as scripts/bench runs it from the repository root).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>

#include <dampspec/dampspec.h>
#include <dampspec/equiv.h>

#include "bench_timer.h"

#define REPEATS 7
#define SMOOTH 0.10

static const double TWO_PI = 6.283185307179586476925286766559;

typedef struct curves {
    size_t nb;
    double *f, *ex, *ea, *qx, *qa, *lx, *la, *vamp;
    double t_exact, t_ql, t_lin;
} curves;

static double smoothed(const curves *c, const double *a, const double *b, size_t i)
{
    double pa = 0.0, pb = 0.0;
    for (size_t k = 0; k < c->nb; k++) {
        if (fabs(c->f[k] / c->f[i] - 1.0) <= SMOOTH) {
            pa += a[k] * a[k];
            pb += b[k] * b[k];
        }
    }
    return sqrt(pb / pa);
}

static int run(const ds_model *m, const ds_damper *d, double vel, curves *c)
{
    ds_error err;
    ds_road road;
    if (ds_road_sweep(&road, 0.1, 20.0, 200.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, vel, &err) != DS_OK) {
        fprintf(stderr, "bench_quasilinear: %s\n", err.msg);
        return 1;
    }
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = ds_metrics_sweep_duration(m, d, 1, &road);
    ds_spectral_options so;
    ds_spectral_options_default(&so);
    so.fmin_hz = 0.5;
    so.fmax_hz = 15.0;
    double times[REPEATS];
    ds_channels *ch = NULL;
    ds_spectral *sp = NULL;
    for (size_t r = 0; r < REPEATS; r++) {
        const double t0 = bench_now();
        ds_channels_free(ch);
        ds_spectral_free(sp);
        if (ds_simulate(m, d, 1, &road, &opt, &ch, &err) != DS_OK || (sp = ds_spectral_alloc(ch->n, &so, &err)) == NULL) {
            fprintf(stderr, "bench_quasilinear: %s\n", err.msg);
            return 1;
        }
        c->nb = ds_spectral_bins(sp);
        if (r == 0) {
            c->f = malloc(8 * c->nb * sizeof(double));
            c->ex = c->f + c->nb;
            c->ea = c->ex + c->nb;
            c->qx = c->ea + c->nb;
            c->qa = c->qx + c->nb;
            c->lx = c->qa + c->nb;
            c->la = c->lx + c->nb;
            c->vamp = c->la + c->nb;
        }
        if (ds_spectral_frequencies(sp, c->f, c->nb, &err) != DS_OK ||
            ds_spectral_set_run_input(sp, m, &road, ch, "road", &err) != DS_OK ||
            ds_spectral_estimate_run(sp, m, d, &road, ch, "body_displacement", c->ex, NULL, NULL, c->nb, &err) != DS_OK ||
            ds_spectral_estimate_run(sp, m, d, &road, ch, "body_acceleration", c->ea, NULL, NULL, c->nb, &err) != DS_OK) {
            fprintf(stderr, "bench_quasilinear: %s\n", err.msg);
            return 1;
        }
        times[r] = bench_now() - t0;
    }
    c->t_exact = bench_median(times, REPEATS);
    ds_channels_free(ch);
    ds_spectral_free(sp);

    ds_frf_point *pt = malloc(c->nb * sizeof *pt);
    ds_road_law law;
    ds_road_law_from_sweep(&law, &road, NULL);
    for (size_t r = 0; r < REPEATS; r++) {
        const double t0 = bench_now();
        if (ds_frf_quasilinear(m, d, 1, &law, c->f, c->nb, pt, c->vamp, NULL, &err) != DS_OK) {
            fprintf(stderr, "bench_quasilinear: %s\n", err.msg);
            return 1;
        }
        times[r] = bench_now() - t0;
    }
    c->t_ql = bench_median(times, REPEATS);
    for (size_t i = 0; i < c->nb; i++) {
        const double w = TWO_PI * c->f[i];
        c->qx[i] = hypot(pt[i].q_re[0], pt[i].q_im[0]);
        c->qa[i] = w * w * c->qx[i];
    }
    for (size_t r = 0; r < REPEATS; r++) {
        const double t0 = bench_now();
        ds_frf_compute(m, d, 1, 0, c->f, c->nb, pt, NULL, NULL);
        times[r] = bench_now() - t0;
    }
    c->t_lin = bench_median(times, REPEATS);
    for (size_t i = 0; i < c->nb; i++) {
        const double w = TWO_PI * c->f[i];
        c->lx[i] = hypot(pt[i].q_re[0], pt[i].q_im[0]);
        c->la[i] = w * w * c->lx[i];
    }
    free(pt);

    printf("road velocity %g m/s: %zu bins 0.5-15 Hz; exact run + estimate %.1f ms, quasi-linear %.2f ms (%.2f us "
           "per frequency), linear %.3f ms\n",
           vel, c->nb, 1e3 * c->t_exact, 1e3 * c->t_ql, 1e6 * c->t_ql / (double)c->nb, 1e3 * c->t_lin);
    const char *name[2] = {"displacement", "acceleration"};
    const double *ex[2] = {c->ex, c->ea}, *qv[2] = {c->qx, c->qa}, *lv[2] = {c->lx, c->la};
    for (size_t q = 0; q < 2; q++) {
        double bin_q = 0.0, bin_l = 0.0, sm_q = 0.0, sm_l = 0.0, f_sm = NAN;
        for (size_t i = 0; i < c->nb; i++) {
            bin_q = fmax(bin_q, fabs(qv[q][i] / ex[q][i] - 1.0));
            bin_l = fmax(bin_l, fabs(lv[q][i] / ex[q][i] - 1.0));
            if (c->f[i] * (1.0 - SMOOTH) < 0.5 || c->f[i] * (1.0 + SMOOTH) > 15.0) {
                continue;
            }
            const double e = fabs(smoothed(c, ex[q], qv[q], i) - 1.0);
            if (e > sm_q) {
                sm_q = e;
                f_sm = c->f[i];
            }
            sm_l = fmax(sm_l, fabs(smoothed(c, ex[q], lv[q], i) - 1.0));
        }
        printf("  body %-12s max |QL/exact - 1|: bin %5.1f %%, smoothed +-10 %% %4.2f %% (at %.2f Hz); "
               "linear at v = 0: bin %5.1f %%, smoothed %5.1f %%\n",
               name[q], 100 * bin_q, 100 * sm_q, f_sm, 100 * bin_l, 100 * sm_l);
        const double lo[] = {0.5, 1.0, 3.0, 8.0}, hi[] = {1.0, 3.0, 8.0, 15.0};
        printf("  body %-12s band RMS |H| QL/exact - 1:", name[q]);
        for (size_t b = 0; b < 4; b++) {
            double pe = 0.0, pq = 0.0;
            for (size_t k = 0; k < c->nb; k++) {
                if (c->f[k] >= lo[b] && c->f[k] <= hi[b]) {
                    pe += ex[q][k] * ex[q][k];
                    pq += qv[q][k] * qv[q][k];
                }
            }
            printf("  %g-%g Hz %+.2f %%", lo[b], hi[b], 100 * (sqrt(pq / pe) - 1.0));
        }
        printf("\n");
    }
    return 0;
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    const char *png = argc > 1 ? argv[1] : "build/bench/quasilinear.png";
    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER2);
    ds_model m;
    ds_damper d;
    ds_error err;
    const ds_damper_side reb = {3000.0, 1200.0, 0.1}, com = {1500.0, 600.0, 0.1};
    if (ds_model_build(&m, &veh, &err) != DS_OK || ds_damper_knee(&d, &reb, &com, &err) != DS_OK) {
        fprintf(stderr, "bench_quasilinear: %s\n", err.msg);
        return 1;
    }
    printf("quasi-linear response vs the exact swept-sine estimate, reference car, knee 3000,1200,0.1 / "
           "1500,600,0.1\n");
    curves c[2];
    const double vel[2] = {0.3, 0.1};
    for (size_t k = 0; k < 2; k++) {
        if (run(&m, &d, vel[k], &c[k]) != 0) {
            return 1;
        }
    }
    /* Figure: body displacement and acceleration per unit road height, each road velocity a row. */
    ds_plot_panel panels[4];
    ds_plot_series s[4][3];
    char titles[4][96];
    for (size_t k = 0; k < 2; k++) {
        for (size_t q = 0; q < 2; q++) {
            ds_plot_panel *p = &panels[2 * k + q];
            ds_plot_panel_init(p);
            snprintf(titles[2 * k + q], sizeof titles[0], "body %s, road %g m/s (constant velocity)",
                     q ? "acceleration" : "displacement", vel[k]);
            p->title = titles[2 * k + q];
            p->xlabel = "frequency f [Hz]";
            p->ylabel = q ? "|a_s / y| [m/s^2 per m]" : "|x_s / y| [m/m]";
            p->logx = 1;
            p->logy = 1;
            p->xmin = 0.5;
            p->xmax = 15.0;
            ds_plot_series *ss = s[2 * k + q];
            ss[0] = (ds_plot_series){"exact (swept-sine estimate)", c[k].f, q ? c[k].ea : c[k].ex, c[k].nb,
                                     DS_PLOT_LINE, 7};
            ss[1] = (ds_plot_series){"quasi-linear (harmonic c_eq)", c[k].f, q ? c[k].qa : c[k].qx, c[k].nb,
                                     DS_PLOT_LINE, 0};
            ss[2] = (ds_plot_series){"linear at v = 0", c[k].f, q ? c[k].la : c[k].lx, c[k].nb, DS_PLOT_DASH, 1};
            p->series = ss;
            p->n_series = 3;
            p->legend = DS_LEGEND_AUTO;
        }
    }
    ds_plot_figure fig = {panels, 4, 2, 1600, 1100};
    if (ds_plot_write(&fig, png, DS_PLOT_PNG, &err) != DS_OK) {
        fprintf(stderr, "bench_quasilinear: %s\n", err.msg);
        return 1;
    }
    printf("figure: %s\n", png);
    free(c[0].f);
    free(c[1].f);
    return 0;
}
