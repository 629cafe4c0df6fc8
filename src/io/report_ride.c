/* report_ride.c: the report's ride section: every damper on a random-road load case (ISO 8608), with the
 * ISO 2631-1 Wk comfort figures of the body acceleration (a_w, VDV, crest factor, MTVV and the comfort
 * reaction), road holding (dynamic load coefficient, smallest total tyre load) and travel RMS; the weighted
 * acceleration spectrum per damper (Welch on the simulated a_w(t), with the spectral route |W H|^2 G beside
 * it for linear dampers) and the DLC per damper as bars.
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

#include <dampspec/limits.h>
#include <dampspec/ride.h>

#define RIDE_NFFT 2048      /* Welch segment: 4.1 s at 500 Hz, 0.24 Hz bins */
#define RIDE_BANDS_PER_OCTAVE 6 /* the plotted spectrum: bin averages over 1/6-octave bands (smooth, small) */
#define RIDE_PSD_FMIN 0.5   /* plotted band [Hz]: the Wk weighting's range of interest */
#define RIDE_PSD_FMAX 30.0

typedef struct ride_row {
    ds_comfort cf;
    double dlc, min_load, travel_rms;
} ride_row;

/* One damper on the road: its figures, and the weighted acceleration PSD on the workspace's bins. */
static ds_status ride_one(rctx *c, const ds_study_case *lc, const ds_damper *d, ds_spectral *sp, double psd[],
                          size_t nb, ride_row *row)
{
    ds_damper m[DS_MAX_MOUNTS];
    rp_fill_mounts(c, d, m);
    ds_channels *ch = NULL;
    ds_status st = ds_simulate(&c->model, m, c->model.n_mounts, &lc->road, &lc->sim, &ch, c->err);
    if (st != DS_OK) {
        return st;
    }
    size_t i0 = (size_t)llround(lc->lines->fade * ch->rate);
    const int quarter = c->model.kind == DS_MODEL_QUARTER1 || c->model.kind == DS_MODEL_QUARTER2;
    const double *acc = ds_channels_get(ch, quarter ? "body_acceleration" : "bounce_acceleration");
    double *aw = malloc(ch->n * sizeof *aw);
    if (aw == NULL) {
        ds_channels_free(ch);
        return rp_oom(c, "ride");
    }
    st = ds_ride_comfort(DS_WEIGHTING_WK, acc, ch->n, ch->rate, i0, &row->cf, aw, c->err);
    if (st == DS_OK) {
        st = ds_spectral_psd(sp, aw + i0, ch->n - i0, psd, nb, c->err);
    }
    ds_static_state ss;
    ds_model_static_state(&c->model, &ss);
    row->dlc = c->model.has_tyre ? 0.0 : NAN;
    row->min_load = c->model.has_tyre ? INFINITY : NAN;
    for (size_t w = 0; st == DS_OK && c->model.has_tyre && w < c->model.n_wheels; w++) {
        char name[48];
        snprintf(name, sizeof name, "%s%styre_force", c->model.wheel[w], c->model.wheel[w][0] ? "_" : "");
        ds_road_holding rh;
        st = ds_ride_road_holding(ds_channels_get(ch, name), ch->n, ch->rate, i0, ss.tyre_load[w], &rh, c->err);
        if (st == DS_OK) {
            row->dlc = fmax(row->dlc, rh.dlc);
            row->min_load = fmin(row->min_load, rh.min_load);
        }
    }
    row->travel_rms = 0.0;
    for (size_t j = 0; st == DS_OK && j < c->model.n_mounts; j++) {
        char name[48];
        rp_mount_channel(&c->model, j, "travel", name, sizeof name);
        double rms;
        ds_ride_rms_range(ds_channels_get(ch, name), ch->n, i0, &rms, NULL, NULL);
        row->travel_rms = fmax(row->travel_rms, rms);
    }
    free(aw);
    ds_channels_free(ch);
    return st;
}

static void ride_table(rctx *c, const ride_row rows[])
{
    const ds_study *s = c->s;
    ds_strbuf_printf(&c->html, "<table><tr><th>damper</th><th>a_w [m/s^2]</th><th>VDV [m/s^1.75]</th>"
                               "<th>crest [-]</th><th>MTVV [m/s^2]</th><th>comfort (ISO 2631-1 Annex C)</th>"
                               "<th>DLC [-]</th><th>min tyre load [N]</th><th>travel RMS [m]</th></tr>\n");
    for (size_t i = 0; i < s->n_dampers; i++) {
        char t[6][40];
        ds_strbuf_printf(&c->html, "<tr><td>");
        rp_html(&c->html, s->dampers[i].name);
        ds_strbuf_printf(&c->html, "</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>", rp_cell(rows[i].cf.aw, t[0]),
                         rp_cell(rows[i].cf.vdv, t[1]), rp_cell(rows[i].cf.crest, t[2]), rp_cell(rows[i].cf.mtvv, t[3]));
        rp_html(&c->html, ds_ride_comfort_band(rows[i].cf.aw));
        ds_strbuf_printf(&c->html, "</td><td>%s</td><td>%s</td><td>%s</td></tr>\n", rp_cell(rows[i].dlc, t[4]),
                         rp_cell(rows[i].min_load, t[5]), rp_cell(rows[i].travel_rms, t[0]));
    }
    ds_strbuf_printf(&c->html, "</table>\n");
}

static json_t *ride_json(const rctx *c, const ds_study_case *lc, const ride_row rows[])
{
    json_t *o = json_object(), *d = json_object();
    json_object_set_new(o, "load_case", json_string(lc->name));
    json_object_set_new(o, "window_start", ds_json_number(lc->lines->fade));
    json_object_set_new(o, "weighting", json_string("wk"));
    for (size_t i = 0; i < c->s->n_dampers; i++) {
        json_object_set_new(d, c->s->dampers[i].name,
                            json_pack("{s:o,s:o,s:o,s:o,s:s,s:o,s:o,s:o}", "aw", ds_json_number(rows[i].cf.aw), "vdv",
                                      ds_json_number(rows[i].cf.vdv), "crest", ds_json_number(rows[i].cf.crest),
                                      "mtvv", ds_json_number(rows[i].cf.mtvv), "comfort",
                                      ds_ride_comfort_band(rows[i].cf.aw), "dlc", ds_json_number(rows[i].dlc),
                                      "min_load", ds_json_number(rows[i].min_load), "travel_rms",
                                      ds_json_number(rows[i].travel_rms)));
    }
    json_object_set_new(o, "dampers", d);
    return o;
}

/* Average psd[0..nb) (bins f) over 1/RIDE_BANDS_PER_OCTAVE-octave bands from RIDE_PSD_FMIN to
 * RIDE_PSD_FMAX: band centres into fc, means into out; returns the band count (bands holding no bin are
 * skipped). */
static size_t octave_average(const double *f, const double *psd, size_t nb, double fc[], double out[], size_t cap)
{
    size_t n = 0;
    const double step = pow(2.0, 1.0 / RIDE_BANDS_PER_OCTAVE);
    for (double lo = RIDE_PSD_FMIN; lo < RIDE_PSD_FMAX && n < cap; lo *= step) {
        double hi = lo * step, sum = 0.0;
        size_t k = 0;
        for (size_t i = 0; i < nb; i++) {
            if (f[i] >= lo && f[i] < hi) {
                sum += psd[i];
                k++;
            }
        }
        if (k > 0) {
            fc[n] = sqrt(lo * hi);
            out[n++] = sum / (double)k;
        }
    }
    return n;
}

#define RIDE_MAX_BANDS 64

/* The plot: f[0..nb) band centres, psd of damper i at psd + i * stride; the spectral route for linear
 * dampers evaluated at the same centres. */
static ds_status spectrum_plot(rctx *c, const ds_study_case *lc, const double *f, const double *psd, size_t nb,
                               size_t stride)
{
    const ds_study *s = c->s;
    size_t nd = s->n_dampers;
    ds_plot_series *ser = calloc(2 * nd, sizeof *ser);
    double *route = calloc(nd * nb, sizeof *route);
    char(*labels)[64] = calloc(nd, sizeof *labels);
    if (ser == NULL || route == NULL || labels == NULL) {
        free(ser);
        free(route);
        free(labels);
        return rp_oom(c, "ride");
    }
    size_t ns = 0, k0 = 0;
    while (k0 < nb && f[k0] < RIDE_PSD_FMIN) {
        k0++; /* the log axis starts at RIDE_PSD_FMIN */
    }
    ds_status st = DS_OK;
    for (size_t i = 0; i < nd && st == DS_OK; i++) {
        ser[ns++] = (ds_plot_series){s->dampers[i].name, f + k0, psd + i * stride + k0, nb - k0, DS_PLOT_LINE, (int)i};
        ds_damper m[DS_MAX_MOUNTS];
        rp_fill_mounts(c, &s->dampers[i].damper, m);
        int linear = 1;
        double cm[DS_MAX_MOUNTS];
        for (size_t j = 0; j < c->model.n_mounts; j++) {
            linear &= ds_damper_is_linear(&m[j]);
            cm[j] = m[j].slope[0];
        }
        if (linear) {
            st = ds_ride_spectral_psd(&c->model, cm, lc->lines, DS_WEIGHTING_WK, f + k0, nb - k0, NULL, route + i * nb,
                                      c->err);
            snprintf(labels[i], sizeof labels[i], "%s, spectral route", s->dampers[i].name);
            ser[ns++] = (ds_plot_series){labels[i], f + k0, route + i * nb, nb - k0, DS_PLOT_DASH, (int)i};
        }
    }
    if (st == DS_OK) {
        ds_plot_panel p;
        ds_plot_panel_init(&p);
        p.title = "Wk-weighted body acceleration";
        p.xlabel = "frequency f [Hz]";
        p.ylabel = "PSD of a_w [(m/s^2)^2/Hz]";
        p.logx = 1;
        p.logy = 1;
        p.xmin = k0 < nb ? f[k0] : RIDE_PSD_FMIN;
        p.xmax = RIDE_PSD_FMAX;
        p.series = ser;
        p.n_series = ns;
        p.legend = DS_LEGEND_AUTO;
        ds_plot_figure fig = {&p, 1, 1, 1000, 420};
        st = rp_figure(c, "ride_spectrum", &fig,
                       "Power spectral density of the Wk-weighted body acceleration on the rough road, per damper "
                       "(Welch, Hann, 2048-point segments over the record after the fade-in, averaged in "
                       "1/6-octave bands); dashed: the spectral route |W H|^2 G(f) for a linear damper.");
    }
    free(ser);
    free(route);
    free(labels);
    return st;
}

/* The weighted spectrum of every damper, the spectral route beside each linear one. */
static ds_status spectrum_figure(rctx *c, const ds_study_case *lc, const double *f_bins, const double *psd_bins,
                                 size_t n_bins)
{
    double f[RIDE_MAX_BANDS];
    double *psd = calloc(c->s->n_dampers * RIDE_MAX_BANDS, sizeof *psd);
    if (psd == NULL) {
        return rp_oom(c, "ride");
    }
    size_t nb = 0;
    for (size_t i = 0; i < c->s->n_dampers; i++) {
        nb = octave_average(f_bins, psd_bins + i * n_bins, n_bins, f, psd + i * RIDE_MAX_BANDS, RIDE_MAX_BANDS);
    }
    ds_status st = spectrum_plot(c, lc, f, psd, nb, RIDE_MAX_BANDS);
    free(psd);
    return st;
}

static ds_status bars_figure(rctx *c, const ride_row rows[])
{
    const ds_study *s = c->s;
    size_t nd = s->n_dampers;
    const char **names = calloc(nd, sizeof *names);
    double *dlc = calloc(nd, sizeof *dlc);
    int *col = calloc(nd, sizeof *col);
    if (names == NULL || dlc == NULL || col == NULL) {
        free(names);
        free(dlc);
        free(col);
        return rp_oom(c, "ride");
    }
    for (size_t i = 0; i < nd; i++) {
        names[i] = s->dampers[i].name;
        dlc[i] = rows[i].dlc;
        col[i] = (int)i;
    }
    ds_plot_bars b = {nd, names, 1, NULL, dlc, col};
    ds_plot_panel p;
    ds_plot_panel_init(&p);
    p.title = "Road holding: dynamic load coefficient per damper";
    p.ylabel = "DLC [-]";
    p.ymin = 0.0;
    p.bars = &b;
    p.legend = DS_LEGEND_NONE;
    ds_plot_figure fig = {&p, 1, 1, 1000, 340};
    ds_status st = rp_figure(c, "ride_dlc", &fig,
                             "The dynamic load coefficient (RMS tyre load variation over the static load, largest over "
                             "the tyres) per damper on the rough road: lower keeps the grip steadier. Read it beside "
                             "a_w in the table: a damper that lowers one and raises the other trades road holding "
                             "against comfort.");
    free(names);
    free(dlc);
    free(col);
    return st;
}

ds_status rp_ride(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_case *lc = ds_study_find_case(s, s->analyses.ride_case);
    size_t nd = s->n_dampers;
    size_t n_rec = (size_t)floor(lc->sim.duration * lc->sim.rate + 1e-9) + 1;
    size_t i0 = (size_t)llround(lc->lines->fade * lc->sim.rate);
    ds_spectral_options so;
    ds_spectral_options_default(&so);
    so.method = DS_SPECTRAL_WELCH;
    so.rate = lc->sim.rate;
    so.nfft = RIDE_NFFT;
    so.fmax_hz = fmin(RIDE_PSD_FMAX, 0.5 * lc->sim.rate);
    if (i0 + RIDE_NFFT > n_rec) {
        return ds_error_set(c->err, DS_EINVAL, "duration", lc->sim.duration,
                            "load case '%s': %g s is too short for the ride spectrum (needs %g s after the fade-in)",
                            lc->name, lc->sim.duration, RIDE_NFFT / lc->sim.rate);
    }
    ds_spectral *sp = ds_spectral_alloc(n_rec - i0, &so, c->err);
    if (sp == NULL) {
        return c->err->code;
    }
    size_t nb = ds_spectral_bins(sp);
    double *f = calloc(nb, sizeof *f), *psd = calloc(nd * nb, sizeof *psd);
    ride_row *rows = calloc(nd, sizeof *rows);
    ds_status st = f == NULL || psd == NULL || rows == NULL ? rp_oom(c, "ride") : DS_OK;
    if (st == DS_OK) {
        st = ds_spectral_frequencies(sp, f, nb, c->err);
    }
    for (size_t i = 0; i < nd && st == DS_OK; i++) {
        char stage[96];
        snprintf(stage, sizeof stage, "ride: %s", s->dampers[i].name);
        st = ride_one(c, lc, &s->dampers[i].damper, sp, psd + i * nb, nb, &rows[i]);
        rp_progress(c, 1, stage);
    }
    if (st == DS_OK) {
        char read[600];
        snprintf(read, sizeof read,
                 "Every damper on load case %s, an ISO 8608 random road at %g m/s (%g s after a %g s fade-in): the "
                 "body's ISO 2631-1 Wk-weighted acceleration (a_w, VDV, crest factor, MTVV and the standard's comfort "
                 "reaction) and road holding (the dynamic load coefficient, RMS tyre load variation over the static "
                 "load, and the smallest total load). Lower a_w is a calmer ride, lower DLC a tyre that keeps its "
                 "grip.",
                 lc->name, lc->lines->speed, lc->sim.duration - lc->lines->fade, lc->lines->fade);
        rp_section(c, "ride", "Ride comfort and road holding on a rough road", read);
        ride_table(c, rows);
        json_object_set_new(c->root, "ride", ride_json(c, lc, rows));
        st = spectrum_figure(c, lc, f, psd, nb);
    }
    if (st == DS_OK) {
        st = bars_figure(c, rows);
    }
    if (st == DS_OK) {
        rp_section_end(c);
    }
    ds_spectral_free(sp);
    free(f);
    free(psd);
    free(rows);
    return st;
}
