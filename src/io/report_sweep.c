/* report_sweep.c: the report's frequency sectors section (sine sweep: band RMS, swept-sine estimate against
 * the analytic response, damper regions and knee crossings per damper).
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

/* ---- sweep sectors ---------------------------------------------------------------------------------- */

static void study_bands(const ds_study_analyses *a, ds_bands *b)
{
    b->n = a->n_bands;
    for (size_t i = 0; i < a->n_bands && i < DS_BANDS_MAX; i++) {
        b->band[i].lo_hz = a->bands[i];
        b->band[i].hi_hz = a->bands[i + 1];
    }
}

/* Mean and mean-removed RMS of x over the samples of each band (those whose instantaneous sweep frequency
 * lies in [lo, hi), as ds_bandrms_time selects them). An asymmetric damper jacks the car: the band's
 * time RMS about zero then mostly measures that static offset, not the vibration, so the report shows the
 * two apart (rms^2 = mean^2 + vibration^2). NaN for a band without samples. */
static void band_mean_vibration(const ds_road *road, double rate, const double x[], size_t n, const ds_bands *bands,
                                double mean[], double vib[])
{
    for (size_t b = 0; b < bands->n; b++) {
        double lo = bands->band[b].lo_hz, hi = bands->band[b].hi_hz, sum = 0.0;
        size_t k = 0;
        for (size_t i = 0; i < n; i++) {
            double f = ds_road_frequency(road, (double)i / rate);
            if (f >= lo && f < hi) {
                sum += x[i];
                k++;
            }
        }
        double m = k > 0 ? sum / (double)k : NAN, ss = 0.0;
        for (size_t i = 0; i < n && k > 0; i++) {
            double f = ds_road_frequency(road, (double)i / rate);
            if (f >= lo && f < hi) {
                ss += (x[i] - m) * (x[i] - m);
            }
        }
        mean[b] = m;
        vib[b] = k > 0 ? sqrt(ss / (double)k) : NAN;
    }
}

ds_status rp_sweep(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_case *lc = ds_study_find_case(s, s->analyses.sweep_case);
    const ds_road *road = &lc->road;
    size_t nd = s->n_dampers;
    ds_bands bands;
    study_bands(&s->analyses, &bands);
    ds_status st = ds_bandrms_check(&bands, lc->sim.rate / 2, road->f0_hz, road->f1_hz, c->err);
    if (st != DS_OK) {
        return st;
    }
    size_t nb = bands.n;
    ds_channels *runs[DS_STUDY_MAX_DAMPERS] = {0};
    /* Responses judged per sector: displacement and acceleration of the body and of the first wheel. */
    const char *resp[4];
    size_t nr = 0;
    double *rms = NULL, *est = NULL, *fbin = NULL, *ana = NULL, *eph = NULL;
    double *bmean = NULL, *bvib = NULL; /* band mean offset and mean-removed RMS, [(r * nd + i) * nb + b] */
    ds_spectral *sp = NULL;
    size_t nbins = 0;
    char vname[64];
    rp_mount_channel(&c->model, 0, "damper_velocity", vname, sizeof vname);
    json_t *o = json_object();
    json_object_set_new(c->root, "sweep", o);
    json_object_set_new(o, "load_case", json_string(lc->name));
    json_t *jb = json_array();
    for (size_t b = 0; b < nb; b++) {
        json_array_append_new(jb, ds_json_array(&bands.band[b].lo_hz, 2));
    }
    json_object_set_new(o, "bands_hz", jb);
    json_object_set_new(o, "estimator", json_string(s->analyses.sweep_welch ? "welch" : "sweep"));
    json_t *md = json_object();
    json_object_set_new(o, "dampers", md);
    const char *est_ch[2] = {NULL, NULL};
    size_t est_coord[2] = {0, c->model.has_tyre ? c->model.wheel_dof[0] : 0};
    char road_name[48];
    snprintf(road_name, sizeof road_name, "%s%sroad", c->model.wheel[0] != NULL ? c->model.wheel[0] : "",
             c->model.wheel[0] != NULL && c->model.wheel[0][0] != '\0' ? "_" : "");
    for (size_t i = 0; i < nd && st == DS_OK; i++) {
        char stage[96];
        snprintf(stage, sizeof stage, "sweep: %s", s->dampers[i].name);
        ds_damper m[DS_MAX_MOUNTS];
        rp_fill_mounts(c, &s->dampers[i].damper, m);
        st = ds_simulate(&c->model, m, c->model.n_mounts, road, &lc->sim, &runs[i], c->err);
        if (st != DS_OK) {
            break;
        }
        ds_channels *ch = runs[i];
        rp_note_velocities(c, ch);
        if (i == 0) {
            /* Body and first-wheel displacement and acceleration; for an anti-phase input on a half car the
             * body is judged by its roll (or pitch) instead of its bounce, which the input leaves at rest. */
            const char *body_d = "body_displacement", *body_a = "body_acceleration";
            if (c->model.dof == 4) {
                int angle = road->anti_phase;
                body_d = angle ? c->model.coord[1] : "bounce_displacement";
                body_a = angle ? (c->model.kind == DS_MODEL_HALF_ROLL ? "roll_acceleration" : "pitch_acceleration")
                               : "bounce_acceleration";
                est_coord[0] = angle ? 1 : 0;
            }
            char wd[48], wa[48];
            snprintf(wd, sizeof wd, "%s_displacement", c->model.has_tyre ? c->model.coord[c->model.wheel_dof[0]] : "");
            snprintf(wa, sizeof wa, "%s_acceleration", c->model.has_tyre ? c->model.coord[c->model.wheel_dof[0]] : "");
            static char wheel_names[2][48];
            snprintf(wheel_names[0], sizeof wheel_names[0], "%s", wd);
            snprintf(wheel_names[1], sizeof wheel_names[1], "%s", wa);
            const char *cand[] = {body_d, body_a, wheel_names[0], wheel_names[1]};
            for (size_t k = 0; k < 4; k++) {
                if (ds_channels_get(ch, cand[k]) != NULL) {
                    resp[nr++] = cand[k];
                }
            }
            if (nr == 0) {
                st = ds_error_set(c->err, DS_EINVAL, "channels", NAN, "no body channel in the run");
                break;
            }
            est_ch[0] = resp[0];
            est_ch[1] = nr > 2 ? resp[2] : NULL;
            rms = malloc(nr * nd * nb * 2 * sizeof *rms);
            bmean = malloc(nr * nd * nb * sizeof *bmean);
            bvib = malloc(nr * nd * nb * sizeof *bvib);
            ds_spectral_options so;
            ds_spectral_options_default(&so);
            so.method = s->analyses.sweep_welch ? DS_SPECTRAL_WELCH : DS_SPECTRAL_SWEEP;
            if (s->analyses.sweep_nfft > 0) {
                so.nfft = s->analyses.sweep_nfft;
            }
            so.rate = ch->rate;
            so.fmin_hz = road->f0_hz;
            so.fmax_hz = road->f1_hz < ch->rate / 2 ? road->f1_hz : ch->rate / 2;
            sp = rms != NULL ? ds_spectral_alloc(ch->n, &so, c->err) : NULL;
            if (rms == NULL || bmean == NULL || bvib == NULL) {
                st = rp_oom(c, "sweep");
                break;
            }
            if (sp == NULL) {
                st = c->err ? c->err->code : DS_ENUMERIC;
                break;
            }
            nbins = ds_spectral_bins(sp);
            fbin = malloc(nbins * sizeof *fbin);
            est = malloc(2 * nd * nbins * sizeof *est);
            ana = malloc(2 * nd * nbins * sizeof *ana);
            eph = malloc(2 * nd * nbins * sizeof *eph); /* body phase: estimate, then analytic */
            if (fbin == NULL || est == NULL || ana == NULL || eph == NULL) {
                st = rp_oom(c, "sweep");
                break;
            }
            st = ds_spectral_frequencies(sp, fbin, nbins, c->err);
            if (st != DS_OK) {
                break;
            }
        }
        json_t *dj = json_object();
        json_object_set_new(md, s->dampers[i].name, dj);
        json_t *tr = json_object(), *srm = json_object(), *jmean = json_object(), *jvib = json_object();
        st = ds_spectral_set_run_input(sp, &c->model, road, ch, road_name, c->err); /* road jumps declared */
        for (size_t r = 0; r < nr && st == DS_OK; r++) {
            double *row = rms + ((r * nd + i) * nb) * 2;
            const double *x = ds_channels_get(ch, resp[r]);
            st = ds_bandrms_time(road, ch->rate, x, ch->n, &bands, row, nb, c->err);
            json_object_set_new(tr, resp[r], ds_json_array(row, nb));
            band_mean_vibration(road, ch->rate, x, ch->n, &bands, bmean + (r * nd + i) * nb, bvib + (r * nd + i) * nb);
            json_object_set_new(jmean, resp[r], ds_json_array(bmean + (r * nd + i) * nb, nb));
            json_object_set_new(jvib, resp[r], ds_json_array(bvib + (r * nd + i) * nb, nb));
        }
        /* Swept-sine estimate (whole-record spectra) of body and wheel displacement against the road,
         * with the analytic response of the linearised curve on the same bins. */
        for (size_t e = 0; e < 2 && st == DS_OK; e++) {
            if (est_ch[e] == NULL) {
                continue;
            }
            double *me = est + (e * nd + i) * nbins;
            st = ds_spectral_estimate_run(sp, &c->model, m, road, ch, est_ch[e], me, e == 0 ? eph + i * nbins : NULL,
                                          NULL, nbins, c->err);
            double *sr = rms + ((e * 2 * nd + i) * nb) * 2 + nb; /* spectral RMS beside the time RMS */
            if (st == DS_OK) {
                st = ds_bandrms_spectral(fbin, me, nbins, &bands, sr, nb, c->err);
            }
            if (st == DS_OK) {
                json_object_set_new(srm, est_ch[e], ds_json_array(sr, nb));
            }
        }
        if (st == DS_OK) {
            ds_frf_point *pts = malloc(nbins * sizeof *pts);
            if (pts == NULL) {
                st = rp_oom(c, "sweep");
                break;
            }
            st = ds_frf_compute(&c->model, m, c->model.n_mounts, road->anti_phase, fbin, nbins, pts, NULL, c->err);
            for (size_t k = 0; k < nbins && st == DS_OK; k++) {
                for (size_t e = 0; e < 2; e++) {
                    size_t q = est_coord[e];
                    ana[(e * nd + i) * nbins + k] = ds_frf_mag(pts[k].q_re[q], pts[k].q_im[q]);
                }
                eph[(nd + i) * nbins + k] = ds_frf_phase_deg(pts[k].q_re[est_coord[0]], pts[k].q_im[est_coord[0]]);
            }
            free(pts);
        }
        json_object_set_new(dj, "time_rms", tr);
        json_object_set_new(dj, "band_mean", jmean);       /* the band's mean offset (jacking) */
        json_object_set_new(dj, "mean_removed_rms", jvib); /* the vibration about that mean */
        json_object_set_new(dj, "spectral_rms", srm);
        if (st == DS_OK) {
            ds_band_regions reg[DS_BANDS_MAX];
            st = ds_bandrms_regions(road, ch->rate, ds_channels_get(ch, vname), ch->n, &s->dampers[i].damper, &bands,
                                    reg, nb, c->err);
            json_t *ja = json_array();
            for (size_t b = 0; b < nb && st == DS_OK; b++) {
                json_t *e = json_object();
                json_object_set_new(e, "samples", json_integer((json_int_t)reg[b].samples));
                for (int r = 0; r < DS_REGION_COUNT; r++) {
                    json_object_set_new(e, ds_region_name((ds_region)r), ds_json_number(reg[b].fraction[r]));
                }
                json_array_append_new(ja, e);
            }
            json_object_set_new(dj, "regions", ja);
        }
        if (st == DS_OK) {
            size_t count = 0;
            double t_leave = NAN;
            st = ds_bandrms_knee_crossings(road, ch->rate, ds_channels_get(ch, vname), ch->n, &s->dampers[i].damper,
                                           NULL, 0, &count, &t_leave, c->err);
            json_object_set_new(dj, "knee_crossings", json_integer((json_int_t)count));
            json_object_set_new(dj, "t_leave_low_speed", ds_json_number(t_leave));
            json_object_set_new(dj, "f_leave_low_speed_hz", ds_json_number(ds_road_frequency(road, t_leave)));
        }
        if (st == DS_OK) {
            json_object_set_new(dj, "summary", ds_json_channel_summary(ch));
            char name[DS_STUDY_NAME_MAX + 16];
            snprintf(name, sizeof name, "sweep_%s.csv", s->dampers[i].name);
            st = rp_write_channels_csv(c, name, ch);
        }
        rp_progress(c, 1, stage);
    }
    if (st == DS_OK) {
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
        /* Table: rows damper x response x quantity (vibration, mean offset, time RMS), columns bands. */
        ds_strbuf_printf(&c->html, "<table><tr><th>damper</th><th>response</th><th>quantity</th>");
        const char *glabels[DS_BANDS_MAX];
        char gtext[DS_BANDS_MAX][32];
        for (size_t b = 0; b < nb; b++) {
            snprintf(gtext[b], sizeof gtext[b], "%g-%g Hz", bands.band[b].lo_hz, bands.band[b].hi_hz);
            glabels[b] = gtext[b];
            ds_strbuf_printf(&c->html, "<th>%s</th>", gtext[b]);
        }
        ds_strbuf_printf(&c->html, "</tr>\n");
        for (size_t i = 0; i < nd; i++) {
            for (size_t r = 0; r < nr; r++) {
                static const char *const qname[3] = {"vibration (mean-removed RMS)", "band mean offset",
                                                     "time RMS (about zero)"};
                const double *qval[3] = {bvib + (r * nd + i) * nb, bmean + (r * nd + i) * nb,
                                         rms + ((r * nd + i) * nb) * 2};
                size_t idx = ds_channels_index(runs[i], resp[r]);
                for (int q = 0; q < 3; q++) {
                    ds_strbuf_printf(&c->html, "<tr><td>");
                    rp_html(&c->html, s->dampers[i].name);
                    ds_strbuf_printf(&c->html, "</td><td>%s [%s]</td><td>%s</td>", resp[r], runs[i]->unit[idx],
                                     qname[q]);
                    for (size_t b = 0; b < nb; b++) {
                        char x[40];
                        ds_strbuf_printf(&c->html, "<td>%s</td>", rp_cell(qval[q][b], x));
                    }
                    ds_strbuf_printf(&c->html, "</tr>\n");
                }
            }
        }
        ds_strbuf_printf(&c->html, "</table>\n");
        /* Spectral RMS table: the RMS of the swept-sine estimate |H| over each sector's bins. */
        rp_para(c, "Spectral RMS per sector: RMS of the swept-sine estimate |H(f)| over the sector's frequency bins, "
                   "per metre of road.");
        ds_strbuf_printf(&c->html, "<table><tr><th>damper</th><th>response (spectral RMS)</th>");
        for (size_t b = 0; b < nb; b++) {
            ds_strbuf_printf(&c->html, "<th>%s</th>", gtext[b]);
        }
        ds_strbuf_printf(&c->html, "</tr>\n");
        for (size_t i = 0; i < nd; i++) {
            for (size_t e = 0; e < 2; e++) {
                if (est_ch[e] == NULL) {
                    continue;
                }
                ds_strbuf_printf(&c->html, "<tr><td>");
                rp_html(&c->html, s->dampers[i].name);
                ds_strbuf_printf(&c->html, "</td><td>|%s / y| [%s/m]</td>", est_ch[e],
                                 c->model.angular[est_coord[e]] ? "rad" : "m");
                const double *sr = rms + ((e * 2 * nd + i) * nb) * 2 + nb;
                for (size_t b = 0; b < nb; b++) {
                    char x[40];
                    ds_strbuf_printf(&c->html, "<td>%s</td>", rp_cell(sr[b], x));
                }
                ds_strbuf_printf(&c->html, "</tr>\n");
            }
        }
        ds_strbuf_printf(&c->html, "</table>\n");
        /* Band RMS bars: one panel per response, sectors on the x axis, one bar per damper. */
        ds_plot_panel p[4];
        ds_plot_bars bars[4];
        double *vals = malloc(4 * nd * nb * sizeof *vals);
        const char *set_labels[DS_STUDY_MAX_DAMPERS];
        char titles[4][96], yl[4][64];
        if (vals == NULL) {
            st = rp_oom(c, "sweep");
        }
        for (size_t i = 0; i < nd; i++) {
            set_labels[i] = s->dampers[i].name;
        }
        for (size_t r = 0; r < nr && st == DS_OK; r++) {
            for (size_t i = 0; i < nd; i++) {
                for (size_t b = 0; b < nb; b++) {
                    vals[(r * nd + i) * nb + b] = bvib[(r * nd + i) * nb + b];
                }
            }
            bars[r] = (ds_plot_bars){nb, glabels, nd, set_labels, vals + r * nd * nb, NULL};
            ds_plot_panel_init(&p[r]);
            size_t idx = ds_channels_index(runs[0], resp[r]);
            snprintf(titles[r], sizeof titles[r], "%s", resp[r]);
            p[r].title = titles[r];
            snprintf(yl[r], sizeof yl[r], "vibration RMS [%s]", runs[0]->unit[idx]);
            p[r].ylabel = yl[r];
            p[r].xlabel = "";
            p[r].bars = &bars[r];
            p[r].legend = r == 0 ? DS_LEGEND_AUTO : DS_LEGEND_NONE;
        }
        if (st == DS_OK) {
            ds_plot_figure fig = {p, nr, 2, FIG_W, 800};
            st = rp_figure(c, "band_rms", &fig,
                           "Vibration per frequency sector (mean-removed RMS of the samples in the sector), one bar "
                           "per damper.");
        }
        if (st == DS_OK) {
            /* The band mean offsets on their own chart: the same panels, the mean instead of the vibration. */
            char mt[4][96], myl[4][64];
            for (size_t r = 0; r < nr; r++) {
                bars[r].value = bmean + r * nd * nb;
                size_t idx = ds_channels_index(runs[0], resp[r]);
                snprintf(mt[r], sizeof mt[r], "%s: band mean offset", resp[r]);
                snprintf(myl[r], sizeof myl[r], "band mean [%s]", runs[0]->unit[idx]);
                p[r].title = mt[r];
                p[r].ylabel = myl[r];
            }
            ds_plot_figure fig = {p, nr, 2, FIG_W, 800};
            st = rp_figure(c, "band_mean", &fig,
                           "Band mean offset per frequency sector (the mean of the samples in the sector), one bar "
                           "per damper: non-zero where a damper's asymmetry jacks the car.");
        }
        if (st == DS_OK) {
            /* CSV: one column per damper x response, one row per sector (lo, hi first). */
            enum { MAXC = 2 + 3 * 4 * DS_STUDY_MAX_DAMPERS };
            const char *header[MAXC];
            const double *cols[MAXC];
            char text[MAXC][DS_STUDY_NAME_MAX + 64];
            double lo[DS_BANDS_MAX], hi[DS_BANDS_MAX];
            for (size_t b = 0; b < nb; b++) {
                lo[b] = bands.band[b].lo_hz;
                hi[b] = bands.band[b].hi_hz;
            }
            header[0] = "band low [Hz]";
            header[1] = "band high [Hz]";
            cols[0] = lo;
            cols[1] = hi;
            size_t k = 2;
            for (size_t i = 0; i < nd; i++) {
                for (size_t r = 0; r < nr; r++, k++) {
                    size_t idx = ds_channels_index(runs[i], resp[r]);
                    snprintf(text[k], sizeof text[k], "%s %s time RMS [%s]", s->dampers[i].name, resp[r],
                             runs[i]->unit[idx]);
                    header[k] = text[k];
                    cols[k] = rms + ((r * nd + i) * nb) * 2;
                    k++;
                    snprintf(text[k], sizeof text[k], "%s %s mean-removed RMS [%s]", s->dampers[i].name, resp[r],
                             runs[i]->unit[idx]);
                    header[k] = text[k];
                    cols[k] = bvib + (r * nd + i) * nb;
                    k++;
                    snprintf(text[k], sizeof text[k], "%s %s band mean [%s]", s->dampers[i].name, resp[r],
                             runs[i]->unit[idx]);
                    header[k] = text[k];
                    cols[k] = bmean + (r * nd + i) * nb;
                }
            }
            st = rp_write_csv(c, "band_rms.csv", header, cols, k, nb);
        }
        free(vals);
        /* Estimated vs analytic Bode magnitude. */
        if (st == DS_OK) {
            ds_plot_series se[3][2 * DS_STUDY_MAX_DAMPERS];
            char lab[DS_STUDY_MAX_DAMPERS][DS_STUDY_NAME_MAX + 24];
            ds_plot_panel q[3];
            char etitle[2][96], eylab[2][96];
            ds_plot_refline edges[DS_BANDS_MAX + 1];
            size_t ne = 0;
            for (size_t b = 0; b <= nb; b++) {
                double e = b < nb ? bands.band[b].lo_hz : bands.band[nb - 1].hi_hz;
                if (e > 0) {
                    edges[ne++] = (ds_plot_refline){1, e, NULL, -1};
                }
            }
            size_t ne_used = 0;
            for (size_t e = 0; e < 2; e++) {
                if (est_ch[e] == NULL) {
                    continue;
                }
                for (size_t i = 0; i < nd; i++) {
                    snprintf(lab[i], sizeof lab[i], "%s (linearised, analytic)", s->dampers[i].name);
                    se[e][2 * i] = (ds_plot_series){s->dampers[i].name, fbin,  est + (e * nd + i) * nbins, nbins,
                                                    DS_PLOT_LINE,       (int)i};
                    se[e][2 * i + 1] = (ds_plot_series){
                        e == 0 ? lab[i] : NULL, fbin, ana + (e * nd + i) * nbins, nbins, DS_PLOT_DASH, (int)i};
                }
                ds_plot_panel_init(&q[ne_used]);
                snprintf(etitle[e], sizeof etitle[e], "%s: swept-sine estimate vs analytic", est_ch[e]);
                snprintf(eylab[e], sizeof eylab[e], "|%s / y| [%s/m]", est_ch[e],
                         c->model.angular[est_coord[e]] ? "rad" : "m");
                q[ne_used].title = etitle[e];
                q[ne_used].xlabel = "frequency f [Hz]";
                q[ne_used].ylabel = eylab[e];
                q[ne_used].logx = 1;
                q[ne_used].logy = 1;
                q[ne_used].series = se[e];
                q[ne_used].n_series = 2 * nd;
                q[ne_used].lines = edges;
                q[ne_used].n_lines = ne;
                q[ne_used].legend = e == 0 ? DS_LEGEND_BOTTOM_LEFT : DS_LEGEND_NONE;
                ne_used++;
            }
            /* Phase of the body estimate against the analytic phase, both unwrapped from the first bin. */
            char ptitle[96];
            for (size_t i = 0; i < nd; i++) {
                for (int w = 0; w < 2; w++) {
                    double *ph = eph + ((size_t)w * nd + i) * nbins;
                    for (size_t k = 1; k < nbins; k++) {
                        while (ph[k] - ph[k - 1] > 180) {
                            ph[k] -= 360;
                        }
                        while (ph[k] - ph[k - 1] < -180) {
                            ph[k] += 360;
                        }
                    }
                }
                se[2][2 * i] = (ds_plot_series){s->dampers[i].name, fbin, eph + i * nbins, nbins, DS_PLOT_LINE, (int)i};
                se[2][2 * i + 1] = (ds_plot_series){NULL, fbin, eph + (nd + i) * nbins, nbins, DS_PLOT_DASH, (int)i};
            }
            ds_plot_panel_init(&q[ne_used]);
            snprintf(ptitle, sizeof ptitle, "%s: phase, estimate vs analytic (unwrapped)", est_ch[0]);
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
            char cap[400];
            snprintf(cap, sizeof cap,
                     "Bode magnitude and phase estimated from the sweep (solid; %s) against the analytic response of "
                     "each curve linearised at v = 0 (dashed); dotted lines are the sector edges. Where they part, "
                     "the curve's non-linearity matters.",
                     s->analyses.sweep_welch ? "Welch H1 = Pxy/Pxx, Hann window, 50 % overlap"
                                             : "ratio of the whole records' spectra");
            ds_plot_figure fig = {q, ne_used, 1, FIG_W, 380 * (int)ne_used + 40};
            st = rp_figure(c, "sweep_bode", &fig, cap);
        }
        if (st == DS_OK) {
            ds_plot_refline edges[DS_BANDS_MAX + 1];
            char elab[DS_BANDS_MAX + 1][24];
            size_t ne = 0;
            for (size_t b = 0; b <= nb; b++) {
                double e = b < nb ? bands.band[b].lo_hz : bands.band[nb - 1].hi_hz;
                double te = ds_road_time_at_frequency(road, e);
                if (isfinite(te)) {
                    snprintf(elab[ne], sizeof elab[ne], "%g Hz", e);
                    edges[ne] = (ds_plot_refline){1, te, elab[ne], -1};
                    ne++;
                }
            }
            st = rp_velocity_figure(c, "sweep_damper_velocity", runs, nd, lc->sim.duration, edges, ne);
        }
        if (st == DS_OK) {
            const char *header[1 + 2 * DS_STUDY_MAX_DAMPERS * 2];
            const double *cols[1 + 2 * DS_STUDY_MAX_DAMPERS * 2];
            char text[2 * DS_STUDY_MAX_DAMPERS * 2][96];
            size_t k = 0;
            header[0] = "frequency [Hz]";
            cols[0] = fbin;
            for (size_t e = 0; e < 2; e++) {
                for (size_t i = 0; i < nd && est_ch[e] != NULL; i++) {
                    snprintf(text[k], sizeof text[k], "%s %s estimate [per m]", s->dampers[i].name, est_ch[e]);
                    header[1 + k] = text[k];
                    cols[1 + k] = est + (e * nd + i) * nbins;
                    k++;
                    snprintf(text[k], sizeof text[k], "%s %s analytic linearised [per m]", s->dampers[i].name,
                             est_ch[e]);
                    header[1 + k] = text[k];
                    cols[1 + k] = ana + (e * nd + i) * nbins;
                    k++;
                }
            }
            st = rp_write_csv(c, "sweep_estimate.csv", header, cols, 1 + k, nbins);
        }
        rp_section_end(c);
    }
    for (size_t i = 0; i < nd; i++) {
        ds_channels_free(runs[i]);
    }
    ds_spectral_free(sp);
    free(rms);
    free(bmean);
    free(bvib);
    free(est);
    free(ana);
    free(eph);
    free(fbin);
    return st;
}
