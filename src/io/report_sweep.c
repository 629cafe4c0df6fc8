/* report_sweep.c: the report's frequency sectors section (sine sweep: band RMS, swept-sine estimate against
 * the analytic response, damper regions and knee crossings per damper). The numbers come from the sweep
 * analysis (sweep.h), the call `dampspec sweep` makes; this file picks the responses, adds the analytic
 * response of each linearised curve and lays out tables, charts and CSV.
 * SPDX-License-Identifier: MIT */
#include <dampspec/sweep.h>

#include "report_impl.h"

/* What the section shows, gathered from one sweep analysis per damper. Band arrays are [r][i][b] (response
 * r, damper i, band b); bin arrays [e][i][k] (estimate e: 0 body, 1 first wheel; bin k). */
typedef struct sweep_view {
    const ds_study_case *lc;
    size_t nd, nb, nbins;
    ds_sweep_result *res[DS_STUDY_MAX_DAMPERS];
    ds_channels *runs[DS_STUDY_MAX_DAMPERS]; /* res[i]->run */
    /* Responses judged per sector: displacement and acceleration of the body and of the first wheel. */
    const char *resp[4];
    size_t nr;
    char wheel_names[2][48];
    const char *est_ch[2];           /* the estimated responses: body and wheel displacement (NULL if absent) */
    size_t est_coord[2];             /* their coordinates, for the analytic response */
    const double *fbin;              /* the estimate's frequencies (res[0]) */
    double *time_rms, *bmean, *bvib; /* [r][i][b] */
    double *spec_rms;                /* [e][i][b] */
    const double *est[2][DS_STUDY_MAX_DAMPERS]; /* estimated |H| of est_ch[e] per damper (owned by res) */
    double *ana;                                /* analytic |H| of the linearised curve [e][i][k] */
    double *eph;                                /* body phase: estimate [i][k], then analytic [nd + i][k] */
    ds_bands bands;
} sweep_view;

static void study_bands(const ds_study_analyses *a, ds_bands *b)
{
    b->n = a->n_bands;
    for (size_t i = 0; i < a->n_bands && i < DS_BANDS_MAX; i++) {
        b->band[i].lo_hz = a->bands[i];
        b->band[i].hi_hz = a->bands[i + 1];
    }
}

/* The candidate responses (body and first-wheel displacement and acceleration); for an anti-phase input on a
 * half car the body is judged by its roll (or pitch) instead of its bounce, which the input leaves at rest. */
static void candidates(const rctx *c, const ds_road *road, sweep_view *v, const char *cand[4])
{
    const ds_model *m = &c->model;
    const char *body_d = "body_displacement", *body_a = "body_acceleration";
    v->est_coord[0] = 0;
    v->est_coord[1] = m->has_tyre ? m->wheel_dof[0] : 0;
    if (m->dof == 4) {
        int angle = road->anti_phase;
        body_d = angle ? m->coord[1] : "bounce_displacement";
        body_a = angle ? (m->kind == DS_MODEL_HALF_ROLL ? "roll_acceleration" : "pitch_acceleration")
                       : "bounce_acceleration";
        v->est_coord[0] = angle ? 1 : 0;
    }
    if (m->kind == DS_MODEL_FULL && (road->excitation == (int)DS_EXCITE_ROLL || road->excitation == (int)DS_EXCITE_WARP)) {
        body_d = "roll"; /* a roll or warp input leaves the bounce of a symmetric car at rest */
        body_a = "roll_acceleration";
        v->est_coord[0] = 2;
    }
    const char *wheel = m->has_tyre ? m->coord[m->wheel_dof[0]] : "";
    snprintf(v->wheel_names[0], sizeof v->wheel_names[0], "%s_displacement", wheel);
    snprintf(v->wheel_names[1], sizeof v->wheel_names[1], "%s_acceleration", wheel);
    cand[0] = body_d;
    cand[1] = body_a;
    cand[2] = v->wheel_names[0];
    cand[3] = v->wheel_names[1];
}

/* The sweep of damper i: the analysis, its results.json entry and its channels CSV. */
static ds_status sweep_damper(rctx *c, sweep_view *v, size_t i, const char *const cand[4], json_t *md)
{
    const ds_study *s = c->s;
    const ds_road *road = &v->lc->road;
    ds_sweep_options so;
    ds_sweep_options_default(&so);
    so.spectral.method = s->analyses.sweep_welch ? DS_SPECTRAL_WELCH : DS_SPECTRAL_SWEEP;
    if (s->analyses.sweep_nfft > 0) {
        so.spectral.nfft = s->analyses.sweep_nfft;
    }
    so.spectral.overlap = s->analyses.sweep_overlap;
    so.spectral.window = (ds_window_kind)s->analyses.sweep_window;
    so.spectral.detrend = (ds_detrend_kind)s->analyses.sweep_detrend;
    so.bands = v->bands;
    so.channels = cand;
    so.n_channels = 4;
    so.skip_absent = 1;
    ds_damper m[DS_MAX_MOUNTS];
    rp_fill_mounts(c, &s->dampers[i].damper, m);
    ds_status st = ds_sweep_run(&c->model, m, c->model.n_mounts, road, &v->lc->sim, &so, &v->res[i], c->err);
    if (st != DS_OK) {
        return st;
    }
    const ds_sweep_result *r = v->res[i];
    v->runs[i] = r->run;
    rp_note_velocities(c, r->run);
    if (i == 0) {
        v->nr = r->n_est;
        for (size_t k = 0; k < r->n_est; k++) {
            v->resp[k] = r->est[k].name; /* owned by damper 0's run, kept to the end */
        }
        if (v->nr == 0) {
            return ds_error_set(c->err, DS_EINVAL, "channels", NAN, "no body channel in the run");
        }
        v->est_ch[0] = v->resp[0];
        v->est_ch[1] = v->nr > 2 ? v->resp[2] : NULL;
        v->nbins = r->n_bins;
        v->fbin = r->f_hz;
        size_t nd = v->nd, nb = v->nb;
        v->time_rms = malloc(v->nr * nd * nb * sizeof(double));
        v->bmean = malloc(v->nr * nd * nb * sizeof(double));
        v->bvib = malloc(v->nr * nd * nb * sizeof(double));
        v->spec_rms = malloc(2 * nd * nb * sizeof(double));
        v->ana = malloc(2 * nd * v->nbins * sizeof(double));
        v->eph = malloc(2 * nd * v->nbins * sizeof(double));
        if (!v->time_rms || !v->bmean || !v->bvib || !v->spec_rms || !v->ana || !v->eph) {
            return rp_oom(c, "sweep");
        }
    }
    if (r->n_est != v->nr || r->n_bins != v->nbins) {
        return ds_error_set(c->err, DS_EINVAL, "channels", NAN, "the sweep runs of the dampers differ in shape");
    }
    int ok = 1;
    json_t *dj = ds_jput(md, s->dampers[i].name, json_object(), &ok);
    json_t *tr = json_object(), *srm = json_object(), *jmean = json_object(), *jvib = json_object();
    size_t nb = v->nb, nd = v->nd;
    for (size_t k = 0; k < v->nr; k++) {
        const ds_sweep_channel *e = &r->est[k];
        size_t at = (k * nd + i) * nb;
        memcpy(v->time_rms + at, e->time_rms, nb * sizeof(double));
        memcpy(v->bmean + at, e->band_mean, nb * sizeof(double));
        memcpy(v->bvib + at, e->mean_removed_rms, nb * sizeof(double));
        ds_jput(tr, v->resp[k], ds_json_array(e->time_rms, nb), &ok);
        ds_jput(jmean, v->resp[k], ds_json_array(e->band_mean, nb), &ok);
        ds_jput(jvib, v->resp[k], ds_json_array(e->mean_removed_rms, nb), &ok);
    }
    for (size_t e = 0; e < 2; e++) {
        if (v->est_ch[e] == NULL) {
            continue;
        }
        const ds_sweep_channel *ec = ds_sweep_find(r, v->est_ch[e]);
        v->est[e][i] = ec->mag;
        memcpy(v->spec_rms + (e * nd + i) * nb, ec->spectral_rms, nb * sizeof(double));
        ds_jput(srm, v->est_ch[e], ds_json_array(ec->spectral_rms, nb), &ok);
        if (e == 0) {
            memcpy(v->eph + i * v->nbins, ec->phase_deg, v->nbins * sizeof(double));
        }
    }
    /* The analytic response of the curve linearised at v = 0, on the estimate's bins. */
    ds_frf_point *pts = malloc(v->nbins * sizeof *pts);
    if (pts == NULL) {
        json_decref(tr);
        json_decref(srm);
        json_decref(jmean);
        json_decref(jvib);
        return rp_oom(c, "sweep");
    }
    ds_model driven = c->model; /* the load case's wheel pattern (road.h excitation) */
    if (st == DS_OK) {
        st = ds_model_excite_road(&driven, road, c->err);
    }
    if (st == DS_OK) {
        st = ds_frf_compute(&driven, m, driven.n_mounts, road->anti_phase, v->fbin, v->nbins, pts, NULL, c->err);
    }
    for (size_t k = 0; k < v->nbins && st == DS_OK; k++) {
        for (size_t e = 0; e < 2; e++) {
            size_t q = v->est_coord[e];
            v->ana[(e * nd + i) * v->nbins + k] = ds_frf_mag(pts[k].q_re[q], pts[k].q_im[q]);
        }
        size_t q0 = v->est_coord[0];
        v->eph[(nd + i) * v->nbins + k] = ds_frf_phase_deg(pts[k].q_re[q0], pts[k].q_im[q0]);
    }
    free(pts);
    ds_jput(dj, "time_rms", tr, &ok);
    ds_jput(dj, "band_mean", jmean, &ok);       /* the band's mean offset (jacking) */
    ds_jput(dj, "mean_removed_rms", jvib, &ok); /* the vibration about that mean */
    ds_jput(dj, "spectral_rms", srm, &ok);
    if (st != DS_OK) {
        return st;
    }
    const ds_sweep_mount *mr = &r->mount[0];
    json_t *ja = ds_jput(dj, "regions", json_array(), &ok);
    for (size_t b = 0; b < nb; b++) {
        json_t *e = ds_jappend(ja, json_object(), &ok);
        ds_jput(e, "samples", json_integer((json_int_t)mr->regions[b].samples), &ok);
        for (int q = 0; q < DS_REGION_COUNT; q++) {
            ds_jput(e, ds_region_name((ds_region)q), ds_json_number(mr->regions[b].fraction[q]), &ok);
        }
    }
    ds_jput(dj, "knee_crossings", json_integer((json_int_t)mr->n_crossings), &ok);
    ds_jput(dj, "t_leave_low_speed", ds_json_number(mr->t_leave), &ok);
    ds_jput(dj, "f_leave_low_speed_hz", ds_json_number(mr->f_leave_hz), &ok);
    ds_jput(dj, "summary", ds_json_channel_summary(r->run), &ok);
    if (!ok) {
        return rp_oom(c, "sweep");
    }
    char name[DS_STUDY_NAME_MAX + 16];
    snprintf(name, sizeof name, "sweep_%s.csv", s->dampers[i].name);
    return rp_write_channels_csv(c, name, r->run);
}

/* The section's opening text and its two tables: vibration / mean / time RMS per sector, spectral RMS. */
/* The head of a sector table: the row labels, then a column group per sector with one column per damper. */
static void sector_table_head(rctx *c, const char *label1, const char *label2, char gtext[][32], size_t nb)
{
    const ds_study *s = c->s;
    const int rows = 2;
    ds_strbuf_printf(&c->html, "<table><tr><th rowspan=\"%d\">%s</th>", rows, label1);
    if (label2 != NULL) {
        ds_strbuf_printf(&c->html, "<th rowspan=\"%d\">%s</th>", rows, label2);
    }
    for (size_t b = 0; b < nb; b++) {
        ds_strbuf_printf(&c->html, "<th colspan=\"%zu\" class=\"group\">%s</th>", s->n_dampers, gtext[b]);
    }
    ds_strbuf_printf(&c->html, "</tr>\n<tr>");
    for (size_t b = 0; b < nb; b++) {
        for (size_t i = 0; i < s->n_dampers; i++) {
            ds_strbuf_printf(&c->html, "<th%s>", i == 0 ? " class=\"group\"" : "");
            rp_html(&c->html, s->dampers[i].name);
            ds_strbuf_printf(&c->html, "</th>");
        }
    }
    ds_strbuf_printf(&c->html, "</tr>\n");
}

static void sweep_tables(rctx *c, const sweep_view *v, char gtext[][32])
{
    const ds_study_case *lc = v->lc;
    const ds_road *road = &lc->road;
    size_t nd = v->nd, nb = v->nb;
    rp_section(c, "sectors", "Frequency sectors (sine sweep)",
               "Per frequency sector of the sweep: the vibration (mean-removed RMS) of each response and, apart, "
               "its band mean offset (an asymmetric damper jacks the car down or up; that static shift is not "
               "vibration). Compare the vibration bars within a sector: a damper that lowers the body bars below "
               "3 Hz controls the body, one that lowers the wheel bars at 8-15 Hz holds the road; the estimated "
               "Bode should sit on the analytic one for linear curves.");
    char t[700];
    snprintf(t, sizeof t,
             "Load case '%s': %s sweep %.3g to %.3g Hz over %.4g s, recorded at %.4g Hz. Time RMS: RMS about "
             "zero of the signal over the part of the sweep whose instantaneous frequency lies in the sector; it "
             "splits into the band mean offset (the mean over those samples) and the vibration (RMS about that "
             "mean): time RMS^2 = mean^2 + vibration^2. Spectral RMS: RMS of the swept-sine estimate |H(f)| over "
             "the sector's bins.",
             lc->name, road->law == DS_SWEEP_LOG ? "log" : "linear", road->f0_hz, road->f1_hz, road->sweep_time,
             lc->sim.rate);
    rp_para(c, t);
    /* Tables with the dampers side by side: a column group per sector, one column per damper in it. */
    for (size_t b = 0; b < nb; b++) {
        snprintf(gtext[b], 32, "%g-%g Hz", v->bands.band[b].lo_hz, v->bands.band[b].hi_hz);
    }
    sector_table_head(c, "response", "quantity", gtext, nb);
    for (size_t r = 0; r < v->nr; r++) {
        static const char *const qname[3] = {"vibration", "mean offset", "time RMS"}; /* defined above */
        size_t idx = ds_channels_index(v->runs[0], v->resp[r]);
        for (int q = 0; q < 3; q++) {
            ds_strbuf_printf(&c->html, "<tr><td>%s [%s]</td><td>%s</td>", v->resp[r], v->runs[0]->unit[idx],
                             qname[q]);
            for (size_t b = 0; b < nb; b++) {
                for (size_t i = 0; i < nd; i++) {
                    const double *qv = q == 0 ? v->bvib : q == 1 ? v->bmean : v->time_rms;
                    char x[40];
                    ds_strbuf_printf(&c->html, "<td%s>%s</td>", i == 0 ? " class=\"group\"" : "",
                                     rp_cell(qv[(r * nd + i) * nb + b], x));
                }
            }
            ds_strbuf_printf(&c->html, "</tr>\n");
        }
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    /* Spectral RMS table: the RMS of the swept-sine estimate |H| over each sector's bins. */
    rp_para(c, "Spectral RMS per sector: RMS of the swept-sine estimate |H(f)| over the sector's frequency bins, "
               "per metre of road.");
    sector_table_head(c, "response (spectral RMS)", NULL, gtext, nb);
    for (size_t e = 0; e < 2; e++) {
        if (v->est_ch[e] == NULL) {
            continue;
        }
        ds_strbuf_printf(&c->html, "<tr><td>|%s / y| [%s/m]</td>", v->est_ch[e],
                         c->model.angular[v->est_coord[e]] ? "rad" : "m");
        for (size_t b = 0; b < nb; b++) {
            for (size_t i = 0; i < nd; i++) {
                char x[40];
                ds_strbuf_printf(&c->html, "<td%s>%s</td>", i == 0 ? " class=\"group\"" : "",
                                 rp_cell(v->spec_rms[(e * nd + i) * nb + b], x));
            }
        }
        ds_strbuf_printf(&c->html, "</tr>\n");
    }
    ds_strbuf_printf(&c->html, "</table>\n");
}

/* Band RMS bars (one panel per response, sectors on the x axis, one bar per damper), the band mean chart
 * and band_rms.csv. */
/* The bar values of response r scaled to its engineering unit (metres as millimetres) into out[nd * nb]. */
static const char *band_values_eng(const sweep_view *v, size_t r, const double *values, double *out)
{
    size_t idx = ds_channels_index(v->runs[0], v->resp[r]);
    const char *unit = v->runs[0]->unit[idx];
    const int mm = strcmp(unit, "m") == 0;
    for (size_t k = 0; k < v->nd * v->nb; k++) {
        out[k] = mm ? 1e3 * values[k] : values[k];
    }
    return mm ? "mm" : unit;
}

static ds_status sweep_band_charts(rctx *c, const sweep_view *v, const char *const glabels[])
{
    const ds_study *s = c->s;
    size_t nd = v->nd, nb = v->nb, nr = v->nr;
    double *eng = malloc(2 * (nr ? nr : 1) * nd * nb * sizeof *eng);
    if (eng == NULL) {
        return rp_oom(c, "sweep");
    }
    double *eng_mean = eng + nr * nd * nb;
    ds_plot_panel p[4];
    ds_plot_bars bars[4];
    const char *set_labels[DS_STUDY_MAX_DAMPERS];
    char titles[4][96], yl[4][64];
    for (size_t i = 0; i < nd; i++) {
        set_labels[i] = s->dampers[i].name;
    }
    for (size_t r = 0; r < nr; r++) {
        const char *unit = band_values_eng(v, r, v->bvib + r * nd * nb, eng + r * nd * nb);
        band_values_eng(v, r, v->bmean + r * nd * nb, eng_mean + r * nd * nb);
        bars[r] = (ds_plot_bars){nb, glabels, nd, set_labels, eng + r * nd * nb, NULL};
        ds_plot_panel_init(&p[r]);
        snprintf(titles[r], sizeof titles[r], "%s", v->resp[r]);
        p[r].title = titles[r];
        snprintf(yl[r], sizeof yl[r], "vibration RMS [%s]", unit);
        p[r].ylabel = yl[r];
        p[r].xlabel = "";
        p[r].bars = &bars[r];
        p[r].legend = r == 0 ? DS_LEGEND_AUTO : DS_LEGEND_NONE;
    }
    ds_plot_figure fig = {p, nr, 2, FIG_W, 800};
    ds_status st = rp_figure(c, "band_rms", &fig,
                             "Vibration per frequency sector (mean-removed RMS of the samples in the sector), one bar "
                             "per damper.");
    if (st != DS_OK) {
        free(eng);
        return st;
    }
    /* The band mean offsets on their own chart: the same panels, the mean instead of the vibration. */
    char mt[4][96], myl[4][64];
    for (size_t r = 0; r < nr; r++) {
        bars[r].value = eng_mean + r * nd * nb;
        snprintf(mt[r], sizeof mt[r], "%s: band mean offset", v->resp[r]);
        snprintf(myl[r], sizeof myl[r], "band mean [%s]", band_values_eng(v, r, v->bmean + r * nd * nb, eng_mean + r * nd * nb));
        p[r].title = mt[r];
        p[r].ylabel = myl[r];
    }
    st = rp_figure(c, "band_mean", &fig,
                   "Band mean offset per frequency sector (the mean of the samples in the sector), one bar "
                   "per damper: non-zero where a damper's asymmetry jacks the car.");
    free(eng);
    if (st != DS_OK) {
        return st;
    }
    /* CSV: one column per damper x response, one row per sector (lo, hi first). */
    enum { MAXC = 2 + 3 * 4 * DS_STUDY_MAX_DAMPERS };
    const char *header[MAXC];
    const double *cols[MAXC];
    char text[MAXC][DS_STUDY_NAME_MAX + 64];
    double lo[DS_BANDS_MAX], hi[DS_BANDS_MAX];
    for (size_t b = 0; b < nb; b++) {
        lo[b] = v->bands.band[b].lo_hz;
        hi[b] = v->bands.band[b].hi_hz;
    }
    header[0] = "band low [Hz]";
    header[1] = "band high [Hz]";
    cols[0] = lo;
    cols[1] = hi;
    size_t k = 2;
    for (size_t i = 0; i < nd; i++) {
        for (size_t r = 0; r < nr; r++) {
            size_t idx = ds_channels_index(v->runs[i], v->resp[r]);
            static const char *const what[3] = {"time RMS", "mean-removed RMS", "band mean"};
            const double *data[3] = {v->time_rms + (r * nd + i) * nb, v->bvib + (r * nd + i) * nb,
                                     v->bmean + (r * nd + i) * nb};
            for (int q = 0; q < 3; q++, k++) {
                snprintf(text[k], sizeof text[k], "%s %s %s [%s]", s->dampers[i].name, v->resp[r], what[q],
                         v->runs[i]->unit[idx]);
                header[k] = text[k];
                cols[k] = data[q];
            }
        }
    }
    return rp_write_csv(c, "band_rms.csv", header, cols, k, nb);
}

/* Unwrap a phase in degrees along the bins, from the first. */
static void unwrap_deg(double *ph, size_t n)
{
    for (size_t k = 1; k < n; k++) {
        while (ph[k] - ph[k - 1] > 180) {
            ph[k] -= 360;
        }
        while (ph[k] - ph[k - 1] < -180) {
            ph[k] += 360;
        }
    }
}

/* Estimated vs analytic Bode magnitude (body, first wheel) and the body's phase. */
static ds_status sweep_bode(rctx *c, sweep_view *v)
{
    const ds_study *s = c->s;
    size_t nd = v->nd, nb = v->nb, nbins = v->nbins;
    ds_plot_series se[3][3 * DS_STUDY_MAX_DAMPERS];
    char lab[DS_STUDY_MAX_DAMPERS][DS_STUDY_NAME_MAX + 24];
    ds_plot_panel q[3];
    char etitle[2][96], eylab[2][96];
    ds_plot_refline edges[DS_BANDS_MAX + 1];
    size_t ne = 0;
    for (size_t b = 0; b <= nb; b++) {
        double e = b < nb ? v->bands.band[b].lo_hz : v->bands.band[nb - 1].hi_hz;
        if (e > 0) {
            edges[ne++] = (ds_plot_refline){1, e, NULL, -1};
        }
    }
    /* A non-linear curve's estimate is noisy (harmonics, the sweep's own transients): its raw estimate is
     * drawn faint and its sixth-octave smoothing on top. */
    double *smooth = malloc(2 * nd * (nbins ? nbins : 1) * sizeof *smooth);
    if (smooth == NULL) {
        return rp_oom(c, "sweep");
    }
    unsigned char faint[2][3 * DS_STUDY_MAX_DAMPERS] = {{0}};
    int any_nonlinear = 0;
    size_t ne_used = 0, ns[2] = {0, 0};
    for (size_t e = 0; e < 2; e++) {
        if (v->est_ch[e] == NULL) {
            continue;
        }
        for (size_t i = 0; i < nd; i++) {
            const int nonlinear = s->dampers[i].damper.kind != DS_DAMPER_LINEAR;
            double *sm = smooth + (e * nd + i) * nbins;
            if (nonlinear && ds_spectral_smooth_octave(v->fbin, v->est[e][i], nbins, 1.0 / 6.0, sm, NULL) != DS_OK) {
                free(smooth);
                return ds_error_set(c->err, DS_ENUMERIC, "sweep", NAN, "sweep: the estimate cannot be smoothed");
            }
            any_nonlinear |= nonlinear;
            snprintf(lab[i], sizeof lab[i], "%s (linearised, analytic)", s->dampers[i].name);
            if (nonlinear) {
                faint[e][ns[e]] = 1;
                se[e][ns[e]++] = (ds_plot_series){NULL, v->fbin, v->est[e][i], nbins, DS_PLOT_LINE, (int)i};
            }
            se[e][ns[e]++] = (ds_plot_series){s->dampers[i].name, v->fbin, nonlinear ? sm : v->est[e][i], nbins,
                                              DS_PLOT_LINE, (int)i};
            se[e][ns[e]++] = (ds_plot_series){e == 0 ? lab[i] : NULL, v->fbin, v->ana + (e * nd + i) * nbins, nbins,
                                              DS_PLOT_DASH, (int)i};
        }
        ds_plot_panel_init(&q[ne_used]);
        snprintf(etitle[e], sizeof etitle[e], "%s: swept-sine estimate vs analytic", v->est_ch[e]);
        snprintf(eylab[e], sizeof eylab[e], "|%s / y| [%s/m]", v->est_ch[e],
                 c->model.angular[v->est_coord[e]] ? "rad" : "m");
        q[ne_used].title = etitle[e];
        q[ne_used].xlabel = "frequency f [Hz]";
        q[ne_used].ylabel = eylab[e];
        q[ne_used].logx = 1;
        q[ne_used].logy = 1;
        q[ne_used].series = se[e];
        q[ne_used].n_series = ns[e];
        q[ne_used].faint = faint[e];
        q[ne_used].lines = edges;
        q[ne_used].n_lines = ne;
        q[ne_used].legend = e == 0 ? DS_LEGEND_BOTTOM_LEFT : DS_LEGEND_NONE;
        ne_used++;
    }
    /* Phase of the body estimate against the analytic phase, both unwrapped from the first bin. */
    char ptitle[96];
    for (size_t i = 0; i < nd; i++) {
        unwrap_deg(v->eph + i * nbins, nbins);
        unwrap_deg(v->eph + (nd + i) * nbins, nbins);
        se[2][2 * i] = (ds_plot_series){s->dampers[i].name, v->fbin, v->eph + i * nbins, nbins, DS_PLOT_LINE, (int)i};
        se[2][2 * i + 1] = (ds_plot_series){NULL, v->fbin, v->eph + (nd + i) * nbins, nbins, DS_PLOT_DASH, (int)i};
    }
    ds_plot_panel_init(&q[ne_used]);
    snprintf(ptitle, sizeof ptitle, "%s: phase, estimate vs analytic (unwrapped)", v->est_ch[0]);
    q[ne_used].title = ptitle;
    q[ne_used].xlabel = "frequency f [Hz]";
    q[ne_used].ylabel = "phase [deg]";
    q[ne_used].logx = 1;
    q[ne_used].series = se[2];
    q[ne_used].n_series = 2 * nd;
    q[ne_used].lines = edges;
    q[ne_used].n_lines = ne;
    q[ne_used].legend = DS_LEGEND_NONE;
    ne_used++;
    static const char *const windows[] = {"Hann", "Hamming", "rectangular"};
    static const char *const detrends[] = {"", ", each segment's mean removed", ", each segment's trend removed"};
    char est[160];
    snprintf(est, sizeof est, "Welch H1 = Pxy/Pxx, %s window, %g %% overlap%s",
             windows[s->analyses.sweep_window % 3], 100.0 * s->analyses.sweep_overlap,
             detrends[s->analyses.sweep_detrend % 3]);
    char cap[700];
    snprintf(cap, sizeof cap,
             "Bode magnitude and phase estimated from the sweep (solid; %s) against the analytic response of "
             "each curve linearised at v = 0 (dashed); dotted lines are the sector edges. Where they part, "
             "the curve's non-linearity matters.%s",
             s->analyses.sweep_welch ? est : "ratio of the whole records' spectra",
             any_nonlinear ? " Non-linear curves: the raw estimate faint, its sixth-octave smoothing (power mean over "
                             "f / 2^(1/12) .. f 2^(1/12)) solid on top."
                           : "");
    ds_plot_figure fig = {q, ne_used, 1, FIG_W, 380 * (int)ne_used + 40};
    ds_status st = rp_figure(c, "sweep_bode", &fig, cap);
    free(smooth);
    return st;
}

/* The damper velocity over the sweep with the sector edges in time, and sweep_estimate.csv. */
static ds_status sweep_velocity_and_estimate(rctx *c, const sweep_view *v)
{
    const ds_study *s = c->s;
    const ds_road *road = &v->lc->road;
    size_t nd = v->nd, nb = v->nb;
    ds_plot_refline edges[DS_BANDS_MAX + 1];
    char elab[DS_BANDS_MAX + 1][24];
    size_t ne = 0;
    for (size_t b = 0; b <= nb; b++) {
        double e = b < nb ? v->bands.band[b].lo_hz : v->bands.band[nb - 1].hi_hz;
        double te = ds_road_time_at_frequency(road, e);
        if (isfinite(te)) {
            snprintf(elab[ne], sizeof elab[ne], "%g Hz", e);
            edges[ne] = (ds_plot_refline){1, te, elab[ne], -1};
            ne++;
        }
    }
    ds_channels *runs[DS_STUDY_MAX_DAMPERS];
    memcpy(runs, v->runs, sizeof runs);
    ds_status st = rp_velocity_figure(c, "sweep_damper_velocity", runs, nd, v->lc->sim.duration, edges, ne);
    if (st != DS_OK) {
        return st;
    }
    const char *header[1 + 2 * DS_STUDY_MAX_DAMPERS * 2];
    const double *cols[1 + 2 * DS_STUDY_MAX_DAMPERS * 2];
    char text[2 * DS_STUDY_MAX_DAMPERS * 2][96];
    size_t k = 0;
    header[0] = "frequency [Hz]";
    cols[0] = v->fbin;
    for (size_t e = 0; e < 2; e++) {
        for (size_t i = 0; i < nd && v->est_ch[e] != NULL; i++) {
            snprintf(text[k], sizeof text[k], "%s %s estimate [per m]", s->dampers[i].name, v->est_ch[e]);
            header[1 + k] = text[k];
            cols[1 + k] = v->est[e][i];
            k++;
            snprintf(text[k], sizeof text[k], "%s %s analytic linearised [per m]", s->dampers[i].name, v->est_ch[e]);
            header[1 + k] = text[k];
            cols[1 + k] = v->ana + (e * nd + i) * v->nbins;
            k++;
        }
    }
    return rp_write_csv(c, "sweep_estimate.csv", header, cols, 1 + k, v->nbins);
}

ds_status rp_sweep(rctx *c)
{
    const ds_study *s = c->s;
    sweep_view *v = calloc(1, sizeof *v);
    if (v == NULL) {
        return rp_oom(c, "sweep");
    }
    v->lc = ds_study_find_case(s, s->analyses.sweep_case);
    const ds_road *road = &v->lc->road;
    v->nd = s->n_dampers;
    study_bands(&s->analyses, &v->bands);
    v->nb = v->bands.n;
    ds_status st = ds_bandrms_check(&v->bands, v->lc->sim.rate / 2, road->f0_hz, road->f1_hz, c->err);
    int ok = 1;
    json_t *o = ds_jput(c->root, "sweep", json_object(), &ok);
    ds_jput(o, "load_case", json_string(v->lc->name), &ok);
    json_t *jb = ds_jput(o, "bands_hz", json_array(), &ok);
    for (size_t b = 0; b < v->nb; b++) {
        ds_jappend(jb, ds_json_array(&v->bands.band[b].lo_hz, 2), &ok);
    }
    ds_jput(o, "estimator", json_string(s->analyses.sweep_welch ? "welch" : "sweep"), &ok);
    if (s->analyses.sweep_welch) {
        static const char *const windows[] = {"hann", "hamming", "rect"};
        static const char *const detrends[] = {"none", "mean", "linear"};
        ds_jput(o, "window", json_string(windows[s->analyses.sweep_window % 3]), &ok);
        ds_jput(o, "overlap", ds_json_number(s->analyses.sweep_overlap), &ok);
        ds_jput(o, "detrend", json_string(detrends[s->analyses.sweep_detrend % 3]), &ok);
    }
    json_t *md = ds_jput(o, "dampers", json_object(), &ok);
    if (st == DS_OK && !ok) {
        st = rp_oom(c, "sweep");
    }
    const char *cand[4];
    candidates(c, road, v, cand);
    for (size_t i = 0; i < v->nd && st == DS_OK; i++) {
        char stage[96];
        snprintf(stage, sizeof stage, "sweep: %s", s->dampers[i].name);
        st = sweep_damper(c, v, i, cand, md);
        if (st == DS_OK) {
            rp_progress(c, 1, stage);
        }
    }
    if (st == DS_OK) {
        char gtext[DS_BANDS_MAX][32];
        const char *glabels[DS_BANDS_MAX];
        sweep_tables(c, v, gtext);
        for (size_t b = 0; b < v->nb; b++) {
            glabels[b] = gtext[b];
        }
        st = sweep_band_charts(c, v, glabels);
        if (st == DS_OK) {
            st = sweep_bode(c, v);
        }
        if (st == DS_OK) {
            st = sweep_velocity_and_estimate(c, v);
        }
        rp_section_end(c);
    }
    for (size_t i = 0; i < v->nd; i++) {
        ds_sweep_result_free(v->res[i]);
    }
    free(v->time_rms);
    free(v->bmean);
    free(v->bvib);
    free(v->spec_rms);
    free(v->ana);
    free(v->eph);
    free(v);
    return st;
}
