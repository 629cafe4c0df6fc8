/* report_impl.h: internal to the report (src/io/report*.c): the run context every section fills and the
 * helpers the sections share. Not installed; a new report section goes in a file of its own, declares its
 * entry point here and is called from run_all in report.c.
 * SPDX-License-Identifier: MIT */
#ifndef DS_REPORT_IMPL_H
#define DS_REPORT_IMPL_H

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>

#include <dampspec/atomic_file.h>
#include <dampspec/bandrms.h>
#include <dampspec/compare.h>
#include <dampspec/csv.h>
#include <dampspec/damper.h>
#include <dampspec/damper_spec.h>
#include <dampspec/doe.h>
#include <dampspec/freq.h>
#include <dampspec/json.h>
#include <dampspec/match.h>
#include <dampspec/metrics.h>
#include <dampspec/model.h>
#include <dampspec/modes.h>
#include <dampspec/plot.h>
#include <dampspec/report.h>
#include <dampspec/sim.h>
#include <dampspec/spectral.h>
#include <dampspec/stepinfo.h>
#include <dampspec/vary.h>

#include "json_impl.h"
#include "strbuf_impl.h"

#define PI 3.14159265358979323846
#define FIG_W 1200 /* default figure size [px]: readable at 100 % zoom in the report's 1240 px column */
#define FIG_H 760

/* ---- the run context ------------------------------------------------------------------------------ */

typedef struct rctx {
    const ds_study *s;
    ds_model model;
    char dir[4096]; /* the temporary output folder */
    json_t *root;   /* results.json */
    json_t *files;  /* list of written files */
    ds_strbuf html;
    const ds_report_options *opt;
    double done, total; /* progress units */
    ds_error *err;
    ds_doe_result *doe;  /* kept for the requirement chart */
    double doe_knee_mid; /* middle knee level of the DoE [m/s] */
    ds_damper doe_mid;   /* the DoE's centre curve */
    double v_lo, v_hi;   /* extreme damper velocities the step and sweep runs reached [m/s] (0 before) */
    size_t fv_at;        /* offset in html where the F-v figure goes once those are known */
} rctx;

/* ---- run context (report_context.c) ---- */

void rp_progress(rctx *c, double units, const char *stage);
ds_status rp_oom(rctx *c, const char *what);
void rp_path_of(const rctx *c, const char *name, char *out, size_t cap);
void rp_note_file(rctx *c, const char *name);
void rp_fill_mounts(const rctx *c, const ds_damper *d, ds_damper out[DS_MAX_MOUNTS]);
void rp_mount_channel(const ds_model *m, size_t j, const char *stem, char *out, size_t cap);
void rp_note_velocities(rctx *c, const ds_channels *ch);
double rp_nice_ceil(double x);
void rp_words(const char *name, char *out, size_t cap);

/* ---- HTML text (report_html.c) ---- */

void rp_html(ds_strbuf *b, const char *text);
ds_status rp_embed_png(rctx *c, const char *path, const char *alt, const char *caption);
void rp_section(rctx *c, const char *id, const char *title, const char *read);
void rp_section_end(rctx *c);
void rp_para(rctx *c, const char *text);
void rp_page_head(rctx *c);

/* ---- tables (report_tables.c) ---- */

const char *rp_cell(double x, char out[40]);
ds_status rp_write_csv(rctx *c, const char *name, const char *const header[], const double *const cols[], size_t n_cols,
                       size_t n_rows);
ds_status rp_write_labelled_csv(rctx *c, const char *name, size_t n_lab, const char *const lab_header[],
                                const char *const labels[], const char *const header[], const double *const cols[],
                                size_t n_cols, size_t n_rows);
ds_status rp_write_channels_csv(rctx *c, const char *name, const ds_channels *ch);

/* ---- figures (report_figures.c) ---- */

ds_status rp_figure(rctx *c, const char *name, const ds_plot_figure *fig, const char *caption);
int rp_round_off_zero(const ds_channels *ch, const char *name);
/* The window a step's time histories need (1.5 x the latest settling time, >= 1 s, <= duration) [s]. */
double rp_step_window(const ds_step_metrics met[], size_t nd, double duration);
ds_status rp_overlay_figure(rctx *c, const char *name, ds_channels *const runs[], size_t nd, const char *caption,
                            double t_max);
ds_status rp_velocity_figure(rctx *c, const char *name, ds_channels *const runs[], size_t nd, double t_max,
                             const ds_plot_refline *extra, size_t n_extra);

/* ---- sections (report_dampers.c) ---- */

ds_status rp_vehicle(rctx *c);
ds_status rp_dampers(rctx *c);
/* report_warnings.c */
ds_status rp_warnings(rctx *c);
ds_status rp_fv_figure(rctx *c);

/* ---- sections (report_modes.c) ---- */

void rp_same_linearisation_note(rctx *c);
ds_status rp_modes(rctx *c);
const char *rp_param_unit(const char *name);

/* ---- sections (report_vary.c) ---- */

ds_status rp_vary(rctx *c);

/* ---- sections (report_frf.c) ---- */

ds_status rp_frf(rctx *c);

/* ---- sections (report_step.c) ---- */

ds_status rp_step(rctx *c);

/* ---- sections (report_sweep.c) ---- */

ds_status rp_sweep(rctx *c);

/* ---- sections (report_fullcar.c): the full car's modes with energy shares and per-corner results ---- */

ds_status rp_fullcar(rctx *c);

/* ---- sections (report_compare.c) ---- */

ds_status rp_compare(rctx *c);

/* ---- sections (report_doe.c) ---- */

ds_status rp_doe(rctx *c);

/* ---- sections (report_match.c) ---- */

ds_status rp_match(rctx *c);

/* ---- sections (report_design.c) ---- */

ds_status rp_design(rctx *c);

/* ---- sections (report_ride.c) ---- */

ds_status rp_ride(rctx *c);

/* ---- sections (report_requirement.c) ---- */

ds_status rp_requirement(rctx *c);

#endif
