/* report_modes.c: the report's Modes section (natural frequency and damping ratio of each mode, each damper
 * linearised at v = 0, and beside it the effective damping ratio at the damper velocity the study's sweep
 * drives each resonance to: the pole pair of the quasi-linear response's peak, equiv.h).
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

#include <dampspec/equiv.h>

/* When every damper has the same slope at v = 0 the linear analyses cannot tell them apart: say so. */
void rp_same_linearisation_note(rctx *c)
{
    const ds_study *s = c->s;
    if (s->n_dampers < 2) {
        return;
    }
    double c0 = ds_damper_linearised(&s->dampers[0].damper);
    for (size_t i = 1; i < s->n_dampers; i++) {
        if (fabs(ds_damper_linearised(&s->dampers[i].damper) - c0) > 1e-9 * fabs(c0)) {
            return;
        }
    }
    char t[300];
    snprintf(t, sizeof t,
             "All %zu dampers have the same slope at v = 0 (%.6g N s/m), so their linearised modes and analytic "
             "responses coincide: the curves differ only in the time runs (step, sweep) below.",
             s->n_dampers, c0);
    rp_para(c, t);
}

/* ---- modes ---------------------------------------------------------------------------------------- */

/* The road under which the effective zeta is read: the study's first sweep load case, else a constant-velocity
 * 0.3 m/s sweep (the thesis's, and what `dampspec modes` uses). *name is the case's name or NULL. */
static ds_road_law effective_law(const ds_study *s, const char **name)
{
    ds_road_law law = {DS_AMPLITUDE_VELOCITY, 0.3, 0};
    *name = NULL;
    for (size_t k = 0; k < s->n_cases; k++) {
        if (s->cases[k].road.kind == DS_ROAD_SWEEP && ds_road_law_from_sweep(&law, &s->cases[k].road, NULL) == DS_OK) {
            *name = s->cases[k].name;
            break;
        }
    }
    return law;
}

/* zeta_eq[k] for each mode of m (NaN where the road drives no resonance of it): body and wheel hop under the
 * law, and for cars with two or more wheels also under the anti-phase law (roll or pitch, tramp). */
static ds_status effective_zetas(const rctx *c, const ds_damper dampers[], const ds_modes *m, ds_road_law law,
                                 double zeta_eq[])
{
    for (size_t k = 0; k < m->n; k++) {
        zeta_eq[k] = NAN;
    }
    const int phases = c->model.n_wheels > 1 ? 2 : 1;
    for (int ap = 0; ap < phases; ap++) {
        law.anti_phase = ap ? !law.anti_phase : law.anti_phase;
        for (int w = 0; w < (c->model.has_tyre ? 2 : 1); w++) {
            ds_equiv_zeta ez;
            ds_status st = ds_equiv_zeta_compute(&c->model, dampers, c->model.n_mounts, &law, (ds_equiv_resonance)w, &ez,
                                                 c->err);
            if (st == DS_ENUMERIC) {
                ds_error_clear(c->err);
                continue; /* over-damped or no peak: that row keeps "-" */
            }
            if (st != DS_OK) {
                return st; /* out of memory and the like: reported, not shown as "-" */
            }
            for (size_t k = 0; k < m->n; k++) {
                if (m->mode[k].label != NULL && strcmp(m->mode[k].label, ez.mode.label) == 0) {
                    zeta_eq[k] = ez.zeta;
                }
            }
        }
    }
    return DS_OK;
}

ds_status rp_modes(rctx *c)
{
    const ds_study *s = c->s;
    json_t *o = json_object();
    json_object_set_new(c->root, "modes", o);
    rp_section(c, "modes", "Modes",
               "Natural frequency and damping ratio of each mode with each damper linearised at v = 0: the body "
               "mode near 1 Hz sets ride, the wheel-hop mode near 10 Hz sets road holding; zeta near 0.3 is "
               "well damped, below 0.2 the mode rings.");
    ds_strbuf_printf(&c->html, "<table><tr><th>damper</th><th>mode</th><th>f_n [Hz]</th><th>zeta [-]</th>"
                               "<th>omega_n [rad/s]</th><th>pole [rad/s]</th><th>zeta_eq [-]</th></tr>\n");
    const char *law_case = NULL;
    const ds_road_law law = effective_law(s, &law_case);
    json_t *eo = json_object();
    json_object_set_new(c->root, "modes_effective", eo);
    json_object_set_new(eo, "load_case", law_case ? json_string(law_case) : json_null());
    json_object_set_new(eo, "law", json_string(law.law == DS_AMPLITUDE_VELOCITY ? "velocity" : "amplitude"));
    json_object_set_new(eo, law.law == DS_AMPLITUDE_VELOCITY ? "velocity" : "amplitude", ds_json_number(law.amplitude));
    json_t *ez_dampers = json_object();
    json_object_set_new(eo, "zeta_eq", ez_dampers);
    ds_modes *all = malloc(s->n_dampers * sizeof *all);
    if (all == NULL) {
        return rp_oom(c, "modes");
    }
    ds_status st = DS_OK;
    double rmax = 1;
    for (size_t i = 0; i < s->n_dampers && st == DS_OK; i++) {
        ds_damper m[DS_MAX_MOUNTS];
        rp_fill_mounts(c, &s->dampers[i].damper, m);
        st = ds_modes_compute(&c->model, m, c->model.n_mounts, &all[i], c->err);
        if (st != DS_OK) {
            break;
        }
        json_object_set_new(o, s->dampers[i].name, ds_json_modes(&c->model, &all[i]));
        double zeta_eq[DS_MAX_STATE];
        st = effective_zetas(c, m, &all[i], law, zeta_eq);
        if (st != DS_OK) {
            break;
        }
        json_t *ez = json_object();
        json_object_set_new(ez_dampers, s->dampers[i].name, ez);
        for (size_t k = 0; k < all[i].n; k++) {
            const ds_mode *md = &all[i].mode[k];
            char a[40], b[40], w[40], re[40], im[40], ze[40];
            if (!isnan(zeta_eq[k])) {
                json_object_set_new(ez, md->label, ds_json_number(zeta_eq[k]));
            }
            ds_strbuf_printf(&c->html, "<tr><td>");
            rp_html(&c->html, s->dampers[i].name);
            ds_strbuf_printf(&c->html,
                             "</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s %s %si</td><td>%s</td></tr>\n",
                             md->label, rp_cell(md->f_n, a), rp_cell(md->zeta, b), rp_cell(md->omega_n, w),
                             rp_cell(md->re, re), md->im < 0 ? "-" : "&plusmn;", rp_cell(fabs(md->im), im),
                             isnan(zeta_eq[k]) ? "-" : rp_cell(zeta_eq[k], ze));
            if (md->omega_n > rmax) {
                rmax = md->omega_n;
            }
        }
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    if (st != DS_OK) {
        free(all);
        return st;
    }
    rp_same_linearisation_note(c);
    {
        char t[600];
        if (law_case != NULL) {
            snprintf(t, sizeof t,
                     "zeta_eq is the effective damping ratio of the body and wheel-hop resonances under the load case "
                     "'%s' (a sweep at constant %s %g %s): each damper replaced by its harmonic equivalent at the damper "
                     "velocity amplitude that the self-consistent (quasi-linear) response reaches at the resonance "
                     "peak, read as that car's pole pair. A linear curve's zeta_eq is its zeta; a knee curve driven "
                     "beyond its knees is damped less than its slope at v = 0 says. '-': that road drives no "
                     "resonance of the mode.",
                     law_case, law.law == DS_AMPLITUDE_VELOCITY ? "velocity" : "amplitude", law.amplitude,
                     law.law == DS_AMPLITUDE_VELOCITY ? "m/s" : "m");
        } else {
            snprintf(t, sizeof t,
                     "zeta_eq is the effective damping ratio of the body and wheel-hop resonances under a sweep at "
                     "constant velocity 0.3 m/s (the study has no sweep load case): each damper replaced by its "
                     "harmonic equivalent at the damper velocity amplitude that the self-consistent (quasi-linear) "
                     "response reaches at the resonance peak, read as that car's pole pair. '-': that road drives no "
                     "resonance of the mode.");
        }
        rp_para(c, t);
    }
    if (all[0].linearised) {
        rp_para(c, "Non-linear curves enter through their slope at v = 0 (the mean of the two slopes where v = 0 is "
                   "a breakpoint, as for asymmetric curves).");
    }
    /* Pole map: each pair at re +- i im; rays of constant zeta at angle acos(zeta) from the negative real axis. */
    enum { NZ = 5 };
    static const double zetas[NZ] = {0.1, 0.2, 0.3, 0.5, 0.7};
    double px[DS_STUDY_MAX_DAMPERS][2 * DS_MAX_STATE], py[DS_STUDY_MAX_DAMPERS][2 * DS_MAX_STATE];
    double rx[NZ][3], ry[NZ][3];
    char ztext[NZ][24];
    ds_plot_series series[DS_STUDY_MAX_DAMPERS + NZ];
    ds_plot_note notes[NZ];
    size_t ns = 0;
    double r = 1.08 * rmax;
    for (size_t z = 0; z < NZ; z++) {
        double re = -zetas[z] * r, im = sqrt(1 - zetas[z] * zetas[z]) * r;
        rx[z][0] = re;
        ry[z][0] = im;
        rx[z][1] = 0;
        ry[z][1] = 0;
        rx[z][2] = re;
        ry[z][2] = -im;
        series[ns++] = (ds_plot_series){z == 0 ? "constant zeta" : NULL, rx[z], ry[z], 3, DS_PLOT_DASH, 7};
        snprintf(ztext[z], sizeof ztext[z], "zeta %.1f", zetas[z]);
        notes[z] = (ds_plot_note){re, im * 0.97, ztext[z], 1.0};
    }
    for (size_t i = 0; i < s->n_dampers; i++) {
        size_t n = 0;
        for (size_t k = 0; k < all[i].n; k++) {
            px[i][n] = all[i].mode[k].re;
            py[i][n++] = all[i].mode[k].im;
            if (all[i].mode[k].oscillatory) {
                px[i][n] = all[i].mode[k].re;
                py[i][n++] = -all[i].mode[k].im;
            }
        }
        series[ns++] = (ds_plot_series){s->dampers[i].name, px[i], py[i], n, DS_PLOT_MARKERS, (int)i};
    }
    ds_plot_panel p;
    ds_plot_panel_init(&p);
    p.title = "Poles in the s-plane (dampers linearised at v = 0)";
    p.xlabel = "Re p [rad/s]";
    p.ylabel = "Im p [rad/s]";
    p.series = series;
    p.n_series = ns;
    p.notes = notes;
    p.n_notes = NZ;
    p.xmax = 0.02 * r;
    p.legend = DS_LEGEND_BOTTOM_LEFT;
    ds_plot_figure fig = {&p, 1, 1, 1000, 760};
    st = rp_figure(c, "pole_map", &fig,
                   "Pole map: poles further left decay faster; the closer a pole lies to the imaginary axis "
                   "(small zeta), the longer that mode rings.");
    /* CSV table of every mode. */
    if (st == DS_OK) {
        size_t rows = 0;
        for (size_t i = 0; i < s->n_dampers; i++) {
            rows += all[i].n;
        }
        double *cols = malloc(6 * (rows ? rows : 1) * sizeof *cols);
        const char **labels = malloc(2 * (rows ? rows : 1) * sizeof *labels);
        if (cols == NULL || labels == NULL) {
            free(cols);
            free(labels);
            free(all);
            return rp_oom(c, "modes");
        }
        size_t r0 = 0;
        for (size_t i = 0; i < s->n_dampers; i++) {
            for (size_t k = 0; k < all[i].n; k++, r0++) {
                labels[2 * r0] = s->dampers[i].name;
                labels[2 * r0 + 1] = all[i].mode[k].label;
                cols[0 * rows + r0] = (double)i;
                cols[1 * rows + r0] = all[i].mode[k].f_n;
                cols[2 * rows + r0] = all[i].mode[k].zeta;
                cols[3 * rows + r0] = all[i].mode[k].omega_n;
                cols[4 * rows + r0] = all[i].mode[k].re;
                cols[5 * rows + r0] = all[i].mode[k].im;
            }
        }
        static const char *const lab_header[] = {"damper", "mode"};
        static const char *const header[] = {"f_n [Hz]", "zeta [-]", "omega_n [rad/s]", "re [rad/s]", "im [rad/s]"};
        const double *cp[5] = {cols + rows, cols + 2 * rows, cols + 3 * rows, cols + 4 * rows, cols + 5 * rows};
        st = rp_write_labelled_csv(c, "modes.csv", 2, lab_header, labels, header, cp, 5, rows);
        free(cols);
        free(labels);
    }
    free(all);
    rp_section_end(c);
    rp_progress(c, 1, "modes");
    return st;
}

const char *rp_param_unit(const char *name)
{
    return strcmp(name, "cs") == 0 ? "N s/m" : ds_vehicle_param_unit(name);
}
