/* report_frf.c: the report's frequency response section (analytic transmissibility of the linearised car).
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

/* ---- frequency response ---------------------------------------------------------------------------- */

ds_status rp_frf(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_analyses *a = &s->analyses;
    /* The log grid fmin..fmax, or the study's own `freq:` list (the CLI's --freq). */
    size_t n = a->n_frf_freq > 0 ? a->n_frf_freq : a->frf_points, nd = s->n_dampers;
    double *f = malloc(n * sizeof *f);
    double *mag = malloc(4 * nd * n * sizeof *mag), *ph = malloc(nd * n * sizeof *ph);
    ds_frf_point *pts = malloc(n * sizeof *pts);
    if (f == NULL || mag == NULL || ph == NULL || pts == NULL) {
        free(f);
        free(mag);
        free(ph);
        free(pts);
        return rp_oom(c, "frf");
    }
    ds_status st = DS_OK;
    if (a->n_frf_freq > 0) {
        memcpy(f, a->frf_freq, n * sizeof *f);
    } else {
        st = ds_frf_log_grid(a->frf_fmin_hz, a->frf_fmax_hz, n, f, c->err);
    }
    json_t *o = json_object();
    json_object_set_new(c->root, "frf", o);
    int has_tyre = c->model.has_tyre;
    /* The body coordinate shown: bounce (0), or roll / pitch (1) when a half car is driven in anti-phase. */
    size_t bc = a->frf_anti && c->model.dof == 4 ? 1 : 0;
    /* Four responses per damper: body transmissibility |x/y|, body acceleration |-w^2 x / y|, tyre force
     * (quarter1: none, so suspension travel instead) and phase of the transmissibility. */
    for (size_t i = 0; i < nd && st == DS_OK; i++) {
        ds_damper m[DS_MAX_MOUNTS];
        rp_fill_mounts(c, &s->dampers[i].damper, m);
        int lin = 0;
        st = ds_frf_compute(&c->model, m, c->model.n_mounts, a->frf_anti, f, n, pts, &lin, c->err);
        if (st != DS_OK) {
            break;
        }
        json_object_set_new(o, s->dampers[i].name, ds_json_frf(&c->model, pts, n, lin));
        for (size_t k = 0; k < n; k++) {
            double w = 2 * PI * f[k];
            double *row = mag + (i * 4) * n;
            row[k] = ds_frf_mag(pts[k].q_re[bc], pts[k].q_im[bc]);
            row[n + k] = w * w * ds_frf_mag(pts[k].q_re[bc], pts[k].q_im[bc]);
            row[2 * n + k] = has_tyre ? ds_frf_mag(pts[k].tyre_re[0], pts[k].tyre_im[0])
                                      : ds_frf_mag(pts[k].travel_re[0], pts[k].travel_im[0]);
            row[3 * n + k] = c->model.dof > 1 && has_tyre
                                 ? ds_frf_mag(pts[k].q_re[c->model.wheel_dof[0]], pts[k].q_im[c->model.wheel_dof[0]])
                                 : NAN;
            ph[i * n + k] = ds_frf_phase_deg(pts[k].q_re[bc], pts[k].q_im[bc]);
        }
        /* Unwrap the phase for the plot and CSV (results.json keeps ds_json_frf's (-180, 180]). */
        for (size_t k = 1; k < n; k++) {
            double *q = ph + i * n;
            while (q[k] - q[k - 1] > 180) {
                q[k] -= 360;
            }
            while (q[k] - q[k - 1] < -180) {
                q[k] += 360;
            }
        }
    }
    if (st == DS_OK) {
        rp_section(c, "frf", "Frequency response",
                   "Analytic response per unit road height of the linearised car: the body peak near 1 Hz and the "
                   "wheel-hop peak near 10 Hz; a lower body peak means better motion control, lower acceleration "
                   "above 3 Hz better isolation, lower tyre-force peak better road holding.");
        rp_same_linearisation_note(c);
        ds_plot_series s0[DS_STUDY_MAX_DAMPERS], s1[DS_STUDY_MAX_DAMPERS], s2[DS_STUDY_MAX_DAMPERS],
            s3[DS_STUDY_MAX_DAMPERS], s4[DS_STUDY_MAX_DAMPERS];
        for (size_t i = 0; i < nd; i++) {
            const char *nm = s->dampers[i].name;
            double *row = mag + (i * 4) * n;
            s0[i] = (ds_plot_series){nm, f, row, n, DS_PLOT_LINE, (int)i};
            s1[i] = (ds_plot_series){nm, f, ph + i * n, n, DS_PLOT_LINE, (int)i};
            s2[i] = (ds_plot_series){nm, f, row + n, n, DS_PLOT_LINE, (int)i};
            s3[i] = (ds_plot_series){nm, f, row + 2 * n, n, DS_PLOT_LINE, (int)i};
            s4[i] = (ds_plot_series){nm, f, row + 3 * n, n, DS_PLOT_LINE, (int)i};
        }
        int wheel = c->model.dof > 1 && has_tyre;
        ds_plot_panel p[5];
        for (int k = 0; k < 5; k++) {
            ds_plot_panel_init(&p[k]);
            p[k].logx = 1;
            p[k].xlabel = "frequency f [Hz]";
            p[k].n_series = nd;
        }
        char y0[64], y2[64];
        const char *stem = c->model.coord[bc];
        snprintf(y0, sizeof y0, "|x_%s / y| [%s/m]", stem, c->model.angular[bc] ? "rad" : "m");
        snprintf(y2, sizeof y2, "|xddot_%s / y| [%s/m]", stem, c->model.angular[bc] ? "(rad/s^2)" : "(m/s^2)");
        char t0[96], t1[96], t2[96];
        snprintf(t0, sizeof t0, "Body transmissibility, %s (magnitude)", stem);
        snprintf(t1, sizeof t1, "Body transmissibility, %s (phase, unwrapped)", stem);
        snprintf(t2, sizeof t2, "Body acceleration (%s) per unit road height", stem);
        p[0].title = t0;
        p[0].ylabel = y0;
        p[0].logy = 1;
        p[0].series = s0;
        p[1].title = t1;
        p[1].ylabel = "phase [deg]";
        p[1].series = s1;
        p[1].legend = DS_LEGEND_BOTTOM_LEFT;
        p[2].title = t2;
        p[2].ylabel = y2;
        p[2].logy = 1;
        p[2].series = s2;
        p[2].legend = DS_LEGEND_BOTTOM_RIGHT;
        p[3].title = has_tyre ? "Tyre force variation per unit road height" : "Suspension travel per unit road height";
        p[3].ylabel = has_tyre ? "|dF_tyre / y| [N/m]" : "|travel / y| [m/m]";
        p[3].logy = 1;
        p[3].series = s3;
        p[3].legend = DS_LEGEND_BOTTOM_RIGHT;
        p[4].title = "Wheel transmissibility";
        p[4].ylabel = "|x_wheel / y| [m/m]";
        p[4].logy = 1;
        p[4].series = s4;
        p[4].legend = DS_LEGEND_BOTTOM_LEFT;
        /* Magnitude and phase of the body, then its acceleration, the tyre force and (2-DoF and up) the wheel. */
        ds_plot_figure fig = {p, wheel ? 5 : 4, 2, FIG_W, wheel ? 1150 : 900};
        st = rp_figure(c, "frf_bode", &fig,
                       "Bode magnitude and phase (log frequency) of the linearised car, all dampers overlaid.");
        for (size_t i = 0; i < nd && st == DS_OK; i++) {
            char name[DS_STUDY_NAME_MAX + 16];
            snprintf(name, sizeof name, "frf_%s.csv", s->dampers[i].name);
            double *row = mag + (i * 4) * n;
            const char *header[] = {"frequency [Hz]",
                                    "body transmissibility [m/m]",
                                    "body phase [deg]",
                                    "body acceleration [(m/s^2)/m]",
                                    has_tyre ? "tyre force [N/m]" : "travel [m/m]",
                                    "wheel transmissibility [m/m]"};
            const double *cols[] = {f, row, ph + i * n, row + n, row + 2 * n, row + 3 * n};
            st = rp_write_csv(c, name, header, cols, 6, n);
        }
        rp_section_end(c);
    }
    free(f);
    free(mag);
    free(ph);
    free(pts);
    rp_progress(c, 1, "frf");
    return st;
}
