/* report_figures.c: the report's figures: drawing a chart to PNG (embedded) and SVG, and the time-history
 * and damper-velocity charts the step and sweep sections share.
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

/* Draw a figure as name.png (always: the report embeds it; removed afterwards if PNG is not an output
 * format) and name.svg (when asked), then embed it with its caption. */
ds_status rp_figure(rctx *c, const char *name, const ds_plot_figure *fig, const char *caption)
{
    char file[128], path[4300];
    snprintf(file, sizeof file, "%s.png", name);
    rp_path_of(c, file, path, sizeof path);
    ds_status st = ds_plot_write(fig, path, DS_PLOT_PNG, c->err);
    if (st != DS_OK) {
        ds_error_prefix(c->err, name);
        return st;
    }
    st = rp_embed_png(c, path, name, caption);
    if (st != DS_OK) {
        return st;
    }
    if (c->s->output_formats & DS_STUDY_OUT_PNG) {
        rp_note_file(c, file);
    } else {
        remove(path);
    }
    if (c->s->output_formats & DS_STUDY_OUT_SVG) {
        snprintf(file, sizeof file, "%s.svg", name);
        rp_path_of(c, file, path, sizeof path);
        st = ds_plot_write(fig, path, DS_PLOT_SVG, c->err);
        if (st != DS_OK) {
            ds_error_prefix(c->err, name);
            return st;
        }
        rp_note_file(c, file);
    }
    return DS_OK;
}

/* ---- time histories shared by the step and sweep sections ------------------------------------------ */

/* Below this fraction of the largest channel of the same kind the values are the integrator's round-off,
 * not a response: an in-phase step on a symmetric half car leaves roll at 1e-15 rad (exactly zero by
 * construction), which a chart would otherwise autoscale into a curve. */
#define ROUND_OFF_FRACTION 1e-12

/* The kind of a unit with rotation read as translation ("rad/s^2" -> "m/s^2"), so a roll channel is judged
 * against the body's bounce of the same derivative order. */
static void unit_kind(const char *unit, char out[24])
{
    if (strncmp(unit, "rad", 3) == 0) {
        snprintf(out, 24, "m%s", unit + 3);
    } else {
        snprintf(out, 24, "%s", unit);
    }
}

/* 1 when channel name of run ch is round-off zero: its max |value| is at most ROUND_OFF_FRACTION of the
 * largest |value| among the run's channels of the same unit kind (or the channel is all zeros). */
int rp_round_off_zero(const ds_channels *ch, const char *name)
{
    size_t idx = ds_channels_index(ch, name);
    if (idx == (size_t)-1 || ch->unit[idx] == NULL || ch->unit[idx][0] == '\0') {
        return 0;
    }
    char kind[24], other[24];
    unit_kind(ch->unit[idx], kind);
    double own = 0.0, scale = 0.0;
    for (size_t c = 0; c < ch->n_ch; c++) {
        unit_kind(ch->unit[c] != NULL ? ch->unit[c] : "", other);
        if (strcmp(other, kind) != 0 || strcmp(ch->name[c], "time") == 0) {
            continue;
        }
        const double *x = ch->data + c * ch->n;
        double mx = 0.0;
        for (size_t i = 0; i < ch->n; i++) {
            if (fabs(x[i]) > mx) {
                mx = fabs(x[i]);
            }
        }
        if (c == idx) {
            own = mx;
        }
        if (mx > scale) {
            scale = mx;
        }
    }
    return own == 0.0 || own <= ROUND_OFF_FRACTION * scale;
}

/* The channels shown in time-history figures, in order, those the model records. */
static size_t history_channels(const ds_channels *ch, const char *out[], size_t cap)
{
    static const char *const want[] = {"body_displacement",
                                       "bounce_displacement",
                                       "roll",
                                       "pitch",
                                       "wheel_displacement",
                                       "left_wheel_displacement",
                                       "front_wheel_displacement",
                                       "body_acceleration",
                                       "bounce_acceleration",
                                       "roll_acceleration",
                                       "pitch_acceleration",
                                       "wheel_acceleration",
                                       "left_wheel_acceleration",
                                       "front_wheel_acceleration",
                                       "body_jerk",
                                       "bounce_jerk",
                                       "travel",
                                       "left_travel",
                                       "front_travel"};
    size_t n = 0;
    for (size_t i = 0; i < sizeof want / sizeof want[0] && n < cap; i++) {
        if (ds_channels_get(ch, want[i]) != NULL) {
            out[n++] = want[i];
        }
    }
    return n;
}

/* How a time-history channel is drawn: its axis title in words with the thesis symbol, and the
 * engineering unit it is plotted in (displacements in mm, angles in mrad). */
typedef struct history_axis {
    const char *channel;
    const char *title; /* words and symbol, e.g. "body displacement x_s" */
    const char *unit;  /* plotted unit */
    double scale;      /* plotted value = SI value * scale */
} history_axis;

static const history_axis history_axes[] = {
    {"body_displacement", "body displacement x#ds#u", "mm", 1e3},
    {"bounce_displacement", "bounce displacement x", "mm", 1e3},
    {"roll", "roll angle #gf", "mrad", 1e3},
    {"pitch", "pitch angle #gh", "mrad", 1e3},
    {"wheel_displacement", "wheel displacement x#du#u", "mm", 1e3},
    {"left_wheel_displacement", "left wheel displacement x#d1#u", "mm", 1e3},
    {"front_wheel_displacement", "front wheel displacement x#d1#u", "mm", 1e3},
    {"body_acceleration", "body acceleration", "m/s^2", 1.0},
    {"bounce_acceleration", "bounce acceleration", "m/s^2", 1.0},
    {"roll_acceleration", "roll acceleration", "rad/s^2", 1.0},
    {"pitch_acceleration", "pitch acceleration", "rad/s^2", 1.0},
    {"wheel_acceleration", "wheel acceleration", "m/s^2", 1.0},
    {"left_wheel_acceleration", "left wheel acceleration", "m/s^2", 1.0},
    {"front_wheel_acceleration", "front wheel acceleration", "m/s^2", 1.0},
    {"body_jerk", "body jerk", "m/s^3", 1.0},
    {"bounce_jerk", "bounce jerk", "m/s^3", 1.0},
    {"travel", "suspension travel x#ds#u - x#du#u", "mm", 1e3},
    {"left_travel", "left suspension travel", "mm", 1e3},
    {"front_travel", "front suspension travel", "mm", 1e3},
};

static const history_axis *history_axis_of(const char *channel)
{
    for (size_t i = 0; i < sizeof history_axes / sizeof history_axes[0]; i++) {
        if (strcmp(history_axes[i].channel, channel) == 0) {
            return &history_axes[i];
        }
    }
    return NULL;
}

/* The time window a step's histories need: 1.5 x the latest 2 % settling time of any damper's body or
 * wheel (at least 1 s), on a nice limit, never beyond the record. NaN settling times are ignored; none
 * at all gives the record's length. */
double rp_step_window(const ds_step_metrics met[], size_t nd, double duration)
{
    double latest = 0.0;
    for (size_t i = 0; i < nd; i++) {
        for (size_t b = 0; b < met[i].n_bodies; b++) {
            const double ts = met[i].body[b].info.settling_time;
            if (isfinite(ts) && ts > latest) {
                latest = ts;
            }
        }
    }
    if (latest <= 0.0) {
        return duration;
    }
    double w = rp_nice_ceil(1.5 * latest);
    w = w < 1.0 ? 1.0 : w;
    return w < duration ? w : duration;
}

ds_status rp_overlay_figure(rctx *c, const char *name, ds_channels *const runs[], size_t nd, const char *caption,
                            double t_max)
{
    const char *chans[8];
    size_t nc = history_channels(runs[0], chans, 6);
    ds_plot_panel p[8];
    ds_plot_series *series = malloc(nc * nd * sizeof *series + 1);
    char(*titles)[64] = malloc(nc * sizeof *titles + 1), (*ylab)[80] = malloc(nc * sizeof *ylab + 1);
    if (series == NULL || titles == NULL || ylab == NULL) {
        free(series);
        free(titles);
        free(ylab);
        return rp_oom(c, name);
    }
    const double *t = ds_channels_get(runs[0], "time");
    double *zeros = calloc(runs[0]->n + 1, sizeof *zeros); /* drawn for a round-off-zero channel */
    if (zeros == NULL) {
        free(series);
        free(titles);
        free(ylab);
        return rp_oom(c, name);
    }
    /* Channels plotted in another unit are drawn from scaled copies, one per damper and channel. */
    double **scaled = calloc(nc * nd + 1, sizeof *scaled);
    if (scaled == NULL) {
        free(zeros);
        free(series);
        free(titles);
        free(ylab);
        return rp_oom(c, name);
    }
    ds_status st = DS_OK;
    for (size_t k = 0; k < nc; k++) {
        ds_plot_panel_init(&p[k]);
        size_t idx = ds_channels_index(runs[0], chans[k]);
        rp_words(chans[k], titles[k], sizeof titles[k]);
        const history_axis *ax = history_axis_of(chans[k]);
        if (ax != NULL) {
            snprintf(ylab[k], sizeof ylab[k], "%s [%s]", ax->title, ax->unit);
        } else {
            snprintf(ylab[k], sizeof ylab[k], "%s [%s]", chans[k], runs[0]->unit[idx]);
        }
        int all_zero = 1;
        for (size_t i = 0; i < nd; i++) {
            int z = rp_round_off_zero(runs[i], chans[k]) && runs[i]->n <= runs[0]->n;
            all_zero = all_zero && z;
            const double *y = z ? zeros : ds_channels_get(runs[i], chans[k]);
            if (!z && ax != NULL && ax->scale != 1.0) {
                double *copy = malloc((runs[i]->n + 1) * sizeof *copy);
                if (copy == NULL) {
                    st = rp_oom(c, name);
                    break;
                }
                for (size_t j = 0; j < runs[i]->n; j++) {
                    copy[j] = ax->scale * y[j];
                }
                scaled[k * nd + i] = copy;
                y = copy;
            }
            series[k * nd + i] = (ds_plot_series){c->s->dampers[i].name,
                                                  ds_channels_get(runs[i], "time"),
                                                  y,
                                                  runs[i]->n,
                                                  DS_PLOT_LINE,
                                                  (int)i};
        }
        if (st != DS_OK) {
            break;
        }
        if (all_zero) {
            size_t len = strlen(titles[k]);
            snprintf(titles[k] + len, sizeof titles[k] - len, " (zero: not excited)");
            p[k].ymin = -1;
            p[k].ymax = 1;
        }
        p[k].title = titles[k];
        p[k].xlabel = "time t [s]";
        p[k].ylabel = ylab[k];
        p[k].series = series + k * nd;
        p[k].n_series = nd;
        p[k].xmax = t_max;
        p[k].legend = k == 0 ? DS_LEGEND_AUTO : DS_LEGEND_NONE;
    }
    ds_plot_figure fig = {p, nc, 2, FIG_W, 330 * (int)((nc + 1) / 2) + 40};
    if (st == DS_OK) {
        st = rp_figure(c, name, &fig, caption);
    }
    (void)t;
    for (size_t k = 0; k < nc * nd; k++) {
        free(scaled[k]);
    }
    free(scaled);
    free(zeros);
    free(series);
    free(titles);
    free(ylab);
    return st;
}

/* Damper velocity of each damper over time with its knee velocities drawn and its three regions shaded as
 * bands of velocity (high-speed rebound above the rebound knee, low speed between, high-speed compression
 * below the compression knee); the legend gives the share of the record spent in each (from the recorded
 * region channel, so it is an exact count of samples). */
ds_status rp_velocity_figure(rctx *c, const char *name, ds_channels *const runs[], size_t nd, double t_max,
                             const ds_plot_refline *extra, size_t n_extra)
{
    char vname[64], rname[64];
    rp_mount_channel(&c->model, 0, "damper_velocity", vname, sizeof vname);
    rp_mount_channel(&c->model, 0, "damper_region", rname, sizeof rname);
    ds_plot_panel *p = calloc(nd, sizeof *p);
    ds_plot_series *series = calloc(nd, sizeof *series);
    ds_plot_shade *shades = calloc(nd * 3, sizeof *shades);
    ds_plot_refline *lines = calloc(nd * (2 + n_extra), sizeof *lines);
    /* titles: the longest one with a 63-byte damper name fits 128 */
    char(*labels)[3][96] = calloc(nd, sizeof *labels), (*titles)[128] = calloc(nd, sizeof *titles);
    char(*klab)[2][40] = calloc(nd, sizeof *klab);
    ds_status st = DS_OK;
    if (p == NULL || series == NULL || shades == NULL || lines == NULL || labels == NULL || titles == NULL ||
        klab == NULL) {
        st = rp_oom(c, name);
    }
    for (size_t i = 0; i < nd && st == DS_OK; i++) {
        const ds_damper *d = &c->s->dampers[i].damper;
        const double *t = ds_channels_get(runs[i], "time"), *v = ds_channels_get(runs[i], vname);
        const double *reg = ds_channels_get(runs[i], rname);
        ds_plot_panel_init(&p[i]);
        series[i] = (ds_plot_series){"damper velocity", t, v, runs[i]->n, DS_PLOT_LINE, 6};
        size_t nl = 0, nsh = 0;
        for (size_t k = 0; k < n_extra; k++) {
            lines[i * (2 + n_extra) + nl++] = extra[k];
        }
        int knees = isfinite(d->knee_rebound) && isfinite(d->knee_compression) && d->kind != DS_DAMPER_LINEAR &&
                    d->kind != DS_DAMPER_ASYMMETRIC;
        if (knees && v != NULL && reg != NULL) {
            size_t count[DS_REGION_COUNT] = {0};
            for (size_t k = 0; k < runs[i]->n; k++) {
                int r = (int)reg[k];
                if (r >= 0 && r < DS_REGION_COUNT) {
                    count[r]++;
                }
            }
            double total = (double)runs[i]->n;
            snprintf(klab[i][0], sizeof klab[i][0], "knee %.3g m/s", d->knee_rebound);
            snprintf(klab[i][1], sizeof klab[i][1], "knee %.3g m/s", d->knee_compression);
            lines[i * (2 + n_extra) + nl++] = (ds_plot_refline){0, d->knee_rebound, klab[i][0], -1};
            lines[i * (2 + n_extra) + nl++] = (ds_plot_refline){0, d->knee_compression, klab[i][1], -1};
            snprintf(labels[i][0], sizeof labels[i][0], "high-speed rebound: %.1f %% of the time",
                     100 * (double)count[DS_REGION_HS_REBOUND] / total);
            snprintf(labels[i][1], sizeof labels[i][1], "low speed: %.1f %% of the time",
                     100 * (double)(count[DS_REGION_LS_REBOUND] + count[DS_REGION_LS_COMPRESSION]) / total);
            snprintf(labels[i][2], sizeof labels[i][2], "high-speed compression: %.1f %% of the time",
                     100 * (double)count[DS_REGION_HS_COMPRESSION] / total);
            ds_plot_shade *sh = shades + i * 3;
            sh[nsh++] = (ds_plot_shade){-INFINITY, INFINITY, d->knee_rebound, INFINITY, 1, labels[i][0]};
            sh[nsh++] = (ds_plot_shade){-INFINITY, INFINITY, d->knee_compression, d->knee_rebound, 2, labels[i][1]};
            sh[nsh++] = (ds_plot_shade){-INFINITY, INFINITY, -INFINITY, d->knee_compression, 0, labels[i][2]};
            snprintf(titles[i], sizeof titles[i], "Damper velocity: %s", c->s->dampers[i].name);
        } else {
            snprintf(titles[i], sizeof titles[i], "Damper velocity: %s (no knee: one region per direction)",
                     c->s->dampers[i].name);
        }
        p[i].title = titles[i];
        p[i].xlabel = "time t [s]";
        p[i].ylabel = "damper velocity v [m/s]";
        p[i].series = &series[i];
        p[i].n_series = 1;
        p[i].shades = shades + i * 3;
        p[i].n_shades = nsh;
        p[i].lines = lines + i * (2 + n_extra);
        p[i].n_lines = nl;
        p[i].xmax = t_max;
        p[i].legend = DS_LEGEND_AUTO;
    }
    if (st == DS_OK) {
        ds_plot_figure fig = {p, nd, 1, FIG_W, 300 * (int)nd + 40};
        st = rp_figure(c, name, &fig,
                       "Damper velocity over time with the knee velocities dotted; the shaded bands are the high-speed "
                       "rebound (orange), low-speed (green) and high-speed compression (blue) regions, with the share "
                       "of the record spent in each.");
    }
    free(p);
    free(series);
    free(shades);
    free(lines);
    free(labels);
    free(titles);
    free(klab);
    return st;
}
