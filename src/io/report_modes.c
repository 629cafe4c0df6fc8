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

/* The quasi-linear pole pairs behind zeta_eq (body and wheel hop, in and anti-phase) of one damper. */
typedef struct eq_poles {
    ds_mode mode[4];
    size_t n;
} eq_poles;

/* zeta_eq[k] for each mode of m (NaN where the road drives no resonance of it): body and wheel hop under the
 * law, and for cars with two or more wheels also under the anti-phase law (roll or pitch, tramp). The pole
 * pairs they come from go to eq. */
static ds_status effective_zetas(const rctx *c, const ds_damper dampers[], const ds_modes *m, ds_road_law law,
                                 double zeta_eq[], eq_poles *eq)
{
    for (size_t k = 0; k < m->n; k++) {
        zeta_eq[k] = NAN;
    }
    eq->n = 0;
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
            if (eq->n < 4 && ez.mode.oscillatory) {
                eq->mode[eq->n++] = ez.mode;
            }
        }
    }
    return DS_OK;
}

/* One damper's rows of the modes table and its JSON. */
static void modes_rows(rctx *c, const char *name, const ds_modes *m, const double zeta_eq[], json_t *ez)
{
    for (size_t k = 0; k < m->n; k++) {
        const ds_mode *md = &m->mode[k];
        char a[40], b[40], w[40], re[40], im[40], ze[40];
        if (!isnan(zeta_eq[k])) {
            json_object_set_new(ez, md->label, ds_json_number(zeta_eq[k]));
        }
        ds_strbuf_printf(&c->html, "<tr><td>");
        rp_html(&c->html, name);
        ds_strbuf_printf(&c->html,
                         "</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s %s %si</td><td>%s</td></tr>\n",
                         md->label, rp_cell(md->f_n, a), rp_cell(md->zeta, b), rp_cell(md->omega_n, w),
                         rp_cell(md->re, re), md->im < 0 ? "-" : "&plusmn;", rp_cell(fabs(md->im), im),
                         isnan(zeta_eq[k]) ? "-" : rp_cell(zeta_eq[k], ze));
    }
}

static void effective_note(rctx *c, const char *law_case, ds_road_law law)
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

/* ---- pole map ------------------------------------------------------------------------------------- */

enum { NZ = 5, NARC_MAX = 6, ARC_PTS = 49 };
static const double guide_zetas[NZ] = {0.1, 0.2, 0.3, 0.5, 0.7};

/* The guides of one panel of radius r: rays of constant zeta (at acos(zeta) from the negative real axis,
 * labelled at their upper ends) and arcs of constant natural frequency (at nice f_n in Hz, labelled in the
 * lower half where they meet the imaginary axis, clear of the poles shown above the real axis). */
typedef struct guides {
    double rx[NZ][3], ry[NZ][3];
    double ax[NARC_MAX][ARC_PTS], ay[NARC_MAX][ARC_PTS];
    char text[NZ + NARC_MAX][24];
    ds_plot_note notes[NZ + NARC_MAX];
    size_t n_arcs, n_notes;
} guides;

static size_t add_guides(guides *g, double r, int upper_only, ds_plot_series *series)
{
    size_t ns = 0;
    g->n_notes = 0;
    for (size_t z = 0; z < NZ; z++) {
        double re = -guide_zetas[z] * r, im = sqrt(1 - guide_zetas[z] * guide_zetas[z]) * r;
        double pts[3][2] = {{re, im}, {0, 0}, {re, upper_only ? 0 : -im}};
        for (int q = 0; q < 3; q++) {
            g->rx[z][q] = pts[q][0];
            g->ry[z][q] = pts[q][1];
        }
        series[ns++] = (ds_plot_series){z == 0 ? "zeta, f_n" : NULL, g->rx[z], g->ry[z],
                                        upper_only ? 2 : 3, DS_PLOT_DASH, 7};
        snprintf(g->text[g->n_notes], sizeof g->text[0], z + 1 == NZ ? "zeta %.1f" : "%.1f", guide_zetas[z]);
        g->notes[g->n_notes] = (ds_plot_note){re, im + 0.025 * r, g->text[g->n_notes], z + 1 == NZ ? 0.3 : 0.5};
        g->n_notes++;
    }
    /* Arcs at 1-2-5 steps in Hz, between 0.12 r and 0.95 r (0.75 r in a zoom, whose window ends at -0.86 r). */
    static const double steps[3] = {1, 2, 5};
    g->n_arcs = 0;
    for (double dec = 0.01; dec < 1e4 && g->n_arcs < NARC_MAX; dec *= 10) {
        for (int q = 0; q < 3 && g->n_arcs < NARC_MAX; q++) {
            double f = dec * steps[q], w = 2 * PI * f;
            if (w < 0.12 * r || w > (upper_only ? 0.75 : 0.95) * r) {
                continue;
            }
            size_t a = g->n_arcs++;
            for (size_t i = 0; i < ARC_PTS; i++) {
                double phi = (upper_only ? 0.5 : 1.0) * PI * (double)i / (ARC_PTS - 1); /* from +i w round to -w */
                g->ax[a][i] = -w * sin(phi);
                g->ay[a][i] = w * cos(phi);
            }
            series[ns++] = (ds_plot_series){NULL, g->ax[a], g->ay[a], ARC_PTS, DS_PLOT_DASH, 7};
            snprintf(g->text[g->n_notes], sizeof g->text[0], "%g Hz", f);
            double phi = upper_only ? 0.45 * PI : 0.93 * PI;
            g->notes[g->n_notes] = (ds_plot_note){-w * sin(phi), w * cos(phi), g->text[g->n_notes], 0.5};
            g->n_notes++;
        }
    }
    return ns;
}

static int is_body_mode(const char *label)
{
    static const char *const body[] = {"body", "bounce", "roll", "pitch", "heave", "warp"};
    for (size_t i = 0; i < sizeof body / sizeof body[0]; i++) {
        if (strncmp(label, body[i], strlen(body[i])) == 0) {
            return 1;
        }
    }
    return 0;
}

/* The poles of damper i as a marker series: each pair at re +- i im (upper half only when upper_only). */
static size_t pole_points(const ds_mode *mode, size_t n, int upper_only, double *x, double *y)
{
    size_t k = 0;
    for (size_t j = 0; j < n; j++) {
        x[k] = mode[j].re;
        y[k++] = mode[j].oscillatory ? fabs(mode[j].im) : mode[j].im;
        if (mode[j].oscillatory && !upper_only) {
            x[k] = mode[j].re;
            y[k++] = -fabs(mode[j].im);
        }
    }
    return k;
}

typedef struct pole_map_data {
    guides g[2];
    double px[2][DS_STUDY_MAX_DAMPERS][2 * DS_MAX_STATE], py[2][DS_STUDY_MAX_DAMPERS][2 * DS_MAX_STATE];
    double qx[2][DS_STUDY_MAX_DAMPERS][8], qy[2][DS_STUDY_MAX_DAMPERS][8];
    char lab[DS_STUDY_MAX_DAMPERS][1][DS_STUDY_NAME_MAX];
    ds_plot_series series[2][2 * DS_STUDY_MAX_DAMPERS + NZ + NARC_MAX];
    int marker[2][2 * DS_STUDY_MAX_DAMPERS + NZ + NARC_MAX]; /* 0 for the guides (lines) */
} pole_map_data;

/* Two panels: every pole, and a zoom on the body poles; per damper its v = 0 poles (open, one glyph
 * each) and the quasi-linear pole pairs behind zeta_eq (filled, same colour), which separate dampers
 * whose slopes at v = 0 are equal. */
static ds_status pole_map(rctx *c, const ds_modes all[], const eq_poles eq[], const char *law_case)
{
    const ds_study *s = c->s;
    pole_map_data *d = calloc(1, sizeof *d);
    if (d == NULL) {
        return rp_oom(c, "pole map");
    }
    double rmax = 1, rbody = 0, rmin = INFINITY;
    for (size_t i = 0; i < s->n_dampers; i++) {
        for (size_t k = 0; k < all[i].n; k++) {
            const ds_mode *md = &all[i].mode[k];
            rmax = fmax(rmax, md->omega_n);
            rmin = fmin(rmin, md->omega_n);
            rbody = is_body_mode(md->label) ? fmax(rbody, md->omega_n) : rbody;
        }
        for (size_t k = 0; k < eq[i].n; k++) {
            rbody = is_body_mode(eq[i].mode[k].label) ? fmax(rbody, eq[i].mode[k].omega_n) : rbody;
        }
    }
    const double radius[2] = {1.08 * rmax, 1.15 * (rbody > 0 ? rbody : rmin)};
    ds_plot_panel p[2];
    for (int q = 0; q < 2; q++) {
        size_t ns = add_guides(&d->g[q], radius[q], q == 1, d->series[q]);
        for (size_t i = 0; i < s->n_dampers; i++) {
            if (q == 0) {
                snprintf(d->lab[i][0], sizeof d->lab[i][0], "%s", s->dampers[i].name);
            }
            size_t n = pole_points(all[i].mode, all[i].n, q == 1, d->px[q][i], d->py[q][i]);
            d->marker[q][ns] = -((int)i + 1);
            d->series[q][ns++] = (ds_plot_series){d->lab[i][0], d->px[q][i], d->py[q][i], n, DS_PLOT_MARKERS, (int)i};
            n = pole_points(eq[i].mode, eq[i].n, q == 1, d->qx[q][i], d->qy[q][i]);
            d->marker[q][ns] = (int)i + 1;
            d->series[q][ns++] = (ds_plot_series){NULL, d->qx[q][i], d->qy[q][i], n,
                                                  DS_PLOT_MARKERS, (int)i};
        }
        ds_plot_panel_init(&p[q]);
        p[q].title = q == 0 ? "Every pole in the s-plane" : "Zoom: the body poles (upper half)";
        p[q].xlabel = "real part Re p [rad/s]";
        p[q].ylabel = "imaginary part Im p [rad/s]";
        p[q].series = d->series[q];
        p[q].n_series = ns;
        p[q].markers = d->marker[q];
        p[q].notes = d->g[q].notes;
        p[q].n_notes = d->g[q].n_notes;
        p[q].xmin = q == 0 ? -radius[q] : -0.86 * radius[q];
        p[q].xmax = 0.03 * radius[q];
        p[q].ymin = q == 0 ? -radius[q] : 0;
        p[q].ymax = radius[q] * 1.09;
        p[q].legend = q == 0 ? DS_LEGEND_NONE : DS_LEGEND_OUTSIDE;
    }
    char cap[600];
    snprintf(cap, sizeof cap,
             "Pole map. Open glyphs: the poles with each damper linearised at v = 0 (dampers with the same slope "
             "there share them); small filled glyphs of the same colour: the quasi-linear pole pairs behind zeta_eq "
             "(%s%s%s), where such dampers part. Poles further left decay faster; the closer a pole lies to the imaginary axis (small "
             "zeta), the longer that mode rings. Dashed: rays of constant zeta and arcs of constant natural "
             "frequency f_n.",
             law_case ? "load case '" : "a 0.3 m/s constant-velocity sweep", law_case ? law_case : "",
             law_case ? "'" : "");
    ds_plot_figure fig = {p, 2, 2, FIG_W, 600};
    ds_status st = rp_figure(c, "pole_map", &fig, cap);
    free(d);
    return st;
}

/* ---- modes.csv ------------------------------------------------------------------------------------ */

static ds_status modes_csv(rctx *c, const ds_modes all[])
{
    const ds_study *s = c->s;
    size_t rows = 0;
    for (size_t i = 0; i < s->n_dampers; i++) {
        rows += all[i].n;
    }
    double *cols = malloc(5 * (rows ? rows : 1) * sizeof *cols);
    const char **labels = malloc(2 * (rows ? rows : 1) * sizeof *labels);
    if (cols == NULL || labels == NULL) {
        free(cols);
        free(labels);
        return rp_oom(c, "modes");
    }
    size_t r0 = 0;
    for (size_t i = 0; i < s->n_dampers; i++) {
        for (size_t k = 0; k < all[i].n; k++, r0++) {
            labels[2 * r0] = s->dampers[i].name;
            labels[2 * r0 + 1] = all[i].mode[k].label;
            cols[0 * rows + r0] = all[i].mode[k].f_n;
            cols[1 * rows + r0] = all[i].mode[k].zeta;
            cols[2 * rows + r0] = all[i].mode[k].omega_n;
            cols[3 * rows + r0] = all[i].mode[k].re;
            cols[4 * rows + r0] = all[i].mode[k].im;
        }
    }
    static const char *const lab_header[] = {"damper", "mode"};
    static const char *const header[] = {"f_n [Hz]", "zeta [-]", "omega_n [rad/s]", "re [rad/s]", "im [rad/s]"};
    const double *cp[5] = {cols, cols + rows, cols + 2 * rows, cols + 3 * rows, cols + 4 * rows};
    ds_status st = rp_write_labelled_csv(c, "modes.csv", 2, lab_header, labels, header, cp, 5, rows);
    free(cols);
    free(labels);
    return st;
}

/* ---- the section ---------------------------------------------------------------------------------- */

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
    eq_poles *eq = malloc(s->n_dampers * sizeof *eq);
    if (all == NULL || eq == NULL) {
        free(all);
        free(eq);
        return rp_oom(c, "modes");
    }
    ds_status st = DS_OK;
    for (size_t i = 0; i < s->n_dampers && st == DS_OK; i++) {
        ds_damper m[DS_MAX_MOUNTS];
        rp_fill_mounts(c, &s->dampers[i].damper, m);
        st = ds_modes_compute(&c->model, m, c->model.n_mounts, &all[i], c->err);
        if (st != DS_OK) {
            break;
        }
        json_object_set_new(o, s->dampers[i].name, ds_json_modes(&c->model, &all[i]));
        double zeta_eq[DS_MAX_STATE];
        st = effective_zetas(c, m, &all[i], law, zeta_eq, &eq[i]);
        if (st == DS_OK) {
            json_t *ez = json_object();
            json_object_set_new(ez_dampers, s->dampers[i].name, ez);
            modes_rows(c, s->dampers[i].name, &all[i], zeta_eq, ez);
        }
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    if (st == DS_OK) {
        rp_same_linearisation_note(c);
        effective_note(c, law_case, law);
        if (all[0].linearised) {
            rp_para(c, "Non-linear curves enter through their slope at v = 0 (the mean of the two slopes where v = 0 "
                       "is a breakpoint, as for asymmetric curves).");
        }
        st = pole_map(c, all, eq, law_case);
    }
    if (st == DS_OK) {
        st = modes_csv(c, all);
    }
    free(all);
    free(eq);
    rp_section_end(c);
    rp_progress(c, 1, "modes");
    return st;
}

const char *rp_param_unit(const char *name)
{
    return strcmp(name, "cs") == 0 ? "N s/m" : ds_vehicle_param_unit(name);
}
