/* report_match.c: the report's response matching section (the reference car's response kept as the sprung
 * mass changes).
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

/* ---- matching ---------------------------------------------------------------------------------------- */

ds_status rp_match(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_analyses *a = &s->analyses;
    const ds_study_damper *sd = ds_study_find_damper(s, a->match_damper);
    size_t n = a->n_ratios;
    ds_match_result *res = calloc(n, sizeof *res);
    int *reached = calloc(n, sizeof *reached);
    char(*why)[256] = calloc(n, sizeof *why);
    double *col = calloc(8 * n, sizeof *col);
    if (res == NULL || reached == NULL || why == NULL || col == NULL) {
        free(res);
        free(reached);
        free(why);
        free(col);
        return rp_oom(c, "match");
    }
    ds_match_options mo;
    ds_match_options_default(&mo);
    mo.method = a->match_1dof ? DS_MATCH_1DOF : DS_MATCH_2DOF;
    const ds_study_case *step = s->analyses.step ? ds_study_find_case(s, s->analyses.step_case) : NULL;
    for (size_t i = 0; i < s->n_cases && step == NULL; i++) {
        if (s->cases[i].road.kind == DS_ROAD_STEP) {
            step = &s->cases[i];
        }
    }
    ds_status st = DS_OK;
    json_t *o = json_object();
    json_object_set_new(c->root, "match", o);
    json_object_set_new(o, "damper", json_string(sd->name));
    json_object_set_new(o, "method", json_string(ds_match_method_name(mo.method)));
    json_t *jp = json_array();
    json_object_set_new(o, "points", jp);
    ds_channels *runs[DS_STUDY_MAX_RATIOS] = {0};
    for (size_t i = 0; i < n && st == DS_OK; i++) {
        ds_vehicle target;
        ds_error e;
        ds_error_clear(&e);
        st = ds_match_scale_mass(&s->vehicle, a->ratios[i], &target, c->err);
        if (st != DS_OK) {
            break;
        }
        ds_status ms = ds_match_compute(&s->vehicle, &sd->damper, &target, &mo, &res[i], &e);
        json_t *pj = json_object();
        json_object_set_new(pj, "mass_ratio", ds_json_number(a->ratios[i]));
        if (ms == DS_OK || ms == DS_EUNREACHABLE) {
            reached[i] = ms == DS_OK;
            if (ms != DS_OK) {
                snprintf(why[i], sizeof why[i], "%s", e.msg);
                json_object_set_new(pj, "unreachable", json_string(e.msg));
            }
            const ds_match_result *m = &res[i];
            double sprung = NAN;
            ds_vehicle_get(&m->vehicle, ds_match_mass_name(m->vehicle.kind), &sprung, NULL);
            json_object_set_new(pj, "reached", json_boolean(reached[i]));
            json_object_set_new(pj, "sprung_mass", ds_json_number(sprung));
            json_object_set_new(pj, "k_new", ds_json_number(m->k_new));
            json_object_set_new(pj, "c_new", ds_json_number(m->c_new));
            json_object_set_new(pj, "spring_gain", ds_json_number(m->spring_gain));
            json_object_set_new(pj, "gain", ds_json_number(m->gain));
            json_object_set_new(pj, "residual", ds_json_number(m->residual));
            json_object_set_new(pj, "iterations", json_integer((json_int_t)m->iterations));
            json_object_set_new(pj, "wheel_domega_n", ds_json_number(m->wheel_domega_n));
            json_object_set_new(pj, "wheel_dzeta", ds_json_number(m->wheel_dzeta));
            const ds_mode *body = ds_modes_find(&m->new_modes, m->body_label);
            const ds_mode *wr = m->wheel_label ? ds_modes_find(&m->reference_modes, m->wheel_label) : NULL;
            const ds_mode *wn = m->wheel_label ? ds_modes_find(&m->new_modes, m->wheel_label) : NULL;
            json_object_set_new(pj, "body_f_n", ds_json_number(body ? body->f_n : NAN));
            json_object_set_new(pj, "body_zeta", ds_json_number(body ? body->zeta : NAN));
            col[0 * n + i] = a->ratios[i];
            col[1 * n + i] = m->k_new;
            col[2 * n + i] = m->c_new;
            col[3 * n + i] = body ? body->zeta : NAN;
            col[4 * n + i] = wr ? wr->zeta : NAN;
            col[5 * n + i] = wn ? wn->zeta : NAN;
            col[6 * n + i] = NAN;
            col[7 * n + i] = NAN;
            if (step != NULL && reached[i]) {
                ds_match_verification ver;
                st = ds_match_verify(m, &step->road, &step->sim, &ver, c->err);
                if (st == DS_OK) {
                    json_t *vj = json_object();
                    json_object_set_new(vj, "load_case", json_string(step->name));
                    json_object_set_new(vj, "body_rms_rel", ds_json_number(ver.body.rms_rel));
                    json_object_set_new(vj, "body_peak_rel", ds_json_number(ver.body.peak_rel));
                    json_object_set_new(vj, "wheel_rms_rel", ds_json_number(ver.has_wheel ? ver.wheel.rms_rel : NAN));
                    json_object_set_new(pj, "verification", vj);
                    col[6 * n + i] = ver.body.rms_rel;
                    col[7 * n + i] = ver.has_wheel ? ver.wheel.rms_rel : NAN;
                    ds_damper dm[DS_MAX_MOUNTS];
                    ds_model nm;
                    rp_fill_mounts(c, &m->damper, dm);
                    st = ds_model_build(&nm, &m->vehicle, c->err);
                    if (st == DS_OK) {
                        st = ds_simulate(&nm, dm, nm.n_mounts, &step->road, &step->sim, &runs[i], c->err);
                    }
                }
            }
        } else {
            st = ms;
            if (c->err != NULL) {
                *c->err = e;
            }
        }
        json_array_append_new(jp, pj);
    }
    if (st == DS_OK) {
        char read[400];
        snprintf(read, sizeof read,
                 "Spring rate and damping that give a car of another sprung mass the same body pole as the "
                 "reference (damper '%s', %s method, thesis eq. 3.9 scaling every slope): the body lines "
                 "should coincide; what is left over shows in the wheel-hop damping.",
                 sd->name, ds_match_method_name(mo.method));
        rp_section(c, "match", "Response matching", read);
        ds_strbuf_printf(&c->html,
                         "<table><tr><th>m_s' / m_s</th><th>k' [N/m]</th><th>c' [N s/m]</th><th>gain [-]</th>"
                         "<th>body zeta</th><th>wheel-hop zeta ref / new</th><th>body RMS diff (step) [-]</th>"
                         "<th>wheel RMS diff (step) [-]</th></tr>\n");
        for (size_t i = 0; i < n; i++) {
            char t[9][40]; /* one buffer per cell: a shared one would print its last value twice */
            ds_strbuf_printf(&c->html,
                             "<tr><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s / %s</td>"
                             "<td>%s</td><td>%s</td></tr>\n",
                             rp_cell(col[i], t[0]), rp_cell(col[n + i], t[1]), rp_cell(col[2 * n + i], t[2]),
                             rp_cell(res[i].gain, t[3]), rp_cell(col[3 * n + i], t[4]), rp_cell(col[4 * n + i], t[5]),
                             rp_cell(col[5 * n + i], t[6]), rp_cell(col[6 * n + i], t[7]),
                             rp_cell(col[7 * n + i], t[8]));
            if (!reached[i]) {
                rp_para(c, why[i]);
            }
        }
        ds_strbuf_printf(&c->html, "</table>\n");
        ds_plot_series s1 = {"k' (matched)", col, col + n, n, DS_PLOT_LINE_MARKERS, 0};
        ds_plot_series s2 = {"c' (matched)", col, col + 2 * n, n, DS_PLOT_LINE_MARKERS, 1};
        ds_plot_series s3[3] = {{"body (kept)", col, col + 3 * n, n, DS_PLOT_LINE_MARKERS, 0},
                                {"wheel hop, reference car", col, col + 4 * n, n, DS_PLOT_DASH, 7},
                                {"wheel hop, matched car", col, col + 5 * n, n, DS_PLOT_LINE_MARKERS, 2}};
        ds_plot_panel p[5];
        for (int k = 0; k < 3; k++) {
            ds_plot_panel_init(&p[k]);
            p[k].xlabel = "sprung mass ratio m_s' / m_s [-]";
        }
        p[0].title = "Matched spring rate";
        p[0].ylabel = "k' [N/m]";
        p[0].series = &s1;
        p[0].n_series = 1;
        p[0].legend = DS_LEGEND_TOP_LEFT;
        p[1].title = "Matched damping (linearised)";
        p[1].ylabel = "c' [N s/m]";
        p[1].series = &s2;
        p[1].n_series = 1;
        p[1].legend = DS_LEGEND_TOP_LEFT;
        p[2].title = "Damping ratios";
        p[2].ylabel = "zeta [-]";
        p[2].series = s3;
        p[2].n_series = 3;
        size_t np = 3;
        /* Step responses of the matched cars (thesis Fig. 4.10): body lines coincide, wheels differ. */
        ds_plot_series bs[DS_STUDY_MAX_RATIOS], ws[DS_STUDY_MAX_RATIOS];
        double *mm[DS_STUDY_MAX_RATIOS][2] = {{NULL}}; /* displacements in mm, for the plot */
        int oom = 0;
        char lab[DS_STUDY_MAX_RATIOS][32];
        size_t nruns = 0;
        for (size_t i = 0; i < n; i++) {
            if (runs[i] == NULL) {
                continue;
            }
            snprintf(lab[i], sizeof lab[i], "%.3g m_s", a->ratios[i]);
            const char *b = ds_channels_get(runs[i], "body_displacement") ? "body_displacement" : "bounce_displacement";
            const char *w =
                ds_channels_get(runs[i], "wheel_displacement") ? "wheel_displacement" : "left_wheel_displacement";
            bs[nruns] = (ds_plot_series){
                lab[i],    ds_channels_get(runs[i], "time"), ds_channels_get(runs[i], b), runs[i]->n, DS_PLOT_LINE,
                (int)nruns};
            ws[nruns] = (ds_plot_series){
                lab[i],    ds_channels_get(runs[i], "time"), ds_channels_get(runs[i], w), runs[i]->n, DS_PLOT_LINE,
                (int)nruns};
            if (ws[nruns].y == NULL) {
                ws[nruns].n = 0;
                ws[nruns].x = ws[nruns].y = bs[nruns].y;
            }
            for (int q = 0; q < 2; q++) {
                ds_plot_series *se = q ? &ws[nruns] : &bs[nruns];
                mm[nruns][q] = se->n > 0 && se->y != NULL ? malloc(se->n * sizeof(double)) : NULL;
                for (size_t k = 0; mm[nruns][q] != NULL && k < se->n; k++) {
                    mm[nruns][q][k] = 1e3 * se->y[k];
                }
                if (mm[nruns][q] != NULL) {
                    se->y = mm[nruns][q];
                } else if (se->n > 0) {
                    oom = 1;
                }
            }
            nruns++;
        }
        if (nruns > 0) {
            ds_plot_panel_init(&p[3]);
            ds_plot_panel_init(&p[4]);
            p[3].title = "Body displacement of the matched cars (step)";
            p[3].xlabel = "time t [s]";
            p[3].ylabel = "body displacement x_s [mm]";
            p[3].series = bs;
            p[3].n_series = nruns;
            p[3].xmax = step->sim.duration < 2 ? step->sim.duration : 2;
            p[3].legend = DS_LEGEND_BOTTOM_RIGHT;
            p[4].title = "Wheel displacement of the matched cars (step)";
            p[4].xlabel = "time t [s]";
            p[4].ylabel = "wheel displacement x_u [mm]";
            p[4].series = ws;
            p[4].n_series = nruns;
            p[4].xmax = step->sim.duration < 2 ? step->sim.duration : 1;
            p[4].legend = DS_LEGEND_NONE;
            np = 5;
        }
        ds_plot_figure fig = {p, np, 2, FIG_W, np > 3 ? 1000 : 680};
        st = oom ? rp_oom(c, "match")
                 : rp_figure(c, "matching", &fig,
                             "Matched spring rate and damping against the sprung-mass ratio, the damping ratios they "
                             "give, and the step responses of the matched cars.");
        for (size_t i = 0; i < nruns; i++) {
            free(mm[i][0]);
            free(mm[i][1]);
        }
        if (st == DS_OK) {
            static const char *const header[] = {"mass ratio [-]",
                                                 "k_new [N/m]",
                                                 "c_new [N s/m]",
                                                 "body zeta [-]",
                                                 "wheel hop zeta reference [-]",
                                                 "wheel hop zeta matched [-]",
                                                 "body displacement RMS diff / RMS (step) [-]",
                                                 "wheel displacement RMS diff / RMS (step) [-]"};
            const double *cp[8] = {col,         col + n,     col + 2 * n, col + 3 * n,
                                   col + 4 * n, col + 5 * n, col + 6 * n, col + 7 * n};
            st = rp_write_csv(c, "matching.csv", header, cp, 8, n);
        }
        rp_section_end(c);
    }
    for (size_t i = 0; i < n; i++) {
        ds_channels_free(runs[i]);
    }
    free(res);
    free(reached);
    free(why);
    free(col);
    rp_progress(c, (double)n, "match");
    return st;
}
