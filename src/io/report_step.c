/* report_step.c: the report's step comparison section (step metrics and time histories per damper).
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

/* ---- step comparison ------------------------------------------------------------------------------ */

ds_status rp_step(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_case *lc = ds_study_find_case(s, s->analyses.step_case);
    size_t nd = s->n_dampers;
    ds_channels *runs[DS_STUDY_MAX_DAMPERS] = {0};
    ds_step_metrics *met = calloc(nd, sizeof *met);
    if (met == NULL) {
        return rp_oom(c, "step");
    }
    ds_status st = DS_OK;
    json_t *o = json_object();
    json_object_set_new(c->root, "step", o);
    json_object_set_new(o, "load_case", json_string(lc->name));
    json_object_set_new(o, "amplitude", ds_json_number(lc->road.amplitude));
    json_object_set_new(o, "ramp", ds_json_number(lc->road.ramp));
    json_object_set_new(o, "duration", ds_json_number(lc->sim.duration));
    json_object_set_new(o, "rate", ds_json_number(lc->sim.rate));
    json_t *md = json_object();
    json_object_set_new(o, "dampers", md);
    for (size_t i = 0; i < nd && st == DS_OK; i++) {
        char stage[96];
        snprintf(stage, sizeof stage, "step: %s", s->dampers[i].name);
        ds_damper m[DS_MAX_MOUNTS];
        rp_fill_mounts(c, &s->dampers[i].damper, m);
        st = ds_simulate(&c->model, m, c->model.n_mounts, &lc->road, &lc->sim, &runs[i], c->err);
        if (st == DS_OK) {
            rp_note_velocities(c, runs[i]);
            ds_model driven = c->model; /* the load case's wheel pattern (road.h excitation) */
            st = ds_model_excite_road(&driven, &lc->road, c->err);
            if (st == DS_OK) {
                st = ds_step_metrics_compute(&driven, runs[i], lc->road.amplitude, &met[i], c->err);
            }
        }
        if (st == DS_OK) {
            json_object_set_new(md, s->dampers[i].name, ds_json_step_metrics(&met[i]));
            char name[DS_STUDY_NAME_MAX + 16];
            snprintf(name, sizeof name, "step_%s.csv", s->dampers[i].name);
            st = rp_write_channels_csv(c, name, runs[i]);
        }
        rp_progress(c, 1, stage);
    }
    if (st == DS_OK) {
        char read[400];
        snprintf(read, sizeof read,
                 "Every damper on the %.3g m step of load case '%s': lower body overshoot and shorter settling "
                 "mean better motion control, lower peak acceleration and jerk a softer first hit, and the wheel "
                 "rows show how quickly the tyre regains steady contact.",
                 lc->road.amplitude, lc->name);
        rp_section(c, "step", "Step comparison", read);
        ds_strbuf_printf(&c->html, "<table><tr><th>damper</th>");
        const ds_step_metrics *m0 = &met[0];
        /* Per body coordinate its displacement and acceleration channels ("roll", "roll_acceleration";
         * "body_displacement", "body_acceleration"), to print a round-off-zero response as 0. */
        char dch[DS_MAX_DOF][48], ach[DS_MAX_DOF][48];
        for (size_t b = 0; b < m0->n_bodies && b < DS_MAX_DOF; b++) {
            snprintf(dch[b], sizeof dch[b], "%s", m0->body[b].name);
            if (ds_channels_get(runs[0], dch[b]) == NULL) {
                snprintf(dch[b], sizeof dch[b], "%s_displacement", m0->body[b].name);
            }
            snprintf(ach[b], sizeof ach[b], "%s_acceleration", m0->body[b].name);
            size_t ai = ds_channels_index(runs[0], ach[b]);
            const char *aunit = ai != (size_t)-1 ? runs[0]->unit[ai] : "m/s^2";
            ds_strbuf_printf(&c->html,
                             "<th>%s overshoot [%%]</th><th>%s settling 2 %% [s]</th><th>%s peak acc. [%s]</th>",
                             m0->body[b].name, m0->body[b].name, m0->body[b].name, aunit);
        }
        ds_strbuf_printf(&c->html,
                         "<th>%s peak jerk [m/s^3]</th><th>travel min / max [m]</th>"
                         "<th>damper v min / max [m/s]</th></tr>\n",
                         m0->body[0].name);
        for (size_t i = 0; i < nd; i++) {
            char t1[40], t2[40], t3[40];
            ds_strbuf_printf(&c->html, "<tr><td>");
            rp_html(&c->html, s->dampers[i].name);
            ds_strbuf_printf(&c->html, "</td>");
            for (size_t b = 0; b < met[i].n_bodies && b < DS_MAX_DOF; b++) {
                /* A coordinate the load case leaves at rest (round-off only): "-" for its step shape, 0 for
                 * its peak acceleration, instead of printing 1e-14 noise as a response. */
                int dz = rp_round_off_zero(runs[i], dch[b]), az = rp_round_off_zero(runs[i], ach[b]);
                ds_strbuf_printf(&c->html, "<td>%s</td><td>%s</td><td>%s</td>",
                                 dz ? "-" : rp_cell(met[i].body[b].info.overshoot_pct, t1),
                                 dz ? "-" : rp_cell(met[i].body[b].info.settling_time, t2),
                                 az ? "0" : rp_cell(met[i].body[b].peak_acceleration, t3));
            }
            char t4[40], t5[40], t6[40], t7[40];
            ds_strbuf_printf(&c->html, "<td>%s</td><td>%s / %s</td><td>%s / %s</td></tr>\n",
                             rp_cell(met[i].body[0].peak_jerk, t1), rp_cell(met[i].mount[0].travel_min, t4),
                             rp_cell(met[i].mount[0].travel_max, t5), rp_cell(met[i].mount[0].velocity_min, t6),
                             rp_cell(met[i].mount[0].velocity_max, t7));
        }
        ds_strbuf_printf(&c->html, "</table>\n");
        const double window = rp_step_window(met, nd, lc->sim.duration);
        st = rp_overlay_figure(c, "step_time_histories", runs, nd,
                               "Time histories on the step, all dampers overlaid: displacements, accelerations, jerk "
                               "and suspension travel, up to 1.5 times the latest 2 % settling time (the whole record is "
                               "in results.json's metrics, and in the CSV with output.histories).",
                               window);
        if (st == DS_OK) {
            st = rp_velocity_figure(c, "step_damper_velocity", runs, nd, window, NULL, 0);
        }
        rp_section_end(c);
    }
    for (size_t i = 0; i < nd; i++) {
        ds_channels_free(runs[i]);
    }
    free(met);
    return st;
}
