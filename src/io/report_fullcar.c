/* report_fullcar.c: the report's full-car section (--model full): every mode with the kinetic-energy share
 * of each coordinate (bounce, pitch, roll, the four wheels) and the coupling an asymmetric car shows (a
 * body mode's energy in the other body coordinates), then per-corner results of the step and sweep load
 * cases: each corner's travel, damper velocity and tyre force for every damper.
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

#define N_COORD 7
#define N_CORNER 4
/* A body mode couples when more than this share of its energy sits in the other body coordinates: a
 * symmetric car's shares there are rounding (below 1e-12), an asymmetric one's a few per cent and up. */
#define COUPLING_SHARE 0.01

static const char *const coord_head[N_COORD] = {"bounce", "pitch", "roll", "FL", "FR", "RL", "RR"};
static const char *const corner_name[N_CORNER] = {"fl", "fr", "rl", "rr"};

/* The body coordinate a mode is named for (0 bounce, 1 pitch, 2 roll), -1 for a wheel mode. */
static int body_coord(const char *label)
{
    static const char *const body[3] = {"bounce", "pitch", "roll"};
    for (int i = 0; i < 3; i++) {
        if (strncmp(label, body[i], strlen(body[i])) == 0) {
            return i;
        }
    }
    return -1;
}

/* One damper's modes: a table row each, the shares in results.json. */
static void mode_rows(rctx *c, const char *damper, const ds_modes *m, json_t *jd, int *any_coupling)
{
    char cell[40];
    for (size_t k = 0; k < m->n; k++) {
        const ds_mode *md = &m->mode[k];
        const int own = body_coord(md->label);
        double other = 0.0, top = -1.0;
        size_t most = 0; /* the other body coordinate holding the most */
        for (int i = 0; own >= 0 && i < 3; i++) {
            if (i != own) {
                other += md->energy[i];
                if (md->energy[i] > top) {
                    top = md->energy[i];
                    most = (size_t)i;
                }
            }
        }
        ds_strbuf_printf(&c->html, "<tr><td>");
        rp_html(&c->html, damper);
        ds_strbuf_printf(&c->html, "</td><td>");
        rp_html(&c->html, md->label);
        ds_strbuf_printf(&c->html, "</td><td>%s</td>", rp_cell(md->omega_n / (2.0 * PI), cell));
        ds_strbuf_printf(&c->html, "<td>%s</td>", rp_cell(md->zeta, cell));
        for (size_t i = 0; i < N_COORD; i++) {
            ds_strbuf_printf(&c->html, "<td>%.1f</td>", 100.0 * md->energy[i]);
        }
        if (own >= 0 && other > COUPLING_SHARE) {
            *any_coupling = 1;
            ds_strbuf_printf(&c->html, "<td>%.1f %% into %s</td></tr>\n", 100.0 * other, coord_head[most]);
        } else {
            ds_strbuf_printf(&c->html, "<td>-</td></tr>\n");
        }
        json_t *e = json_object();
        json_object_set_new(e, "label", json_string(md->label));
        json_object_set_new(e, "f_n", ds_json_number(md->omega_n / (2.0 * PI)));
        json_object_set_new(e, "zeta", ds_json_number(md->zeta));
        json_t *sh = json_object();
        for (size_t i = 0; i < N_COORD; i++) {
            json_object_set_new(sh, i < 3 ? coord_head[i] : corner_name[i - 3], ds_json_number(md->energy[i]));
        }
        json_object_set_new(e, "energy", sh);
        json_object_set_new(e, "coupling", ds_json_number(own >= 0 ? other : NAN));
        json_array_append_new(jd, e);
    }
}

static ds_status modes_table(rctx *c, json_t *o)
{
    const ds_study *s = c->s;
    ds_strbuf_printf(&c->html, "<h3>Modes and where their energy sits</h3>\n<table><tr><th>damper</th><th>mode</th>"
                               "<th>f_n [Hz]</th><th>zeta [-]</th>");
    for (size_t i = 0; i < N_COORD; i++) {
        ds_strbuf_printf(&c->html, "<th>%s [%%]</th>", coord_head[i]);
    }
    ds_strbuf_printf(&c->html, "<th>coupling</th></tr>\n");
    json_t *jm = json_object();
    json_object_set_new(o, "modes", jm);
    int any_coupling = 0;
    ds_status st = DS_OK;
    for (size_t d = 0; d < s->n_dampers && st == DS_OK; d++) {
        ds_damper m[DS_MAX_MOUNTS];
        rp_fill_mounts(c, &s->dampers[d].damper, m);
        ds_modes modes;
        st = ds_modes_compute(&c->model, m, c->model.n_mounts, &modes, c->err);
        if (st == DS_OK) {
            json_t *jd = json_array();
            json_object_set_new(jm, s->dampers[d].name, jd);
            mode_rows(c, s->dampers[d].name, &modes, jd, &any_coupling);
        }
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    if (st == DS_OK) {
        rp_para(c, any_coupling
                       ? "Shares are of each mode's kinetic energy (wheels FL FR RL RR), with every damper linearised "
                         "at v = 0. Coupling is the energy a body mode holds in the other body coordinates: this "
                         "car is asymmetric (CoG off the axles' middle or off the centre line, or axles that "
                         "differ), so its bounce and pitch (or roll) move together and a damper change at one axle "
                         "or side is felt in both."
                       : "Shares are of each mode's kinetic energy (wheels FL FR RL RR), with every damper linearised "
                         "at v = 0. No body mode holds more than 1 % of its energy in another body coordinate: "
                         "bounce, pitch and roll are uncoupled on this car.");
    }
    return st;
}

/* Per-corner figures of one run: travel extremes, peak |damper velocity|, tyre force extremes, and the
 * RMS of travel, damper velocity and tyre force over the record. */
typedef struct corner_stats {
    double travel_min, travel_max, v_peak, tyre_min, tyre_max;
    double travel_rms, v_rms, tyre_rms;
} corner_stats;

static void corner_of(const ds_channels *ch, size_t corner, corner_stats *cs)
{
    char name[48];
    const double *x[3];
    static const char *const what[3] = {"travel", "damper_velocity", "tyre_force"};
    for (size_t k = 0; k < 3; k++) {
        snprintf(name, sizeof name, "%s_%s", corner_name[corner], what[k]);
        x[k] = ds_channels_get(ch, name);
    }
    cs->travel_min = cs->tyre_min = INFINITY;
    cs->travel_max = cs->tyre_max = -INFINITY;
    cs->v_peak = 0.0;
    double s[3] = {0};
    for (size_t i = 0; i < ch->n && x[0] && x[1] && x[2]; i++) {
        cs->travel_min = fmin(cs->travel_min, x[0][i]);
        cs->travel_max = fmax(cs->travel_max, x[0][i]);
        cs->v_peak = fmax(cs->v_peak, fabs(x[1][i]));
        cs->tyre_min = fmin(cs->tyre_min, x[2][i]);
        cs->tyre_max = fmax(cs->tyre_max, x[2][i]);
        for (size_t k = 0; k < 3; k++) {
            s[k] += x[k][i] * x[k][i];
        }
    }
    const double n = ch->n > 0 ? (double)ch->n : NAN;
    cs->travel_rms = sqrt(s[0] / n);
    cs->v_rms = sqrt(s[1] / n);
    cs->tyre_rms = sqrt(s[2] / n);
}

/* Every damper on one load case, per corner: a table (step: extremes; sweep: RMS), results.json, CSV. */
static ds_status corner_table(rctx *c, json_t *o, const ds_study_case *lc, int sweep)
{
    const ds_study *s = c->s;
    const size_t nd = s->n_dampers, nr = nd * N_CORNER;
    double *cols = malloc(5 * nr * sizeof *cols);
    const char **labels = malloc(2 * nr * sizeof *labels);
    if (cols == NULL || labels == NULL) {
        free(cols);
        free(labels);
        return rp_oom(c, "full car");
    }
    ds_strbuf_printf(&c->html, "<h3>Per corner on load case ");
    rp_html(&c->html, lc->name);
    ds_strbuf_printf(&c->html,
                     sweep ? " (RMS over the record)</h3>\n<table><tr><th>damper</th><th>corner</th>"
                             "<th>travel RMS [mm]</th><th>damper velocity RMS [m/s]</th><th>tyre force RMS "
                             "[N]</th></tr>\n"
                           : "</h3>\n<table><tr><th>damper</th><th>corner</th><th>compression [mm]</th>"
                             "<th>rebound [mm]</th><th>peak damper velocity [m/s]</th><th>tyre force variation min "
                             "[N]</th><th>tyre force variation max [N]</th></tr>\n");
    json_t *jc = json_object();
    json_object_set_new(o, sweep ? "sweep" : "step", jc);
    json_object_set_new(jc, "load_case", json_string(lc->name));
    ds_status st = DS_OK;
    char cell[5][40];
    for (size_t d = 0; d < nd && st == DS_OK; d++) {
        ds_damper m[DS_MAX_MOUNTS];
        rp_fill_mounts(c, &s->dampers[d].damper, m);
        ds_channels *ch = NULL;
        st = ds_simulate(&c->model, m, c->model.n_mounts, &lc->road, &lc->sim, &ch, c->err);
        if (st != DS_OK) {
            break;
        }
        json_t *jd = json_object();
        json_object_set_new(jc, s->dampers[d].name, jd);
        for (size_t k = 0; k < N_CORNER; k++) {
            corner_stats cs;
            corner_of(ch, k, &cs);
            const size_t r = d * N_CORNER + k;
            labels[2 * r] = s->dampers[d].name;
            labels[2 * r + 1] = corner_name[k];
            const double v5[5] = {sweep ? cs.travel_rms : -cs.travel_min, sweep ? cs.v_rms : cs.travel_max,
                                  sweep ? cs.tyre_rms : cs.v_peak, sweep ? NAN : cs.tyre_min,
                                  sweep ? NAN : cs.tyre_max};
            for (size_t j = 0; j < 5; j++) {
                cols[j * nr + r] = v5[j];
            }
            ds_strbuf_printf(&c->html, "<tr><td>");
            rp_html(&c->html, s->dampers[d].name);
            ds_strbuf_printf(&c->html, "</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td>", coord_head[3 + k],
                             rp_cell(1e3 * v5[0], cell[0]), rp_cell(sweep ? v5[1] : 1e3 * v5[1], cell[1]),
                             rp_cell(v5[2], cell[2]));
            if (!sweep) {
                ds_strbuf_printf(&c->html, "<td>%s</td><td>%s</td>", rp_cell(v5[3], cell[3]), rp_cell(v5[4], cell[4]));
            }
            ds_strbuf_printf(&c->html, "</tr>\n");
            json_t *e = json_object();
            static const char *const step_keys[5] = {"compression", "rebound", "damper_velocity_peak", "tyre_force_min",
                                                     "tyre_force_max"};
            static const char *const sweep_keys[3] = {"travel_rms", "damper_velocity_rms", "tyre_force_rms"};
            for (size_t j = 0; j < (sweep ? 3u : 5u); j++) {
                json_object_set_new(e, sweep ? sweep_keys[j] : step_keys[j], ds_json_number(v5[j]));
            }
            json_object_set_new(jd, corner_name[k], e);
        }
        ds_channels_free(ch);
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    if (st == DS_OK) {
        static const char *const lab_head[2] = {"damper", "corner"};
        static const char *const step_head[5] = {"compression [m]", "rebound [m]", "damper_velocity_peak [m/s]",
                                                 "tyre_force_min [N]", "tyre_force_max [N]"};
        static const char *const sweep_head[3] = {"travel_rms [m]", "damper_velocity_rms [m/s]", "tyre_force_rms [N]"};
        const double *cp[5] = {cols, cols + nr, cols + 2 * nr, cols + 3 * nr, cols + 4 * nr};
        st = rp_write_labelled_csv(c, sweep ? "fullcar_sweep_corners.csv" : "fullcar_step_corners.csv", 2, lab_head,
                                   labels, sweep ? sweep_head : step_head, cp, sweep ? 3 : 5, nr);
    }
    free(cols);
    free(labels);
    return st;
}

ds_status rp_fullcar(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_analyses *a = &s->analyses;
    json_t *o = json_object();
    json_object_set_new(c->root, "full_car", o);
    rp_section(c, "full-car", "The whole car",
               "The full car's modes with the share of each coordinate, and each corner on the step and sweep: "
               "compression and rebound travel against the stroke, the damper velocity the curve sees at each "
               "corner, and the tyre force variation about the static load (the corner with the lowest minimum "
               "is nearest to losing contact).");
    ds_status st = modes_table(c, o);
    const ds_study_case *lc = a->step ? ds_study_find_case(s, a->step_case) : NULL;
    if (st == DS_OK && lc != NULL) {
        st = corner_table(c, o, lc, 0);
    }
    lc = a->sweep ? ds_study_find_case(s, a->sweep_case) : NULL;
    if (st == DS_OK && lc != NULL) {
        st = corner_table(c, o, lc, 1);
    }
    rp_section_end(c);
    return st;
}
