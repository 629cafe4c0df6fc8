/* report.c: runs a study's analyses with the library (modes, parameter study, frequency response, step
 * comparison, sweep sectors, DoE, matching, requirement chart) and writes the output folder: results.json
 * through the json.h helpers the CLI uses, CSV, PLplot charts and one self-contained report.html in the
 * thesis's order (chapters 3-5, Fig. 5.1 last), all inside a temporary folder renamed at the end.
 * SPDX-License-Identifier: MIT */
#include <dampspec/report.h>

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
#include <dampspec/sim.h>
#include <dampspec/spectral.h>
#include <dampspec/stepinfo.h>
#include <dampspec/vary.h>

#include "strbuf_impl.h"

#define PI 3.14159265358979323846
#define FIG_W 1200 /* default figure size [px]: readable at 100 % zoom in the report's 1240 px column */
#define FIG_H 760

/* ---- HTML text ---------------------------------------------------------------------------------- */

/* Text into HTML: the five characters that matter escaped. */
static void sb_html(ds_strbuf *b, const char *text)
{
    for (const char *p = text ? text : ""; *p; p++) {
        switch (*p) {
        case '<':
            ds_strbuf_put(b, "&lt;", 4);
            break;
        case '>':
            ds_strbuf_put(b, "&gt;", 4);
            break;
        case '&':
            ds_strbuf_put(b, "&amp;", 5);
            break;
        case '"':
            ds_strbuf_put(b, "&quot;", 6);
            break;
        case '\'':
            ds_strbuf_put(b, "&#39;", 5);
            break;
        default:
            ds_strbuf_put(b, p, 1);
        }
    }
}

/* ---- numbers ------------------------------------------------------------------------------------ */

/* A number for a table cell: 5 significant digits, "-" when undefined. */
static const char *cell(double x, char out[40])
{
    if (!isfinite(x)) {
        snprintf(out, 40, "-");
    } else {
        snprintf(out, 40, "%.5g", x);
    }
    return out;
}

size_t ds_report_base64(const unsigned char *data, size_t n, char *out, size_t cap)
{
    static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    size_t need = 4 * ((n + 2) / 3);
    if (out == NULL || cap < need + 1) {
        if (out != NULL && cap > 0) {
            out[0] = '\0';
        }
        return need;
    }
    size_t o = 0;
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)data[i] << 16;
        if (i + 1 < n) {
            v |= (unsigned)data[i + 1] << 8;
        }
        if (i + 2 < n) {
            v |= data[i + 2];
        }
        out[o++] = alphabet[(v >> 18) & 63];
        out[o++] = alphabet[(v >> 12) & 63];
        out[o++] = i + 1 < n ? alphabet[(v >> 6) & 63] : '=';
        out[o++] = i + 2 < n ? alphabet[v & 63] : '=';
    }
    out[o] = '\0';
    return need;
}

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

static void progress(rctx *c, double units, const char *stage)
{
    c->done += units;
    if (c->opt != NULL && c->opt->progress != NULL) {
        double f = c->total > 0 ? c->done / c->total : 1;
        c->opt->progress(c->opt->progress_user, f > 1 ? 1 : f, stage);
    }
}

static ds_status oom(rctx *c, const char *what)
{
    return ds_error_set(c->err, DS_ENOMEM, what, NAN, "%s: out of memory", what);
}

static void path_of(const rctx *c, const char *name, char *out, size_t cap)
{
    snprintf(out, cap, "%s/%s", c->dir, name);
}

static void note_file(rctx *c, const char *name)
{
    json_array_append_new(c->files, json_string(name));
}

/* The same curve at every mount of the model. */
static void fill_mounts(const rctx *c, const ds_damper *d, ds_damper out[DS_MAX_MOUNTS])
{
    for (size_t j = 0; j < c->model.n_mounts; j++) {
        out[j] = *d;
    }
}

/* Mount-prefixed channel name: "damper_velocity" (quarter cars) or "left_damper_velocity". */
static void mount_channel(const ds_model *m, size_t j, const char *stem, char *out, size_t cap)
{
    if (m->mount[j] != NULL && m->mount[j][0] != '\0') {
        snprintf(out, cap, "%s_%s", m->mount[j], stem);
    } else {
        snprintf(out, cap, "%s", stem);
    }
}

/* Widen c's damper velocity range by every mount's damper velocity in run ch (for the F-v chart). */
static void note_velocities(rctx *c, const ds_channels *ch)
{
    for (size_t j = 0; j < c->model.n_mounts; j++) {
        char name[64];
        mount_channel(&c->model, j, "damper_velocity", name, sizeof name);
        const double *v = ds_channels_get(ch, name);
        for (size_t i = 0; v != NULL && i < ch->n; i++) {
            if (v[i] < c->v_lo) {
                c->v_lo = v[i];
            }
            if (v[i] > c->v_hi) {
                c->v_hi = v[i];
            }
        }
    }
}

/* The smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 x 10^k that is >= x > 0: an axis limit a reader can
 * take in, at most 1.25 x x. */
static double nice_ceil(double x)
{
    static const double steps[] = {1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10};
    double e = pow(10.0, floor(log10(x)));
    for (size_t i = 0; i < sizeof steps / sizeof steps[0]; i++) {
        if (steps[i] * e >= x * (1 - 1e-12)) {
            return steps[i] * e;
        }
    }
    return 10 * e;
}

/* "body_displacement" -> "body displacement". */
static void words(const char *name, char *out, size_t cap)
{
    snprintf(out, cap, "%s", name);
    for (char *p = out; *p; p++) {
        if (*p == '_') {
            *p = ' ';
        }
    }
}

/* ---- files ---------------------------------------------------------------------------------------- */

/* A CSV table (csv.h: shortest exact numbers, NaN as an empty field) when CSV is an output format. */
static ds_status write_csv(rctx *c, const char *name, const char *const header[], const double *const cols[],
                           size_t n_cols, size_t n_rows)
{
    if (!(c->s->output_formats & DS_STUDY_OUT_CSV)) {
        return DS_OK;
    }
    char path[4200];
    path_of(c, name, path, sizeof path);
    ds_status st = ds_csv_write_table(path, header, n_cols, cols, n_rows, c->err);
    if (st == DS_OK) {
        note_file(c, name);
    }
    return st;
}

/* A CSV field: quoted (quotes doubled) when it holds a comma, a quote or a line break. */
static void csv_text(FILE *f, const char *text)
{
    if (strpbrk(text, ",\"\r\n") == NULL) {
        fputs(text, f);
        return;
    }
    fputc('"', f);
    for (const char *p = text; *p != '\0'; p++) {
        if (*p == '"') {
            fputc('"', f);
        }
        fputc(*p, f);
    }
    fputc('"', f);
}

/* A CSV number as csv.h writes them: the shortest of %.15g / %.17g that reads back to the same double,
 * NaN as an empty field, +-Inf as "inf" / "-inf". */
static void csv_number(FILE *f, double x)
{
    if (isnan(x)) {
        return;
    }
    if (isinf(x)) {
        fputs(x > 0 ? "inf" : "-inf", f);
        return;
    }
    char t[40];
    snprintf(t, sizeof t, "%.15g", x);
    if (strtod(t, NULL) != x) {
        snprintf(t, sizeof t, "%.17g", x);
    }
    fputs(t, f);
}

/* A table whose rows are named: n_lab text columns first (labels[row * n_lab + j]), then the numeric
 * columns as write_csv, so each CSV reads on its own (metric names, not indices into results.json). */
static ds_status write_labelled_csv(rctx *c, const char *name, size_t n_lab, const char *const lab_header[],
                                    const char *const labels[], const char *const header[],
                                    const double *const cols[], size_t n_cols, size_t n_rows)
{
    if (!(c->s->output_formats & DS_STUDY_OUT_CSV)) {
        return DS_OK;
    }
    char path[4200];
    path_of(c, name, path, sizeof path);
    ds_atomic_file af;
    ds_status st = ds_atomic_open(path, &af, c->err);
    if (st != DS_OK) {
        return st;
    }
    for (size_t j = 0; j < n_lab + n_cols; j++) {
        if (j > 0) {
            fputc(',', af.fp);
        }
        csv_text(af.fp, j < n_lab ? lab_header[j] : header[j - n_lab]);
    }
    fputc('\n', af.fp);
    for (size_t r = 0; r < n_rows; r++) {
        for (size_t j = 0; j < n_lab + n_cols; j++) {
            if (j > 0) {
                fputc(',', af.fp);
            }
            if (j < n_lab) {
                csv_text(af.fp, labels[r * n_lab + j] != NULL ? labels[r * n_lab + j] : "");
            } else {
                csv_number(af.fp, cols[j - n_lab][r]);
            }
        }
        fputc('\n', af.fp);
    }
    st = ds_atomic_commit(&af, c->err);
    if (st == DS_OK) {
        note_file(c, name);
    }
    return st;
}

/* Every channel of a run as CSV (csv.h): time first, "name [unit]" headers. */
static ds_status write_channels_csv(rctx *c, const char *name, const ds_channels *ch)
{
    if (!(c->s->output_formats & DS_STUDY_OUT_CSV)) {
        return DS_OK;
    }
    char path[4200];
    path_of(c, name, path, sizeof path);
    ds_status st = ds_csv_write_channels(path, ch, c->err);
    if (st == DS_OK) {
        note_file(c, name);
    }
    return st;
}

static ds_status embed_png(rctx *c, const char *path, const char *alt, const char *caption)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return ds_error_set(c->err, DS_EIO, "output", NAN, "cannot read back '%s': %s", path, strerror(errno));
    }
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *data = size > 0 ? malloc((size_t)size) : NULL;
    size_t got = data ? fread(data, 1, (size_t)size, f) : 0;
    fclose(f);
    if (data == NULL || got != (size_t)size) {
        free(data);
        return ds_error_set(c->err, DS_EIO, "output", NAN, "cannot read back '%s'", path);
    }
    size_t need = ds_report_base64(data, got, NULL, 0);
    char *b64 = malloc(need + 1);
    if (b64 == NULL) {
        free(data);
        return oom(c, "report");
    }
    ds_report_base64(data, got, b64, need + 1);
    free(data);
    ds_strbuf_printf(&c->html, "<figure><img alt=\"");
    sb_html(&c->html, alt);
    ds_strbuf_printf(&c->html, "\" src=\"data:image/png;base64,");
    ds_strbuf_put(&c->html, b64, need);
    ds_strbuf_printf(&c->html, "\"><figcaption>");
    sb_html(&c->html, caption);
    ds_strbuf_printf(&c->html, "</figcaption></figure>\n");
    free(b64);
    return c->html.failed ? oom(c, "report") : DS_OK;
}

/* Draw a figure as name.png (always: the report embeds it; removed afterwards if PNG is not an output
 * format) and name.svg (when asked), then embed it with its caption. */
static ds_status figure(rctx *c, const char *name, const ds_plot_figure *fig, const char *caption)
{
    char file[128], path[4300];
    snprintf(file, sizeof file, "%s.png", name);
    path_of(c, file, path, sizeof path);
    ds_status st = ds_plot_write(fig, path, DS_PLOT_PNG, c->err);
    if (st != DS_OK) {
        ds_error_prefix(c->err, name);
        return st;
    }
    st = embed_png(c, path, name, caption);
    if (st != DS_OK) {
        return st;
    }
    if (c->s->output_formats & DS_STUDY_OUT_PNG) {
        note_file(c, file);
    } else {
        remove(path);
    }
    if (c->s->output_formats & DS_STUDY_OUT_SVG) {
        snprintf(file, sizeof file, "%s.svg", name);
        path_of(c, file, path, sizeof path);
        st = ds_plot_write(fig, path, DS_PLOT_SVG, c->err);
        if (st != DS_OK) {
            ds_error_prefix(c->err, name);
            return st;
        }
        note_file(c, file);
    }
    return DS_OK;
}

static void section(rctx *c, const char *id, const char *title, const char *read)
{
    ds_strbuf_printf(&c->html, "<section id=\"%s\"><h2>", id);
    sb_html(&c->html, title);
    ds_strbuf_printf(&c->html, "</h2>\n<p class=\"read\">");
    sb_html(&c->html, read);
    ds_strbuf_printf(&c->html, "</p>\n");
}

static void section_end(rctx *c)
{
    ds_strbuf_printf(&c->html, "</section>\n");
}

static void para(rctx *c, const char *text)
{
    ds_strbuf_printf(&c->html, "<p>");
    sb_html(&c->html, text);
    ds_strbuf_printf(&c->html, "</p>\n");
}

/* ---- vehicle and dampers ------------------------------------------------------------------------- */

static ds_status do_vehicle(rctx *c)
{
    const ds_vehicle *v = &c->s->vehicle;
    json_t *o = json_object();
    json_object_set_new(o, "model", json_string(ds_model_kind_name(v->kind)));
    section(c, "vehicle", "Vehicle",
            "The car every analysis below uses: model and parameters in thesis notation, SI units.");
    ds_strbuf_printf(&c->html,
              "<table><tr><th>parameter</th><th>value</th><th>unit</th></tr>\n"
              "<tr><td>model</td><td>%s</td><td></td></tr>\n",
              ds_model_kind_name(v->kind));
    const char *names[24];
    size_t n = ds_vehicle_param_names(v->kind, names, 24);
    for (size_t i = 0; i < n; i++) {
        double x = NAN;
        ds_vehicle_get(v, names[i], &x, NULL);
        json_object_set_new(o, names[i], ds_json_number(x));
        char t[40];
        snprintf(t, sizeof t, "%.10g", x); /* an input: shown as given */
        ds_strbuf_printf(&c->html, "<tr><td>%s</td><td>%s</td><td>%s</td></tr>\n", names[i], t,
                  ds_vehicle_param_unit(names[i]));
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    section_end(c);
    json_object_set_new(c->root, "vehicle", o);
    return DS_OK;
}

/* The dampers' table and results.json entries; the F-v chart follows in fv_figure once the runs have
 * shown which damper velocities the load cases reach. */
static ds_status do_dampers(rctx *c)
{
    const ds_study *s = c->s;
    json_t *arr = json_array();
    json_object_set_new(c->root, "dampers", arr);
    section(c, "dampers", "Dampers",
            "The candidate F-v curves: read the slopes in each region and where the knees sit; the shaded band "
            "is the low-speed region of each knee curve.");
    ds_strbuf_printf(&c->html, "<table><tr><th>damper</th><th>kind</th><th>SPEC (N s/m, m/s)</th>"
                               "<th>linearised at v = 0 [N s/m]</th><th>knees [m/s]</th></tr>\n");
    for (size_t i = 0; i < s->n_dampers; i++) {
        const ds_study_damper *sd = &s->dampers[i];
        const ds_damper *d = &sd->damper;
        char spec[512];
        ds_damper_spec_format(d, spec, sizeof spec);
        json_t *o = json_object();
        json_object_set_new(o, "name", json_string(sd->name));
        json_object_set_new(o, "kind", json_string(ds_damper_kind_name(d->kind)));
        json_object_set_new(o, "spec", json_string(spec));
        json_object_set_new(o, "linearised", ds_json_number(ds_damper_linearised(d)));
        json_t *sides = json_object();
        json_t *rb = json_object(), *cp = json_object();
        json_object_set_new(rb, "ls", ds_json_number(d->rebound.ls));
        json_object_set_new(rb, "hs", ds_json_number(d->rebound.hs));
        json_object_set_new(rb, "knee", ds_json_number(d->knee_rebound));
        json_object_set_new(cp, "ls", ds_json_number(d->compression.ls));
        json_object_set_new(cp, "hs", ds_json_number(d->compression.hs));
        json_object_set_new(cp, "knee", ds_json_number(d->knee_compression));
        json_object_set_new(sides, "rebound", rb);
        json_object_set_new(sides, "compression", cp);
        json_object_set_new(o, "curve", sides);
        json_object_set_new(o, "breakpoints", ds_json_array(d->bp, d->n_bp));
        if (sd->table_path[0] != '\0') {
            json_object_set_new(o, "table", json_string(sd->table_path));
        }
        json_array_append_new(arr, o);
        char t1[40], t2[40], t3[40];
        ds_strbuf_printf(&c->html, "<tr><td>");
        sb_html(&c->html, sd->name);
        ds_strbuf_printf(&c->html, "</td><td>%s</td><td><code>", ds_damper_kind_name(d->kind));
        sb_html(&c->html, spec);
        ds_strbuf_printf(&c->html, "</code></td><td>%s</td><td>%s / %s</td></tr>\n", cell(ds_damper_linearised(d), t1),
                         cell(d->knee_rebound, t2), cell(d->knee_compression, t3));
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    c->fv_at = c->html.len;
    section_end(c);
    return DS_OK;
}

/* The F-v chart and fv_curves.csv, drawn after the runs and spliced into the Dampers section at fv_at.
 * Velocity range: symmetric, covering every table breakpoint, 1.6 x every knee and the extreme damper
 * velocities of the step and sweep runs, rounded up to a nice number (0.5 m/s at least). */
static ds_status fv_figure(rctx *c)
{
    const ds_study *s = c->s;
    double vmax = 0.5;
    for (size_t i = 0; i < s->n_dampers; i++) {
        const ds_damper *d = &s->dampers[i].damper;
        if (isfinite(d->knee_rebound) && 1.6 * d->knee_rebound > vmax) {
            vmax = 1.6 * d->knee_rebound;
        }
        if (isfinite(d->knee_compression) && -1.6 * d->knee_compression > vmax) {
            vmax = -1.6 * d->knee_compression;
        }
        for (size_t k = 0; k < d->n_bp; k++) {
            if (isfinite(d->bp[k]) && fabs(d->bp[k]) > vmax) {
                vmax = fabs(d->bp[k]);
            }
        }
        /* A dyno table's outermost rows are no kinks (the curve runs on straight beyond them), so they are
         * not in bp: read the measured velocities back from the file the study loaded. */
        if (s->dampers[i].table_path[0] != '\0') {
            static const char *const names[2] = {"velocity", "force"};
            double *tv = NULL, *tf = NULL;
            size_t n = 0;
            ds_error ignored;
            if (ds_csv_read_columns(s->dampers[i].table_path, names, NULL, &tv, &tf, &n, &ignored) == DS_OK) {
                for (size_t k = 0; k < n; k++) {
                    if (fabs(tv[k]) > vmax) {
                        vmax = fabs(tv[k]);
                    }
                }
                free(tv);
                free(tf);
            }
        }
    }
    if (-c->v_lo > vmax) {
        vmax = -c->v_lo;
    }
    if (c->v_hi > vmax) {
        vmax = c->v_hi;
    }
    vmax = nice_ceil(vmax);
    enum { NV = 801 };
    double *v = malloc(NV * sizeof *v), *f = malloc(NV * s->n_dampers * sizeof *f);
    double *fp = malloc(NV * s->n_dampers * sizeof *fp); /* plotted force: N or kN */
    if (v == NULL || f == NULL || fp == NULL) {
        free(v);
        free(f);
        free(fp);
        return oom(c, "dampers");
    }
    ds_plot_series series[DS_STUDY_MAX_DAMPERS * 2];
    ds_plot_shade shades[DS_STUDY_MAX_DAMPERS];
    ds_plot_refline lines[DS_STUDY_MAX_DAMPERS * 2];
    double kx[DS_STUDY_MAX_DAMPERS][2], ky[DS_STUDY_MAX_DAMPERS][2];
    char shade_label[DS_STUDY_MAX_DAMPERS][96], line_label[DS_STUDY_MAX_DAMPERS * 2][48];
    size_t ns = 0, nsh = 0, nl = 0;
    for (size_t k = 0; k < NV; k++) {
        v[k] = -vmax + 2 * vmax * (double)k / (NV - 1);
    }
    double fmax = 0;
    for (size_t i = 0; i < s->n_dampers; i++) {
        for (size_t k = 0; k < NV; k++) {
            f[i * NV + k] = ds_damper_force(&s->dampers[i].damper, v[k]);
            if (fabs(f[i * NV + k]) > fmax) {
                fmax = fabs(f[i * NV + k]);
            }
        }
    }
    double fscale = fmax > 2000 ? 1e-3 : 1; /* kN beyond ~2 kN: fewer digits on the axis */
    for (size_t k = 0; k < NV * s->n_dampers; k++) {
        fp[k] = f[k] * fscale;
    }
    for (size_t i = 0; i < s->n_dampers; i++) {
        const ds_study_damper *sd = &s->dampers[i];
        const ds_damper *d = &sd->damper;
        series[ns++] = (ds_plot_series){sd->name, v, fp + i * NV, NV, DS_PLOT_LINE, (int)i};
        int has_knees = isfinite(d->knee_rebound) && isfinite(d->knee_compression) && d->kind != DS_DAMPER_LINEAR &&
                        d->kind != DS_DAMPER_ASYMMETRIC;
        if (has_knees) {
            kx[i][0] = d->knee_rebound;
            kx[i][1] = d->knee_compression;
            ky[i][0] = ds_damper_force(d, d->knee_rebound) * fscale;
            ky[i][1] = ds_damper_force(d, d->knee_compression) * fscale;
            series[ns++] = (ds_plot_series){NULL, kx[i], ky[i], 2, DS_PLOT_MARKERS, (int)i};
            snprintf(shade_label[nsh], sizeof shade_label[nsh], "low-speed region of %s", sd->name);
            shades[nsh] =
                (ds_plot_shade){d->knee_compression, d->knee_rebound, -INFINITY, INFINITY, (int)i, shade_label[nsh]};
            nsh++;
            snprintf(line_label[nl], sizeof line_label[nl], "knee %.3g m/s", d->knee_rebound);
            lines[nl] = (ds_plot_refline){1, d->knee_rebound, line_label[nl], (int)i};
            nl++;
            snprintf(line_label[nl], sizeof line_label[nl], "knee %.3g m/s", d->knee_compression);
            lines[nl] = (ds_plot_refline){1, d->knee_compression, line_label[nl], (int)i};
            nl++;
        }
    }
    ds_plot_panel p;
    ds_plot_panel_init(&p);
    p.title = "Damper force-velocity curves (rebound v > 0, force positive in rebound)";
    p.xlabel = "damper velocity v = xdot_s - xdot_u [m/s]";
    p.ylabel = fscale < 1 ? "damper force F [kN]" : "damper force F [N]";
    p.xmin = -vmax;
    p.xmax = vmax;
    p.series = series;
    p.n_series = ns;
    p.shades = shades;
    p.n_shades = nsh;
    p.lines = lines;
    p.n_lines = nl;
    p.legend = DS_LEGEND_AUTO; /* the corner the curves and knee labels leave free */
    ds_plot_figure fig = {&p, 1, 1, FIG_W, 640};
    /* Draw into a buffer of its own, then splice it into the page where the Dampers section left room. */
    ds_strbuf page = c->html;
    memset(&c->html, 0, sizeof c->html);
    char cap[300];
    snprintf(cap, sizeof cap,
             "F-v curves of all dampers over +-%g m/s (covering the dyno tables' points, the knees and the damper "
             "velocities the step and sweep runs reach: %.3g to %.3g m/s); dots mark the knees, dotted lines "
             "their velocities.",
             vmax, c->v_lo, c->v_hi);
    ds_status st = figure(c, "fv_curves", &fig, cap);
    ds_strbuf fig_html = c->html;
    c->html = page;
    if (st == DS_OK && !fig_html.failed && fig_html.len > 0) {
        ds_strbuf joined = {0};
        ds_strbuf_put(&joined, c->html.s, c->fv_at);
        ds_strbuf_put(&joined, fig_html.s, fig_html.len);
        ds_strbuf_put(&joined, c->html.s + c->fv_at, c->html.len - c->fv_at);
        free(c->html.s);
        c->html = joined;
    } else if (st == DS_OK) {
        st = oom(c, "report");
    }
    free(fig_html.s);
    if (st == DS_OK) {
        const char *header[1 + DS_STUDY_MAX_DAMPERS];
        const double *cols[1 + DS_STUDY_MAX_DAMPERS];
        char text[DS_STUDY_MAX_DAMPERS][DS_STUDY_NAME_MAX + 8];
        header[0] = "velocity [m/s]";
        cols[0] = v;
        for (size_t i = 0; i < s->n_dampers; i++) {
            snprintf(text[i], sizeof text[i], "%s [N]", s->dampers[i].name);
            header[i + 1] = text[i];
            cols[i + 1] = f + i * NV;
        }
        st = write_csv(c, "fv_curves.csv", header, cols, s->n_dampers + 1, NV);
    }
    free(v);
    free(f);
    free(fp);
    return st;
}

/* When every damper has the same slope at v = 0 the linear analyses cannot tell them apart: say so. */
static void same_linearisation_note(rctx *c)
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
    para(c, t);
}

/* ---- modes ---------------------------------------------------------------------------------------- */

static ds_status do_modes(rctx *c)
{
    const ds_study *s = c->s;
    json_t *o = json_object();
    json_object_set_new(c->root, "modes", o);
    section(c, "modes", "Modes",
            "Natural frequency and damping ratio of each mode with each damper linearised at v = 0: the body "
            "mode near 1 Hz sets ride, the wheel-hop mode near 10 Hz sets road holding; zeta near 0.3 is "
            "well damped, below 0.2 the mode rings.");
    ds_strbuf_printf(&c->html, "<table><tr><th>damper</th><th>mode</th><th>f_n [Hz]</th><th>zeta [-]</th>"
                        "<th>omega_n [rad/s]</th><th>pole [rad/s]</th></tr>\n");
    ds_modes *all = malloc(s->n_dampers * sizeof *all);
    if (all == NULL) {
        return oom(c, "modes");
    }
    ds_status st = DS_OK;
    double rmax = 1;
    for (size_t i = 0; i < s->n_dampers && st == DS_OK; i++) {
        ds_damper m[DS_MAX_MOUNTS];
        fill_mounts(c, &s->dampers[i].damper, m);
        st = ds_modes_compute(&c->model, m, c->model.n_mounts, &all[i], c->err);
        if (st != DS_OK) {
            break;
        }
        json_object_set_new(o, s->dampers[i].name, ds_json_modes(&c->model, &all[i]));
        for (size_t k = 0; k < all[i].n; k++) {
            const ds_mode *md = &all[i].mode[k];
            char a[40], b[40], w[40], re[40], im[40];
            ds_strbuf_printf(&c->html, "<tr><td>");
            sb_html(&c->html, s->dampers[i].name);
            ds_strbuf_printf(&c->html, "</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s %s %si</td></tr>\n", md->label,
                      cell(md->f_n, a), cell(md->zeta, b), cell(md->omega_n, w), cell(md->re, re),
                      md->im < 0 ? "-" : "&plusmn;", cell(fabs(md->im), im));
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
    same_linearisation_note(c);
    if (all[0].linearised) {
        para(c, "Non-linear curves enter through their slope at v = 0 (the mean of the two slopes where v = 0 is "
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
    st = figure(c, "pole_map", &fig,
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
            return oom(c, "modes");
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
        st = write_labelled_csv(c, "modes.csv", 2, lab_header, labels, header, cp, 5, rows);
        free(cols);
        free(labels);
    }
    free(all);
    section_end(c);
    progress(c, 1, "modes");
    return st;
}

static const char *param_unit(const char *name)
{
    return strcmp(name, "cs") == 0 ? "N s/m" : ds_vehicle_param_unit(name);
}

/* ---- parameter study ------------------------------------------------------------------------------ */

static ds_status do_vary(rctx *c)
{
    const ds_study_analyses *a = &c->s->analyses;
    const ds_study_damper *sd = ds_study_find_damper(c->s, a->vary_damper);
    ds_vary_spec spec;
    memset(&spec, 0, sizeof spec);
    snprintf(spec.param, sizeof spec.param, "%s", a->vary_param);
    spec.from = a->vary_from;
    spec.to = a->vary_to;
    spec.points = a->vary_points;
    spec.spacing = a->vary_log ? DS_VARY_LOG : DS_VARY_LINEAR;
    spec.keep_body = a->vary_keep_body;
    ds_vary_point *pts = calloc(spec.points, sizeof *pts);
    if (pts == NULL) {
        return oom(c, "vary");
    }
    ds_vary_result res;
    ds_status st = ds_vary_run(&c->s->vehicle, &sd->damper, &spec, pts, spec.points, &res, c->err);
    if (st != DS_OK) {
        free(pts);
        return st;
    }
    /* Collect modes by label across the range (a pair that turns real changes label: NaN elsewhere). */
    enum { MAXL = 16 };
    const char *labels[MAXL];
    size_t nl = 0;
    for (size_t i = 0; i < spec.points; i++) {
        for (size_t k = 0; k < pts[i].modes.n; k++) {
            const char *l = pts[i].modes.mode[k].label;
            size_t j = 0;
            while (j < nl && strcmp(labels[j], l) != 0) {
                j++;
            }
            if (j == nl && nl < MAXL) {
                labels[nl++] = l;
            }
        }
    }
    double *x = malloc(spec.points * sizeof *x), *fn = malloc(nl * spec.points * sizeof *fn),
           *zt = malloc(nl * spec.points * sizeof *zt);
    if (x == NULL || fn == NULL || zt == NULL) {
        free(x);
        free(fn);
        free(zt);
        free(pts);
        return oom(c, "vary");
    }
    for (size_t i = 0; i < spec.points; i++) {
        x[i] = pts[i].value;
        for (size_t j = 0; j < nl; j++) {
            const ds_mode *m = ds_modes_find(&pts[i].modes, labels[j]);
            fn[j * spec.points + i] = m ? m->f_n : NAN;
            zt[j * spec.points + i] = m ? m->zeta : NAN;
        }
    }
    json_t *o = json_object();
    json_object_set_new(o, "param", json_string(spec.param));
    json_object_set_new(o, "unit", json_string(param_unit(spec.param)));
    json_object_set_new(o, "damper", json_string(sd->name));
    json_object_set_new(o, "values", ds_json_array(x, spec.points));
    json_t *mo = json_object();
    for (size_t j = 0; j < nl; j++) {
        json_t *e = json_object();
        json_object_set_new(e, "f_n", ds_json_array(fn + j * spec.points, spec.points));
        json_object_set_new(e, "zeta", ds_json_array(zt + j * spec.points, spec.points));
        json_object_set_new(mo, labels[j], e);
    }
    json_object_set_new(o, "modes", mo);
    json_t *cr = json_array();
    for (size_t i = 0; i < res.n_crossings; i++) {
        json_t *e = json_object();
        json_object_set_new(e, "mode", json_string(res.crossing[i].mode));
        json_object_set_new(e, "at", ds_json_number(res.crossing[i].at));
        json_object_set_new(e, "overdamped_above", json_boolean(res.crossing[i].overdamped_above));
        json_array_append_new(cr, e);
    }
    json_object_set_new(o, "overdamped_at", cr);
    json_object_set_new(o, "keep_body", json_boolean(spec.keep_body));
    json_object_set_new(o, "spacing", json_string(spec.spacing == DS_VARY_LOG ? "log" : "linear"));
    if (spec.keep_body) {
        double *cs = malloc(spec.points * sizeof *cs);
        for (size_t i = 0; cs != NULL && i < spec.points; i++) {
            cs[i] = pts[i].c_s;
        }
        if (cs != NULL) {
            json_object_set_new(o, "c_s", ds_json_array(cs, spec.points)); /* the re-matched damping */
        }
        free(cs);
    }
    json_object_set_new(c->root, "vary", o);

    char title[160], read[480], xl[64];
    snprintf(title, sizeof title, "Modes against %s", spec.param);
    if (spec.keep_body) {
        /* keep-body: spring rate and damping are re-matched at every point so the body pole stays the
         * reference car's; the body curves are flat by construction and the wheel curves show what that
         * re-matched spring and damper do to the wheel modes. */
        snprintf(read, sizeof read,
                 "How each mode's frequency and damping ratio move as %s goes from %g to %g %s (%s spacing), "
                 "starting from damper %s, with spring rate and damping re-matched at every point to keep the "
                 "body mode's pole: the body curves stay flat by construction, and a falling wheel zeta means the "
                 "re-matched damper controls the wheel less.",
                 spec.param, spec.from, spec.to, param_unit(spec.param),
                 spec.spacing == DS_VARY_LOG ? "log" : "linear", sd->name);
    } else {
        snprintf(read, sizeof read,
                 "How each mode's frequency and damping ratio move as %s goes from %g to %g %s (%s spacing) with "
                 "damper %s unchanged: a falling zeta means the same damper controls that mode less.",
                 spec.param, spec.from, spec.to, param_unit(spec.param),
                 spec.spacing == DS_VARY_LOG ? "log" : "linear", sd->name);
    }
    section(c, "vary", title, read);
    for (size_t i = 0; i < res.n_crossings; i++) {
        char t[200];
        snprintf(t, sizeof t, "The %s pair turns real (over-damped) at %s = %.6g %s.", res.crossing[i].mode, spec.param,
                 res.crossing[i].at, param_unit(spec.param));
        para(c, t);
    }
    snprintf(xl, sizeof xl, "%s [%s]", spec.param, param_unit(spec.param));
    ds_plot_series sf[MAXL], sz[MAXL];
    for (size_t j = 0; j < nl; j++) {
        sf[j] = (ds_plot_series){labels[j], x, fn + j * spec.points, spec.points, DS_PLOT_LINE_MARKERS, (int)j};
        sz[j] = (ds_plot_series){labels[j], x, zt + j * spec.points, spec.points, DS_PLOT_LINE_MARKERS, (int)j};
    }
    ds_plot_panel p[2];
    ds_plot_panel_init(&p[0]);
    ds_plot_panel_init(&p[1]);
    p[0].title = "Natural frequency";
    p[0].xlabel = xl;
    p[0].ylabel = "f_n [Hz]";
    p[0].logy = 1;
    p[0].series = sf;
    p[0].n_series = nl;
    p[1].title = "Damping ratio";
    p[1].xlabel = xl;
    p[1].ylabel = "zeta [-]";
    p[1].series = sz;
    p[1].n_series = nl;
    p[0].legend = DS_LEGEND_AUTO;
    p[1].legend = DS_LEGEND_AUTO;
    ds_plot_figure fig = {p, 2, 2, FIG_W, 520};
    st = figure(c, "modes_vary", &fig, "Every mode's f_n and zeta over the parameter range.");
    if (st == DS_OK) {
        const char *header[1 + 2 * MAXL];
        const double *cols[1 + 2 * MAXL];
        char text[2 * MAXL][64];
        header[0] = xl;
        cols[0] = x;
        for (size_t j = 0; j < nl; j++) {
            snprintf(text[2 * j], sizeof text[0], "%s f_n [Hz]", labels[j]);
            snprintf(text[2 * j + 1], sizeof text[0], "%s zeta [-]", labels[j]);
            header[1 + 2 * j] = text[2 * j];
            header[2 + 2 * j] = text[2 * j + 1];
            cols[1 + 2 * j] = fn + j * spec.points;
            cols[2 + 2 * j] = zt + j * spec.points;
        }
        st = write_csv(c, "modes_vary.csv", header, cols, 1 + 2 * nl, spec.points);
        /* The same table on the page (modes_vary.csv), one row per point. */
        ds_strbuf_printf(&c->html, "<table><tr><th>");
        sb_html(&c->html, xl);
        ds_strbuf_printf(&c->html, "</th>");
        if (spec.keep_body) {
            ds_strbuf_printf(&c->html, "<th>re-matched c_s [N s/m]</th>");
        }
        for (size_t j = 0; j < nl; j++) {
            ds_strbuf_printf(&c->html, "<th>");
            sb_html(&c->html, text[2 * j]);
            ds_strbuf_printf(&c->html, "</th><th>");
            sb_html(&c->html, text[2 * j + 1]);
            ds_strbuf_printf(&c->html, "</th>");
        }
        ds_strbuf_printf(&c->html, "</tr>\n");
        for (size_t i = 0; i < spec.points; i++) {
            char t1[40], t2[40];
            ds_strbuf_printf(&c->html, "<tr><td>%s</td>", cell(x[i], t1));
            if (spec.keep_body) {
                ds_strbuf_printf(&c->html, "<td>%s</td>", cell(pts[i].c_s, t1));
            }
            for (size_t j = 0; j < nl; j++) {
                ds_strbuf_printf(&c->html, "<td>%s</td><td>%s</td>", cell(fn[j * spec.points + i], t1),
                                 cell(zt[j * spec.points + i], t2));
            }
            ds_strbuf_printf(&c->html, "</tr>\n");
        }
        ds_strbuf_printf(&c->html, "</table>\n");
    }
    section_end(c);
    free(x);
    free(fn);
    free(zt);
    free(pts);
    progress(c, 1, "vary");
    return st;
}

/* ---- frequency response ---------------------------------------------------------------------------- */

static ds_status do_frf(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_analyses *a = &s->analyses;
    size_t n = a->frf_points, nd = s->n_dampers;
    double *f = malloc(n * sizeof *f);
    double *mag = malloc(4 * nd * n * sizeof *mag), *ph = malloc(nd * n * sizeof *ph);
    ds_frf_point *pts = malloc(n * sizeof *pts);
    if (f == NULL || mag == NULL || ph == NULL || pts == NULL) {
        free(f);
        free(mag);
        free(ph);
        free(pts);
        return oom(c, "frf");
    }
    ds_status st = ds_frf_log_grid(a->frf_fmin_hz, a->frf_fmax_hz, n, f, c->err);
    json_t *o = json_object();
    json_object_set_new(c->root, "frf", o);
    int has_tyre = c->model.has_tyre;
    /* The body coordinate shown: bounce (0), or roll / pitch (1) when a half car is driven in anti-phase. */
    size_t bc = a->frf_anti && c->model.dof == 4 ? 1 : 0;
    /* Four responses per damper: body transmissibility |x/y|, body acceleration |-w^2 x / y|, tyre force
     * (quarter1: none, so suspension travel instead) and phase of the transmissibility. */
    for (size_t i = 0; i < nd && st == DS_OK; i++) {
        ds_damper m[DS_MAX_MOUNTS];
        fill_mounts(c, &s->dampers[i].damper, m);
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
        section(c, "frf", "Frequency response",
                "Analytic response per unit road height of the linearised car: the body peak near 1 Hz and the "
                "wheel-hop peak near 10 Hz; a lower body peak means better motion control, lower acceleration "
                "above 3 Hz better isolation, lower tyre-force peak better road holding.");
        same_linearisation_note(c);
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
        st = figure(c, "frf_bode", &fig,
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
            st = write_csv(c, name, header, cols, 6, n);
        }
        section_end(c);
    }
    free(f);
    free(mag);
    free(ph);
    free(pts);
    progress(c, 1, "frf");
    return st;
}

/* ---- time histories shared by the step and sweep sections ------------------------------------------ */

/* Below this fraction of the largest channel of the same kind the values are the integrator's round-off,
 * not a response: an in-phase step on a symmetric half car leaves roll at 1e-15 rad (exactly zero by
 * construction), which a chart would otherwise autoscale into a curve. */
#define ROUND_OFF_FRACTION 1e-12

/* The kind of a unit with rotation read as translation ("rad/s^2" -> "m/s^2"), so a roll channel is judged
 * against the body's bounce of the same derivative order. */
static void unit_kind(const char *unit, char out[24])
{
    if (strncmp(unit, "rad", 3) == 0) {
        snprintf(out, 24, "m%s", unit + 3);
    } else {
        snprintf(out, 24, "%s", unit);
    }
}

/* 1 when channel name of run ch is round-off zero: its max |value| is at most ROUND_OFF_FRACTION of the
 * largest |value| among the run's channels of the same unit kind (or the channel is all zeros). */
static int round_off_zero(const ds_channels *ch, const char *name)
{
    size_t idx = ds_channels_index(ch, name);
    if (idx == (size_t)-1 || ch->unit[idx] == NULL || ch->unit[idx][0] == '\0') {
        return 0;
    }
    char kind[24], other[24];
    unit_kind(ch->unit[idx], kind);
    double own = 0.0, scale = 0.0;
    for (size_t c = 0; c < ch->n_ch; c++) {
        unit_kind(ch->unit[c] != NULL ? ch->unit[c] : "", other);
        if (strcmp(other, kind) != 0 || strcmp(ch->name[c], "time") == 0) {
            continue;
        }
        const double *x = ch->data + c * ch->n;
        double mx = 0.0;
        for (size_t i = 0; i < ch->n; i++) {
            if (fabs(x[i]) > mx) {
                mx = fabs(x[i]);
            }
        }
        if (c == idx) {
            own = mx;
        }
        if (mx > scale) {
            scale = mx;
        }
    }
    return own == 0.0 || own <= ROUND_OFF_FRACTION * scale;
}

/* The channels shown in time-history figures, in order, those the model records. */
static size_t history_channels(const ds_channels *ch, const char *out[], size_t cap)
{
    static const char *const want[] = {"body_displacement",
                                       "bounce_displacement",
                                       "roll",
                                       "pitch",
                                       "wheel_displacement",
                                       "left_wheel_displacement",
                                       "front_wheel_displacement",
                                       "body_acceleration",
                                       "bounce_acceleration",
                                       "roll_acceleration",
                                       "pitch_acceleration",
                                       "wheel_acceleration",
                                       "left_wheel_acceleration",
                                       "front_wheel_acceleration",
                                       "body_jerk",
                                       "bounce_jerk",
                                       "travel",
                                       "left_travel",
                                       "front_travel"};
    size_t n = 0;
    for (size_t i = 0; i < sizeof want / sizeof want[0] && n < cap; i++) {
        if (ds_channels_get(ch, want[i]) != NULL) {
            out[n++] = want[i];
        }
    }
    return n;
}

static ds_status overlay_figure(rctx *c, const char *name, ds_channels *const runs[], size_t nd, const char *caption,
                                double t_max)
{
    const char *chans[8];
    size_t nc = history_channels(runs[0], chans, 6);
    ds_plot_panel p[8];
    ds_plot_series *series = malloc(nc * nd * sizeof *series + 1);
    char(*titles)[64] = malloc(nc * sizeof *titles + 1), (*ylab)[80] = malloc(nc * sizeof *ylab + 1);
    if (series == NULL || titles == NULL || ylab == NULL) {
        free(series);
        free(titles);
        free(ylab);
        return oom(c, name);
    }
    const double *t = ds_channels_get(runs[0], "time");
    double *zeros = calloc(runs[0]->n + 1, sizeof *zeros); /* drawn for a round-off-zero channel */
    if (zeros == NULL) {
        free(series);
        free(titles);
        free(ylab);
        return oom(c, name);
    }
    for (size_t k = 0; k < nc; k++) {
        ds_plot_panel_init(&p[k]);
        size_t idx = ds_channels_index(runs[0], chans[k]);
        words(chans[k], titles[k], sizeof titles[k]);
        snprintf(ylab[k], sizeof ylab[k], "%s [%s]", chans[k], runs[0]->unit[idx]);
        int all_zero = 1;
        for (size_t i = 0; i < nd; i++) {
            int z = round_off_zero(runs[i], chans[k]) && runs[i]->n <= runs[0]->n;
            all_zero = all_zero && z;
            series[k * nd + i] = (ds_plot_series){c->s->dampers[i].name,
                                                  ds_channels_get(runs[i], "time"),
                                                  z ? zeros : ds_channels_get(runs[i], chans[k]),
                                                  runs[i]->n,
                                                  DS_PLOT_LINE,
                                                  (int)i};
        }
        if (all_zero) {
            size_t len = strlen(titles[k]);
            snprintf(titles[k] + len, sizeof titles[k] - len, " (zero: not excited)");
            p[k].ymin = -1;
            p[k].ymax = 1;
        }
        p[k].title = titles[k];
        p[k].xlabel = "time t [s]";
        p[k].ylabel = ylab[k];
        p[k].series = series + k * nd;
        p[k].n_series = nd;
        p[k].xmax = t_max;
        p[k].legend = k == 0 ? DS_LEGEND_AUTO : DS_LEGEND_NONE;
    }
    ds_plot_figure fig = {p, nc, 2, FIG_W, 330 * (int)((nc + 1) / 2) + 40};
    ds_status st = figure(c, name, &fig, caption);
    (void)t;
    free(zeros);
    free(series);
    free(titles);
    free(ylab);
    return st;
}

/* Damper velocity of each damper over time with its knee velocities drawn and its three regions shaded as
 * bands of velocity (high-speed rebound above the rebound knee, low speed between, high-speed compression
 * below the compression knee); the legend gives the share of the record spent in each (from the recorded
 * region channel, so it is an exact count of samples). */
static ds_status velocity_figure(rctx *c, const char *name, ds_channels *const runs[], size_t nd, double t_max,
                                 const ds_plot_refline *extra, size_t n_extra)
{
    char vname[64], rname[64];
    mount_channel(&c->model, 0, "damper_velocity", vname, sizeof vname);
    mount_channel(&c->model, 0, "damper_region", rname, sizeof rname);
    ds_plot_panel *p = calloc(nd, sizeof *p);
    ds_plot_series *series = calloc(nd, sizeof *series);
    ds_plot_shade *shades = calloc(nd * 3, sizeof *shades);
    ds_plot_refline *lines = calloc(nd * (2 + n_extra), sizeof *lines);
    char(*labels)[3][96] = calloc(nd, sizeof *labels), (*titles)[96] = calloc(nd, sizeof *titles);
    char(*klab)[2][40] = calloc(nd, sizeof *klab);
    ds_status st = DS_OK;
    if (p == NULL || series == NULL || shades == NULL || lines == NULL || labels == NULL || titles == NULL ||
        klab == NULL) {
        st = oom(c, name);
    }
    for (size_t i = 0; i < nd && st == DS_OK; i++) {
        const ds_damper *d = &c->s->dampers[i].damper;
        const double *t = ds_channels_get(runs[i], "time"), *v = ds_channels_get(runs[i], vname);
        const double *reg = ds_channels_get(runs[i], rname);
        ds_plot_panel_init(&p[i]);
        series[i] = (ds_plot_series){"damper velocity", t, v, runs[i]->n, DS_PLOT_LINE, 6};
        size_t nl = 0, nsh = 0;
        for (size_t k = 0; k < n_extra; k++) {
            lines[i * (2 + n_extra) + nl++] = extra[k];
        }
        int knees = isfinite(d->knee_rebound) && isfinite(d->knee_compression) && d->kind != DS_DAMPER_LINEAR &&
                    d->kind != DS_DAMPER_ASYMMETRIC;
        if (knees && v != NULL && reg != NULL) {
            size_t count[DS_REGION_COUNT] = {0};
            for (size_t k = 0; k < runs[i]->n; k++) {
                int r = (int)reg[k];
                if (r >= 0 && r < DS_REGION_COUNT) {
                    count[r]++;
                }
            }
            double total = (double)runs[i]->n;
            snprintf(klab[i][0], sizeof klab[i][0], "knee %.3g m/s", d->knee_rebound);
            snprintf(klab[i][1], sizeof klab[i][1], "knee %.3g m/s", d->knee_compression);
            lines[i * (2 + n_extra) + nl++] = (ds_plot_refline){0, d->knee_rebound, klab[i][0], -1};
            lines[i * (2 + n_extra) + nl++] = (ds_plot_refline){0, d->knee_compression, klab[i][1], -1};
            snprintf(labels[i][0], sizeof labels[i][0], "high-speed rebound: %.1f %% of the time",
                     100 * (double)count[DS_REGION_HS_REBOUND] / total);
            snprintf(labels[i][1], sizeof labels[i][1], "low speed: %.1f %% of the time",
                     100 * (double)(count[DS_REGION_LS_REBOUND] + count[DS_REGION_LS_COMPRESSION]) / total);
            snprintf(labels[i][2], sizeof labels[i][2], "high-speed compression: %.1f %% of the time",
                     100 * (double)count[DS_REGION_HS_COMPRESSION] / total);
            ds_plot_shade *sh = shades + i * 3;
            sh[nsh++] = (ds_plot_shade){-INFINITY, INFINITY, d->knee_rebound, INFINITY, 1, labels[i][0]};
            sh[nsh++] = (ds_plot_shade){-INFINITY, INFINITY, d->knee_compression, d->knee_rebound, 2, labels[i][1]};
            sh[nsh++] = (ds_plot_shade){-INFINITY, INFINITY, -INFINITY, d->knee_compression, 0, labels[i][2]};
            snprintf(titles[i], sizeof titles[i], "Damper velocity: %s", c->s->dampers[i].name);
        } else {
            snprintf(titles[i], sizeof titles[i], "Damper velocity: %s (no knee: one region per direction)",
                     c->s->dampers[i].name);
        }
        p[i].title = titles[i];
        p[i].xlabel = "time t [s]";
        p[i].ylabel = "damper velocity v [m/s]";
        p[i].series = &series[i];
        p[i].n_series = 1;
        p[i].shades = shades + i * 3;
        p[i].n_shades = nsh;
        p[i].lines = lines + i * (2 + n_extra);
        p[i].n_lines = nl;
        p[i].xmax = t_max;
        p[i].legend = DS_LEGEND_AUTO;
    }
    if (st == DS_OK) {
        ds_plot_figure fig = {p, nd, 1, FIG_W, 300 * (int)nd + 40};
        st = figure(c, name, &fig,
                    "Damper velocity over time with the knee velocities dotted; the shaded bands are the high-speed "
                    "rebound (orange), low-speed (green) and high-speed compression (blue) regions, with the share "
                    "of the record spent in each.");
    }
    free(p);
    free(series);
    free(shades);
    free(lines);
    free(labels);
    free(titles);
    free(klab);
    return st;
}

/* ---- step comparison ------------------------------------------------------------------------------ */

static ds_status do_step(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_case *lc = ds_study_find_case(s, s->analyses.step_case);
    size_t nd = s->n_dampers;
    ds_channels *runs[DS_STUDY_MAX_DAMPERS] = {0};
    ds_step_metrics *met = calloc(nd, sizeof *met);
    if (met == NULL) {
        return oom(c, "step");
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
        fill_mounts(c, &s->dampers[i].damper, m);
        st = ds_simulate(&c->model, m, c->model.n_mounts, &lc->road, &lc->sim, &runs[i], c->err);
        if (st == DS_OK) {
            note_velocities(c, runs[i]);
            st = ds_step_metrics_compute(&c->model, runs[i], lc->road.amplitude, &met[i], c->err);
        }
        if (st == DS_OK) {
            json_object_set_new(md, s->dampers[i].name, ds_json_step_metrics(&met[i]));
            char name[DS_STUDY_NAME_MAX + 16];
            snprintf(name, sizeof name, "step_%s.csv", s->dampers[i].name);
            st = write_channels_csv(c, name, runs[i]);
        }
        progress(c, 1, stage);
    }
    if (st == DS_OK) {
        char read[400];
        snprintf(read, sizeof read,
                 "Every damper on the %.3g m step of load case '%s': lower body overshoot and shorter settling "
                 "mean better motion control, lower peak acceleration and jerk a softer first hit, and the wheel "
                 "rows show how quickly the tyre regains steady contact.",
                 lc->road.amplitude, lc->name);
        section(c, "step", "Step comparison", read);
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
        ds_strbuf_printf(&c->html, "<th>%s peak jerk [m/s^3]</th><th>travel min / max [m]</th>"
                                   "<th>damper v min / max [m/s]</th></tr>\n",
                         m0->body[0].name);
        for (size_t i = 0; i < nd; i++) {
            char t1[40], t2[40], t3[40];
            ds_strbuf_printf(&c->html, "<tr><td>");
            sb_html(&c->html, s->dampers[i].name);
            ds_strbuf_printf(&c->html, "</td>");
            for (size_t b = 0; b < met[i].n_bodies && b < DS_MAX_DOF; b++) {
                /* A coordinate the load case leaves at rest (round-off only): "-" for its step shape, 0 for
                 * its peak acceleration, instead of printing 1e-14 noise as a response. */
                int dz = round_off_zero(runs[i], dch[b]), az = round_off_zero(runs[i], ach[b]);
                ds_strbuf_printf(&c->html, "<td>%s</td><td>%s</td><td>%s</td>",
                                 dz ? "-" : cell(met[i].body[b].info.overshoot_pct, t1),
                                 dz ? "-" : cell(met[i].body[b].info.settling_time, t2),
                                 az ? "0" : cell(met[i].body[b].peak_acceleration, t3));
            }
            char t4[40], t5[40], t6[40], t7[40];
            ds_strbuf_printf(&c->html, "<td>%s</td><td>%s / %s</td><td>%s / %s</td></tr>\n",
                      cell(met[i].body[0].peak_jerk, t1), cell(met[i].mount[0].travel_min, t4),
                      cell(met[i].mount[0].travel_max, t5), cell(met[i].mount[0].velocity_min, t6),
                      cell(met[i].mount[0].velocity_max, t7));
        }
        ds_strbuf_printf(&c->html, "</table>\n");
        st = overlay_figure(c, "step_time_histories", runs, nd,
                            "Time histories on the step, all dampers overlaid: displacements, accelerations, jerk "
                            "and suspension travel.",
                            lc->sim.duration);
        if (st == DS_OK) {
            st = velocity_figure(c, "step_damper_velocity", runs, nd, lc->sim.duration, NULL, 0);
        }
        section_end(c);
    }
    for (size_t i = 0; i < nd; i++) {
        ds_channels_free(runs[i]);
    }
    free(met);
    return st;
}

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

static ds_status do_sweep(rctx *c)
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
    mount_channel(&c->model, 0, "damper_velocity", vname, sizeof vname);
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
        fill_mounts(c, &s->dampers[i].damper, m);
        st = ds_simulate(&c->model, m, c->model.n_mounts, road, &lc->sim, &runs[i], c->err);
        if (st != DS_OK) {
            break;
        }
        ds_channels *ch = runs[i];
        note_velocities(c, ch);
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
                st = oom(c, "sweep");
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
                st = oom(c, "sweep");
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
                st = oom(c, "sweep");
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
        json_object_set_new(dj, "band_mean", jmean);         /* the band's mean offset (jacking) */
        json_object_set_new(dj, "mean_removed_rms", jvib);   /* the vibration about that mean */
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
            st = write_channels_csv(c, name, ch);
        }
        progress(c, 1, stage);
    }
    if (st == DS_OK) {
        section(c, "sectors", "Frequency sectors (sine sweep)",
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
        para(c, t);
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
                    sb_html(&c->html, s->dampers[i].name);
                    ds_strbuf_printf(&c->html, "</td><td>%s [%s]</td><td>%s</td>", resp[r], runs[i]->unit[idx],
                                     qname[q]);
                    for (size_t b = 0; b < nb; b++) {
                        char x[40];
                        ds_strbuf_printf(&c->html, "<td>%s</td>", cell(qval[q][b], x));
                    }
                    ds_strbuf_printf(&c->html, "</tr>\n");
                }
            }
        }
        ds_strbuf_printf(&c->html, "</table>\n");
        /* Spectral RMS table: the RMS of the swept-sine estimate |H| over each sector's bins. */
        para(c, "Spectral RMS per sector: RMS of the swept-sine estimate |H(f)| over the sector's frequency bins, "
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
                sb_html(&c->html, s->dampers[i].name);
                ds_strbuf_printf(&c->html, "</td><td>|%s / y| [%s/m]</td>", est_ch[e],
                                 c->model.angular[est_coord[e]] ? "rad" : "m");
                const double *sr = rms + ((e * 2 * nd + i) * nb) * 2 + nb;
                for (size_t b = 0; b < nb; b++) {
                    char x[40];
                    ds_strbuf_printf(&c->html, "<td>%s</td>", cell(sr[b], x));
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
            st = oom(c, "sweep");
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
            st = figure(c, "band_rms", &fig,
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
            st = figure(c, "band_mean", &fig,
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
            st = write_csv(c, "band_rms.csv", header, cols, k, nb);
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
            st = figure(c, "sweep_bode", &fig, cap);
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
            st = velocity_figure(c, "sweep_damper_velocity", runs, nd, lc->sim.duration, edges, ne);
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
            st = write_csv(c, "sweep_estimate.csv", header, cols, 1 + k, nbins);
        }
        section_end(c);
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

/* ---- damper comparison ------------------------------------------------------------------------------ */

static ds_status do_compare(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_analyses *a = &s->analyses;
    const ds_study_case *lc = ds_study_find_case(s, a->compare_case);
    size_t nd = a->n_compare ? a->n_compare : s->n_dampers;
    ds_compare_entry *e = calloc(nd, sizeof *e);
    ds_metric *m = malloc(DS_METRICS_MAX * sizeof *m);
    if (e == NULL || m == NULL) {
        free(e);
        free(m);
        return oom(c, "compare");
    }
    for (size_t i = 0; i < nd; i++) {
        const ds_study_damper *sd = a->n_compare ? ds_study_find_damper(s, a->compare_dampers[i]) : &s->dampers[i];
        snprintf(e[i].name, sizeof e[i].name, "%s", sd->name);
        e[i].damper = sd->damper;
    }
    ds_status st = DS_OK;
    size_t nm = 0;
    if (a->n_responses > 0) {
        for (size_t i = 0; i < a->n_responses && st == DS_OK; i++) {
            st = ds_metric_parse(a->responses[i], &c->model, &lc->road, &m[nm++], c->err);
        }
    } else {
        nm = ds_metrics_all(&c->model, &lc->road, m, DS_METRICS_MAX);
        if (nm > DS_METRICS_MAX) {
            nm = DS_METRICS_MAX;
        }
    }
    ds_compare_result *r = NULL;
    if (st == DS_OK) {
        st = ds_compare_run(&s->vehicle, e, nd, &lc->road, &lc->sim, m, nm, c->opt ? c->opt->threads : 0, &r, c->err);
    }
    free(m);
    free(e);
    if (st != DS_OK) {
        return st;
    }
    json_t *o = json_object();
    json_object_set_new(c->root, "compare", o);
    json_object_set_new(o, "load_case", json_string(lc->name));
    json_object_set_new(o, "baseline", json_string(r->dampers[0].name));
    json_t *jd = json_array();
    for (size_t i = 0; i < r->n_dampers; i++) {
        json_array_append_new(jd, json_string(r->dampers[i].name));
    }
    json_object_set_new(o, "dampers", jd);
    json_t *jm = json_array();
    for (size_t k = 0; k < r->n_metrics; k++) {
        json_t *x = json_object();
        json_object_set_new(x, "name", json_string(r->metrics[k].name));
        json_object_set_new(x, "unit", json_string(r->metrics[k].unit));
        json_object_set_new(x, "values", ds_json_array(r->values + k * r->n_dampers, r->n_dampers));
        json_object_set_new(x, "relative_pct", ds_json_array(r->relative_pct + k * r->n_dampers, r->n_dampers));
        json_object_set_new(x, "best",
                            r->best[k] == DS_COMPARE_NO_BEST ? json_null() : json_string(r->dampers[r->best[k]].name));
        json_t *all = json_array();
        for (size_t i = 0; i < r->n_dampers; i++) {
            if (r->is_best[k * r->n_dampers + i]) {
                json_array_append_new(all, json_string(r->dampers[i].name));
            }
        }
        json_object_set_new(x, "best_all", all);
        json_array_append_new(jm, x);
    }
    json_object_set_new(o, "metrics", jm);
    char read[300];
    snprintf(read, sizeof read,
             "Every metric of load case '%s' for each damper, with its change against the baseline '%s' in %%; "
             "the best value of a row (smallest magnitude, where smaller is better; every tied one) is in bold; "
             "the %% is the change of the magnitude there.",
             lc->name, r->dampers[0].name);
    section(c, "compare", "Damper comparison", read);
    ds_strbuf_printf(&c->html, "<table><tr><th>metric</th><th>unit</th>");
    for (size_t i = 0; i < r->n_dampers; i++) {
        ds_strbuf_printf(&c->html, "<th>");
        sb_html(&c->html, r->dampers[i].name);
        ds_strbuf_printf(&c->html, i ? " (%% vs baseline)</th>" : " (baseline)</th>");
    }
    ds_strbuf_printf(&c->html, "</tr>\n");
    for (size_t k = 0; k < r->n_metrics; k++) {
        char desc[160];
        ds_metric_describe(&r->metrics[k], desc, sizeof desc);
        ds_strbuf_printf(&c->html, "<tr><td title=\"%s\">", r->metrics[k].name);
        sb_html(&c->html, desc);
        ds_strbuf_printf(&c->html, "</td><td>%s</td>", r->metrics[k].unit);
        for (size_t i = 0; i < r->n_dampers; i++) {
            char v[40], pct[40];
            int best = r->is_best[k * r->n_dampers + i]; /* every damper tied for best is bold */
            cell(r->values[k * r->n_dampers + i], v);
            if (i == 0 || !isfinite(r->relative_pct[k * r->n_dampers + i])) {
                ds_strbuf_printf(&c->html, "<td>%s%s%s</td>", best ? "<b>" : "", v, best ? "</b>" : "");
            } else {
                snprintf(pct, sizeof pct, "%+.1f %%", r->relative_pct[k * r->n_dampers + i]);
                ds_strbuf_printf(&c->html, "<td>%s%s (%s)%s</td>", best ? "<b>" : "", v, pct, best ? "</b>" : "");
            }
        }
        ds_strbuf_printf(&c->html, "</tr>\n");
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    /* CSV: one row per metric, values then relative changes. */
    size_t nr = r->n_metrics, ndm = r->n_dampers;
    double *cols = malloc((1 + 2 * ndm) * (nr ? nr : 1) * sizeof *cols);
    const char **header = malloc((1 + 2 * ndm) * sizeof *header);
    char(*text)[DS_STUDY_NAME_MAX + 24] = malloc(2 * ndm * sizeof *text);
    const double **cp = malloc((1 + 2 * ndm) * sizeof *cp);
    if (cols == NULL || header == NULL || text == NULL || cp == NULL) {
        st = oom(c, "compare");
    } else {
        header[0] = NULL; /* the metric name column comes first, as text */
        for (size_t k = 0; k < nr; k++) {
            cols[k] = (double)k;
        }
        cp[0] = cols;
        for (size_t i = 0; i < ndm; i++) {
            snprintf(text[2 * i], sizeof text[0], "%s", r->dampers[i].name);
            snprintf(text[2 * i + 1], sizeof text[0], "%s relative [%%]", r->dampers[i].name);
            header[1 + i] = text[2 * i];
            header[1 + ndm + i] = text[2 * i + 1];
            for (size_t k = 0; k < nr; k++) {
                cols[(1 + i) * nr + k] = r->values[k * ndm + i];
                cols[(1 + ndm + i) * nr + k] = r->relative_pct[k * ndm + i];
            }
            cp[1 + i] = cols + (1 + i) * nr;
            cp[1 + ndm + i] = cols + (1 + ndm + i) * nr;
        }
        const char **labels = malloc(2 * (nr ? nr : 1) * sizeof *labels);
        if (labels == NULL) {
            st = oom(c, "compare");
        } else {
            for (size_t k = 0; k < nr; k++) {
                labels[2 * k] = r->metrics[k].name;
                labels[2 * k + 1] = r->metrics[k].unit;
            }
            static const char *const lab_header[] = {"metric", "unit"};
            st = write_labelled_csv(c, "compare.csv", 2, lab_header, labels, header + 1, cp + 1, 2 * ndm, nr);
            free(labels);
        }
    }
    free(cols);
    free(header);
    free(text);
    free(cp);
    section_end(c);
    ds_compare_result_free(r);
    progress(c, 1, "compare");
    return st;
}

/* ---- DoE -------------------------------------------------------------------------------------------- */

typedef struct doe_relay {
    rctx *c;
    double base;
} doe_relay;

static void doe_progress(void *user, size_t done, size_t total)
{
    doe_relay *r = user;
    if (r->c->opt != NULL && r->c->opt->progress != NULL) {
        double f = (r->base + (double)done) / r->c->total;
        r->c->opt->progress(r->c->opt->progress_user, f > 1 ? 1 : f, "doe");
    }
    (void)total;
}

static ds_status do_doe(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_analyses *a = &s->analyses;
    const ds_study_case *lc = ds_study_find_case(s, a->doe_case);
    /* Factor order HS, LS, KP as thesis Fig. 3.10, so the columns read HS, LS, HS*LS, KP, ... */
    ds_doe_factor f[3];
    char text[3][128];
    snprintf(text[0], sizeof text[0], "hs=%.17g:%.17g", a->doe_hs[0], a->doe_hs[1]);
    snprintf(text[1], sizeof text[1], "ls=%.17g:%.17g", a->doe_ls[0], a->doe_ls[1]);
    snprintf(text[2], sizeof text[2], "knee=%.17g:%.17g", a->doe_knee[0], a->doe_knee[1]);
    ds_status st = DS_OK;
    for (int k = 0; k < 3 && st == DS_OK; k++) {
        st = ds_doe_factor_parse(text[k], s->vehicle.kind, &f[k], c->err);
    }
    /* Base curve: symmetric knee curve at the middle levels (its rebound/compression ratio, 1, is kept). */
    ds_damper_side mid = {0.5 * (a->doe_ls[0] + a->doe_ls[1]), 0.5 * (a->doe_hs[0] + a->doe_hs[1]),
                          0.5 * (a->doe_knee[0] + a->doe_knee[1])};
    if (st == DS_OK) {
        st = ds_damper_knee(&c->doe_mid, &mid, &mid, c->err);
    }
    c->doe_knee_mid = mid.knee;
    ds_metric *m = malloc(DS_METRICS_MAX * sizeof *m);
    if (m == NULL) {
        return oom(c, "doe");
    }
    size_t nm = st == DS_OK ? ds_metrics_default(&c->model, &lc->road, m, DS_METRICS_MAX) : 0;
    if (nm > DS_METRICS_MAX) {
        nm = DS_METRICS_MAX;
    }
    ds_doe_options dopt;
    ds_doe_options_default(&dopt);
    dopt.threads = c->opt ? c->opt->threads : 0;
    dopt.center = a->doe_center;
    doe_relay relay = {c, c->done};
    dopt.progress = doe_progress;
    dopt.progress_user = &relay;
    if (st == DS_OK) {
        st = ds_doe_simulate(f, 3, &s->vehicle, &c->doe_mid, &lc->road, &lc->sim, m, nm, &dopt, &c->doe, c->err);
    }
    free(m);
    if (st != DS_OK) {
        return st;
    }
    c->done += (double)c->doe->n_runs;
    const ds_doe_result *r = c->doe;
    char colname[DS_DOE_MAX_FACTORS * 8][48];
    json_t *o = json_object();
    json_object_set_new(c->root, "doe", o);
    json_object_set_new(o, "load_case", json_string(lc->name));
    json_t *jf = json_array();
    for (size_t k = 0; k < r->k; k++) {
        json_t *e = json_object();
        json_object_set_new(e, "name", json_string(r->factors[k].name));
        json_object_set_new(e, "label", json_string(r->factors[k].label));
        json_object_set_new(e, "low", ds_json_number(r->factors[k].low));
        json_object_set_new(e, "high", ds_json_number(r->factors[k].high));
        json_object_set_new(e, "unit", json_string(r->factors[k].unit));
        json_array_append_new(jf, e);
    }
    json_object_set_new(o, "factors", jf);
    json_t *jc = json_array();
    for (size_t col = 0; col < r->n_columns; col++) {
        ds_doe_column_name(r->factors, r->k, col, colname[col], sizeof colname[col]);
        json_array_append_new(jc, json_string(colname[col]));
    }
    json_object_set_new(o, "columns", jc);
    json_t *jr = json_array();
    for (size_t run = 0; run < r->n_runs; run++) {
        json_t *e = json_object();
        json_object_set_new(e, "settings", ds_json_array(r->settings + run * r->k, r->k));
        json_object_set_new(e, "values", ds_json_array(r->values + run * r->n_responses, r->n_responses));
        json_array_append_new(jr, e);
    }
    json_object_set_new(o, "runs", jr);
    json_t *jresp = json_array();
    for (size_t j = 0; j < r->n_responses; j++) {
        json_t *e = json_object();
        json_object_set_new(e, "name", json_string(r->responses[j].name));
        json_object_set_new(e, "unit", json_string(r->responses[j].unit));
        double eff[DS_DOE_MAX_FACTORS * 8], nrm[DS_DOE_MAX_FACTORS * 8];
        json_t *rk = json_array();
        for (size_t col = 0; col < r->n_columns; col++) {
            eff[col] = r->effects[j * r->n_columns + col].effect;
            nrm[col] = r->effects[j * r->n_columns + col].normalised;
            json_array_append_new(rk, json_integer((json_int_t)r->effects[j * r->n_columns + col].rank));
        }
        json_object_set_new(e, "effects", ds_json_array(eff, r->n_columns));
        json_object_set_new(e, "normalised", ds_json_array(nrm, r->n_columns));
        json_object_set_new(e, "rank", rk);
        json_array_append_new(jresp, e);
    }
    json_object_set_new(o, "responses", jresp);
    if (r->has_center) {
        json_t *ce = json_object();
        json_object_set_new(ce, "settings", ds_json_array(r->center_settings, r->k));
        json_object_set_new(ce, "values", ds_json_array(r->center_values, r->n_responses));
        json_object_set_new(ce, "curvature", ds_json_array(r->curvature, r->n_responses));
        json_object_set_new(o, "center", ce);
    }

    section(c, "doe", "Design of experiments (2^3 full factorial)",
            "Which damper parameter moves each response most, per sector: the longest bar is the factor to tune; "
            "'+' means raising it raises the response (worse for RMS values), '-' that it lowers it.");
    char t[600];
    snprintf(t, sizeof t,
             "Factors: HS slope %g / %g N s/m, LS slope %g / %g N s/m, knee %g / %g m/s (symmetric knee curves), "
             "on load case '%s'. Effect = mean(response | +1) - mean(response | -1); bars are |effect| divided "
             "by the largest of that response, in Pareto order.",
             a->doe_hs[0], a->doe_hs[1], a->doe_ls[0], a->doe_ls[1], a->doe_knee[0], a->doe_knee[1], lc->name);
    para(c, t);
    ds_strbuf_printf(&c->html, "<table><tr><th>response</th><th>unit</th><th>largest effect</th><th>in words</th></tr>\n");
    for (size_t j = 0; j < r->n_responses; j++) {
        size_t order[DS_DOE_MAX_FACTORS * 8];
        ds_doe_pareto_order(r, j, order, r->n_columns, NULL);
        char words_buf[256], x[40];
        ds_doe_sign_text(r, j, order[0], words_buf, sizeof words_buf);
        ds_strbuf_printf(&c->html, "<tr><td>%s</td><td>%s</td><td>%s = %s</td><td>", r->responses[j].name,
                  r->responses[j].unit, colname[order[0]], cell(r->effects[j * r->n_columns + order[0]].effect, x));
        sb_html(&c->html, words_buf);
        ds_strbuf_printf(&c->html, "</td></tr>\n");
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    /* Pareto charts: one figure per response channel, one panel per band (or per key for steps). */
    size_t j0 = 0;
    while (j0 < r->n_responses && st == DS_OK) {
        size_t j1 = j0;
        while (j1 < r->n_responses && strcmp(r->responses[j1].channel, r->responses[j0].channel) == 0 && j1 - j0 < 6) {
            j1++;
        }
        size_t np = j1 - j0;
        ds_plot_panel p[6];
        ds_plot_bars bars[6];
        double vals[6][DS_DOE_MAX_FACTORS * 8];
        char glab[6][DS_DOE_MAX_FACTORS * 8][56];
        const char *gptr[6][DS_DOE_MAX_FACTORS * 8];
        int bcol[6][DS_DOE_MAX_FACTORS * 8];
        char titles[6][128];
        for (size_t q = 0; q < np; q++) {
            size_t j = j0 + q;
            size_t order[DS_DOE_MAX_FACTORS * 8];
            ds_doe_pareto_order(r, j, order, r->n_columns, NULL);
            for (size_t col = 0; col < r->n_columns; col++) {
                const ds_doe_effect *e = &r->effects[j * r->n_columns + order[col]];
                vals[q][col] = e->normalised;
                bcol[q][col] = e->effect > 0 ? 1 : 0; /* raises the response: orange; lowers it: blue */
                snprintf(glab[q][col], sizeof glab[q][col], "%s %s", colname[order[col]], e->effect > 0 ? "+" : "-");
                gptr[q][col] = glab[q][col];
            }
            bars[q] = (ds_plot_bars){r->n_columns, gptr[q], 1, NULL, vals[q], bcol[q]};
            ds_plot_panel_init(&p[q]);
            ds_metric_describe(&r->responses[j], titles[q], sizeof titles[q]);
            p[q].title = titles[q];
            p[q].ylabel = "|effect| / largest [-]";
            p[q].xlabel = "";
            p[q].bars = &bars[q];
            p[q].ymax = 1.05;
            p[q].legend = DS_LEGEND_NONE;
        }
        char name[96], cap[200];
        snprintf(name, sizeof name, "pareto_%s", r->responses[j0].channel);
        snprintf(cap, sizeof cap,
                 "Pareto charts of %s: normalised |effect| per column; orange bars (+) raise the "
                 "response, blue bars (-) lower it.",
                 r->responses[j0].channel);
        ds_plot_figure fig = {p, np, np > 1 ? 2 : 1, FIG_W, 330 * (int)((np + 1) / 2) + 40};
        st = figure(c, name, &fig, cap);
        j0 = j1;
    }
    if (st == DS_OK) {
        /* Effects table as CSV: one row per response, one column per design column. */
        size_t nr = r->n_responses, ncol = r->n_columns;
        double *cols = malloc((ncol + 1) * (nr ? nr : 1) * sizeof *cols);
        if (cols == NULL) {
            return oom(c, "doe");
        }
        const char *header[DS_DOE_MAX_FACTORS * 8 + 1];
        const double *cp[DS_DOE_MAX_FACTORS * 8 + 1];
        header[0] = NULL; /* the response name column comes first, as text */
        const char **labels = malloc(2 * (nr ? nr : 1) * sizeof *labels);
        if (labels == NULL) {
            free(cols);
            return oom(c, "doe");
        }
        for (size_t j = 0; j < nr; j++) {
            labels[2 * j] = r->responses != NULL ? r->responses[j].name : "";
            labels[2 * j + 1] = r->responses != NULL ? r->responses[j].unit : "";
            cols[j] = (double)j;
            for (size_t col = 0; col < ncol; col++) {
                cols[(col + 1) * nr + j] = r->effects[j * ncol + col].effect;
            }
        }
        for (size_t col = 0; col <= ncol; col++) {
            cp[col] = cols + col * nr;
            if (col > 0) {
                header[col] = colname[col - 1];
            }
        }
        static const char *const lab_header[] = {"response", "unit (of the response and its effects)"};
        st = write_labelled_csv(c, "doe_effects.csv", 2, lab_header, labels, header + 1, cp + 1, ncol, nr);
        /* The full effects table on the page too (doe_effects.csv): every column's effect per response. */
        para(c, "Every effect (doe_effects.csv): mean(response | +1) - mean(response | -1) per design column, in "
                "the response's unit.");
        ds_strbuf_printf(&c->html, "<table><tr><th>response</th><th>unit</th>");
        for (size_t col = 0; col < ncol; col++) {
            ds_strbuf_printf(&c->html, "<th>%s</th>", colname[col]);
        }
        ds_strbuf_printf(&c->html, "</tr>\n");
        for (size_t j = 0; j < nr; j++) {
            ds_strbuf_printf(&c->html, "<tr><td>%s</td><td>%s</td>", labels[2 * j], labels[2 * j + 1]);
            for (size_t col = 0; col < ncol; col++) {
                char x[40];
                ds_strbuf_printf(&c->html, "<td>%s</td>", cell(cols[(col + 1) * nr + j], x));
            }
            ds_strbuf_printf(&c->html, "</tr>\n");
        }
        ds_strbuf_printf(&c->html, "</table>\n");
        free(labels);
        free(cols);
    }
    if (st == DS_OK) {
        /* The run table: factor settings then every response, one row per run in Yates order. */
        size_t nc = r->k + r->n_responses, nrun = r->n_runs;
        double *cols = malloc(nc * nrun * sizeof *cols);
        const char **header = malloc(nc * sizeof *header);
        const double **cp = malloc(nc * sizeof *cp);
        char(*heads)[DS_METRIC_NAME_MAX + 40] = malloc(nc * sizeof *heads);
        if (cols == NULL || header == NULL || cp == NULL || heads == NULL) {
            st = oom(c, "doe");
        }
        for (size_t j = 0; j < nc && st == DS_OK; j++) {
            if (j < r->k) {
                snprintf(heads[j], sizeof heads[j], "%s [%s]", r->factors[j].name, r->factors[j].unit);
            } else {
                snprintf(heads[j], sizeof heads[j], "%s [%s]", r->responses[j - r->k].name,
                         r->responses[j - r->k].unit);
            }
            header[j] = heads[j];
            for (size_t run = 0; run < nrun; run++) {
                cols[j * nrun + run] =
                    j < r->k ? r->settings[run * r->k + j] : r->values[run * r->n_responses + (j - r->k)];
            }
            cp[j] = cols + j * nrun;
        }
        if (st == DS_OK) {
            st = write_csv(c, "doe_runs.csv", header, cp, nc, nrun);
        }
        if (st == DS_OK) {
            /* The run table on the page (doe_runs.csv), transposed to fit: one column per run. */
            para(c, "Run table (doe_runs.csv): the factor settings and every response of each run, in Yates order.");
            ds_strbuf_printf(&c->html, "<table><tr><th>factor / response</th>");
            for (size_t run = 0; run < nrun; run++) {
                ds_strbuf_printf(&c->html, "<th>run %zu</th>", run + 1);
            }
            ds_strbuf_printf(&c->html, "</tr>\n");
            for (size_t j = 0; j < nc; j++) {
                ds_strbuf_printf(&c->html, "<tr><td>");
                sb_html(&c->html, heads[j]);
                ds_strbuf_printf(&c->html, "</td>");
                for (size_t run = 0; run < nrun; run++) {
                    char x[40];
                    ds_strbuf_printf(&c->html, "<td>%s</td>", cell(cols[j * nrun + run], x));
                }
                ds_strbuf_printf(&c->html, "</tr>\n");
            }
            ds_strbuf_printf(&c->html, "</table>\n");
        }
        free(cols);
        free(header);
        free(cp);
        free(heads);
    }
    section_end(c);
    return st;
}

/* ---- matching ---------------------------------------------------------------------------------------- */

static ds_status do_match(rctx *c)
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
        return oom(c, "match");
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
                    fill_mounts(c, &m->damper, dm);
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
        section(c, "match", "Response matching", read);
        ds_strbuf_printf(&c->html, "<table><tr><th>m_s' / m_s</th><th>k' [N/m]</th><th>c' [N s/m]</th><th>gain [-]</th>"
                            "<th>body zeta</th><th>wheel-hop zeta ref / new</th><th>body RMS diff (step) [-]</th>"
                            "<th>wheel RMS diff (step) [-]</th></tr>\n");
        for (size_t i = 0; i < n; i++) {
            char t[9][40]; /* one buffer per cell: a shared one would print its last value twice */
            ds_strbuf_printf(&c->html,
                      "<tr><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s / %s</td>"
                      "<td>%s</td><td>%s</td></tr>\n",
                      cell(col[i], t[0]), cell(col[n + i], t[1]), cell(col[2 * n + i], t[2]), cell(res[i].gain, t[3]),
                      cell(col[3 * n + i], t[4]), cell(col[4 * n + i], t[5]), cell(col[5 * n + i], t[6]),
                      cell(col[6 * n + i], t[7]), cell(col[7 * n + i], t[8]));
            if (!reached[i]) {
                para(c, why[i]);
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
            nruns++;
        }
        if (nruns > 0) {
            ds_plot_panel_init(&p[3]);
            ds_plot_panel_init(&p[4]);
            p[3].title = "Body displacement of the matched cars (step)";
            p[3].xlabel = "time t [s]";
            p[3].ylabel = "x_body [m]";
            p[3].series = bs;
            p[3].n_series = nruns;
            p[3].xmax = step->sim.duration < 2 ? step->sim.duration : 2;
            p[3].legend = DS_LEGEND_BOTTOM_RIGHT;
            p[4].title = "Wheel displacement of the matched cars (step)";
            p[4].xlabel = "time t [s]";
            p[4].ylabel = "x_wheel [m]";
            p[4].series = ws;
            p[4].n_series = nruns;
            p[4].xmax = step->sim.duration < 2 ? step->sim.duration : 1;
            p[4].legend = DS_LEGEND_NONE;
            np = 5;
        }
        ds_plot_figure fig = {p, np, 2, FIG_W, np > 3 ? 1000 : 680};
        st = figure(c, "matching", &fig,
                    "Matched spring rate and damping against the sprung-mass ratio, the damping ratios they give, and "
                    "the step responses of the matched cars.");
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
            st = write_csv(c, "matching.csv", header, cp, 8, n);
        }
        section_end(c);
    }
    for (size_t i = 0; i < n; i++) {
        ds_channels_free(runs[i]);
    }
    free(res);
    free(reached);
    free(why);
    free(col);
    progress(c, (double)n, "match");
    return st;
}

/* ---- requirement chart (thesis Fig. 5.1) ------------------------------------------------------------- */

/* Index of the DoE response CHANNEL.time_rms over [lo, hi), or (size_t)-1. */
static size_t find_response(const ds_doe_result *r, const char *channel, double lo, double hi)
{
    for (size_t j = 0; j < r->n_responses; j++) {
        const ds_metric *m = &r->responses[j];
        if (strcmp(m->channel, channel) == 0 && strcmp(m->key, "time_rms") == 0 && m->has_band && m->lo_hz == lo &&
            m->hi_hz == hi) {
            return j;
        }
    }
    return (size_t)-1;
}

static ds_status do_requirement(rctx *c)
{
    const ds_doe_result *r = c->doe;
    const ds_study_case *lc = ds_study_find_case(c->s, c->s->analyses.doe_case);
    if (r == NULL || lc->road.kind != DS_ROAD_SWEEP) {
        section(c, "requirement", "Damping requirement (thesis Fig. 5.1)",
                "Needs a DoE on a sweep load case: not part of this study.");
        section_end(c);
        return DS_OK;
    }
    /* Bands of the DoE responses, in order of appearance. */
    double lo[DS_BANDS_MAX], hi[DS_BANDS_MAX];
    size_t nb = 0;
    for (size_t j = 0; j < r->n_responses && nb < DS_BANDS_MAX; j++) {
        const ds_metric *m = &r->responses[j];
        int seen = !m->has_band;
        for (size_t b = 0; b < nb && !seen; b++) {
            seen = lo[b] == m->lo_hz && hi[b] == m->hi_hz;
        }
        if (!seen) {
            lo[nb] = m->lo_hz;
            hi[nb] = m->hi_hz;
            nb++;
        }
    }
    /* Judging rule (thesis 4.3 and 5.6): the body by its displacement RMS below 3 Hz (motion control) and by
     * its acceleration RMS above (isolation); the wheel by its displacement RMS (road holding). In each
     * sector the LS effect says what the low-speed slope should do and the HS effect what the high-speed
     * slope should do: a negative effect (raising the slope lowers the RMS) means that mass wants more. */
    char body_d[48], body_a[48], wheel_d[48];
    snprintf(body_d, sizeof body_d, "%s_displacement", c->model.coord[0]);
    snprintf(body_a, sizeof body_a, "%s_acceleration", c->model.coord[0]);
    int has_wheel = c->model.has_tyre && c->model.dof > 1;
    snprintf(wheel_d, sizeof wheel_d, "%s_displacement", has_wheel ? c->model.coord[c->model.wheel_dof[0]] : "");
    enum { COL_HS = 0, COL_LS = 1 }; /* factor order HS, LS, KP */
    double eff[DS_BANDS_MAX][2][2];  /* [band][body, wheel][LS, HS] */
    json_t *o = json_array();
    for (size_t b = 0; b < nb; b++) {
        size_t jb = find_response(r, hi[b] <= 3 ? body_d : body_a, lo[b], hi[b]);
        size_t jw = has_wheel ? find_response(r, wheel_d, lo[b], hi[b]) : (size_t)-1;
        for (int f = 0; f < 2; f++) {
            size_t col = f == 0 ? COL_LS : COL_HS;
            eff[b][0][f] = jb != (size_t)-1 ? r->effects[jb * r->n_columns + col].effect : NAN;
            eff[b][1][f] = jw != (size_t)-1 ? r->effects[jw * r->n_columns + col].effect : NAN;
        }
        json_t *e = json_object();
        json_object_set_new(e, "band_hz", ds_json_array((double[]){lo[b], hi[b]}, 2));
        static const char *const who[2] = {"body", "wheel"};
        for (int w = 0; w < 2; w++) {
            json_t *x = json_object();
            json_object_set_new(x, "response",
                                w == 0 ? json_string(hi[b] <= 3 ? body_d : body_a)
                                       : (has_wheel ? json_string(wheel_d) : json_null()));
            json_object_set_new(x, "ls_effect", ds_json_number(eff[b][w][0]));
            json_object_set_new(x, "hs_effect", ds_json_number(eff[b][w][1]));
            json_object_set_new(x, "ls_wants",
                                isfinite(eff[b][w][0]) ? json_string(eff[b][w][0] < 0 ? "more" : "less") : json_null());
            json_object_set_new(x, "hs_wants",
                                isfinite(eff[b][w][1]) ? json_string(eff[b][w][1] < 0 ? "more" : "less") : json_null());
            json_object_set_new(e, who[w], x);
        }
        json_array_append_new(o, e);
    }
    json_object_set_new(c->root, "requirement", o);
    section(c, "requirement", "Damping requirement (thesis Fig. 5.1)",
            "Per frequency sector, the F-v curve the body (green) and the wheel (red, dashed) would each prefer "
            "against the DoE centre curve (grey): above it = more damping in that speed range, below = less; "
            "where green and red part, a passive damper must compromise.");
    para(c, "Rule: the body is judged by its displacement RMS below 3 Hz and its acceleration RMS above, the wheel by "
            "its displacement RMS; in each sector the DoE effect of the LS slope sets the low-speed part (|v| below "
            "the centre knee) and the effect of the HS slope the high-speed part; a negative effect means more "
            "damping helps. The 30 % change of slope is schematic: only above/below carries meaning.");
    ds_strbuf_printf(&c->html, "<table><tr><th>sector</th><th>body response</th><th>body LS effect</th><th>body HS effect</th>"
                        "<th>body wants (LS / HS)</th><th>wheel LS effect</th><th>wheel HS effect</th>"
                        "<th>wheel wants (LS / HS)</th></tr>\n");
    for (size_t b = 0; b < nb; b++) {
        char t[4][40];
        ds_strbuf_printf(&c->html,
                  "<tr><td>%g-%g Hz</td><td>%s</td><td>%s</td><td>%s</td><td>%s / %s</td><td>%s</td>"
                  "<td>%s</td><td>%s / %s</td></tr>\n",
                  lo[b], hi[b], hi[b] <= 3 ? body_d : body_a, cell(eff[b][0][0], t[0]), cell(eff[b][0][1], t[1]),
                  isfinite(eff[b][0][0]) ? (eff[b][0][0] < 0 ? "more" : "less") : "-",
                  isfinite(eff[b][0][1]) ? (eff[b][0][1] < 0 ? "more" : "less") : "-", cell(eff[b][1][0], t[2]),
                  cell(eff[b][1][1], t[3]), isfinite(eff[b][1][0]) ? (eff[b][1][0] < 0 ? "more" : "less") : "-",
                  isfinite(eff[b][1][1]) ? (eff[b][1][1] < 0 ? "more" : "less") : "-");
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    /* One F-v panel per sector: the centre curve and each mass's preferred curve, whose low-speed slope is
     * the centre's times 1.3 (more) or 0.7 (less) and whose high-speed slope likewise, continuous at the knee. */
    enum { NV = 241 };
    const ds_damper *mid = &c->doe_mid;
    double knee = c->doe_knee_mid, vmax = 3 * knee;
    double v[NV], fref[NV];
    for (size_t k = 0; k < NV; k++) {
        v[k] = -vmax + 2 * vmax * (double)k / (NV - 1);
        fref[k] = ds_damper_force(mid, v[k]);
    }
    double(*freq)[2][NV] = calloc(nb, sizeof *freq);
    ds_plot_panel *p = calloc(nb, sizeof *p);
    ds_plot_series(*se)[3] = calloc(nb, sizeof *se);
    char(*titles)[48] = calloc(nb, sizeof *titles);
    if (freq == NULL || p == NULL || se == NULL || titles == NULL) {
        free(freq);
        free(p);
        free(se);
        free(titles);
        return oom(c, "requirement");
    }
    ds_plot_refline knees[2] = {{1, knee, "knee", -1}, {1, -knee, "knee", -1}};
    for (size_t b = 0; b < nb; b++) {
        for (int w = 0; w < 2; w++) {
            double g_ls = isfinite(eff[b][w][0]) ? (eff[b][w][0] < 0 ? 1.3 : 0.7) : NAN;
            double g_hs = isfinite(eff[b][w][1]) ? (eff[b][w][1] < 0 ? 1.3 : 0.7) : NAN;
            for (size_t k = 0; k < NV; k++) {
                double a = fabs(v[k]), sgn = v[k] < 0 ? -1 : 1;
                double f = a <= knee ? g_ls * mid->rebound.ls * a
                                     : g_ls * mid->rebound.ls * knee + g_hs * mid->rebound.hs * (a - knee);
                freq[b][w][k] = sgn * f;
            }
        }
        se[b][0] = (ds_plot_series){"DoE centre curve", v, fref, NV, DS_PLOT_LINE, 7};
        se[b][1] = (ds_plot_series){"body wants", v, freq[b][0], NV, DS_PLOT_LINE, 2};
        se[b][2] = (ds_plot_series){"wheel wants", v, freq[b][1], has_wheel ? NV : 0, DS_PLOT_DASH, 1};
        ds_plot_panel_init(&p[b]);
        snprintf(titles[b], sizeof titles[b], "sector %g-%g Hz", lo[b], hi[b]);
        p[b].title = titles[b];
        p[b].xlabel = "damper velocity v [m/s]";
        p[b].ylabel = "damper force F [N]";
        p[b].series = se[b];
        p[b].n_series = 3;
        p[b].lines = knees;
        p[b].n_lines = 2;
        p[b].legend = b == 0 ? DS_LEGEND_TOP_LEFT : DS_LEGEND_NONE;
    }
    ds_plot_figure fig = {p, nb, nb > 1 ? 2 : 1, FIG_W, 360 * (int)((nb + 1) / 2) + 40};
    ds_status st = figure(c, "requirement", &fig,
                          "Requirement chart per frequency sector: green above the grey curve = the body wants more "
                          "damping in that speed range, below = less; red dashed likewise for the wheel.");
    free(freq);
    free(p);
    free(se);
    free(titles);
    section_end(c);
    progress(c, 1, "requirement");
    return st;
}

/* ---- folder handling ------------------------------------------------------------------------------------ */

/* Remove a flat folder we made (files only, no recursion). */
static void remove_flat(const char *dir)
{
    DIR *d = opendir(dir);
    if (d != NULL) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
                continue;
            }
            char p[4400];
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            remove(p);
        }
        closedir(d);
    }
    rmdir(dir);
}

/* May an existing dir be replaced? Only an empty folder or one holding results.json. */
static ds_status check_target(const char *dir, int *exists, ds_error *err)
{
    struct stat sb;
    *exists = 0;
    if (stat(dir, &sb) != 0) {
        return DS_OK;
    }
    if (!S_ISDIR(sb.st_mode)) {
        return ds_error_set(err, DS_EINVAL, "output", NAN, "output '%s' exists and is not a folder", dir);
    }
    *exists = 1;
    char p[4200];
    snprintf(p, sizeof p, "%s/results.json", dir);
    if (stat(p, &sb) == 0) {
        return DS_OK;
    }
    DIR *d = opendir(dir);
    int empty = 1;
    if (d != NULL) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
                empty = 0;
            }
        }
        closedir(d);
    }
    if (!empty) {
        return ds_error_set(err, DS_EINVAL, "output", NAN,
                            "output folder '%s' exists and is not a dampspec output (no results.json): choose "
                            "another folder with -o, or empty it",
                            dir);
    }
    return DS_OK;
}

/* ---- the page ------------------------------------------------------------------------------------------- */

static const char css[] =
    "body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,'DejaVu Sans',sans-serif;max-width:1240px;"
    "margin:2em auto;padding:0 1em;color:#1a1a1a;line-height:1.45}"
    "h1{font-size:1.7em;margin-bottom:.2em}h2{border-bottom:2px solid #0072b2;padding-bottom:.2em;margin-top:2em}"
    "p.read{font-style:italic;color:#333;background:#f3f7fb;border-left:4px solid #0072b2;padding:.4em .8em}"
    "table{border-collapse:collapse;margin:.8em 0;font-size:.92em}"
    "th,td{border:1px solid #ccc;padding:.25em .6em;text-align:right}th{background:#f0f0f0}"
    "td:first-child,th:first-child{text-align:left}code{font-size:.9em}"
    "figure{margin:1em 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}"
    "figcaption{font-size:.9em;color:#444}nav a{margin-right:1em}.meta{color:#555}";

static void page_head(rctx *c)
{
    const ds_study *s = c->s;
    ds_strbuf_printf(&c->html, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>");
    sb_html(&c->html, s->title);
    ds_strbuf_printf(&c->html, "</title><style>%s</style></head><body>\n<h1>", css);
    sb_html(&c->html, s->title);
    ds_strbuf_printf(&c->html, "</h1>\n<p class=\"meta\">dampspec report of ");
    sb_html(&c->html, s->source);
    ds_strbuf_printf(&c->html, ". Every number here is also in results.json; SI units throughout.</p>\n");
    if (s->description[0] != '\0') {
        para(c, s->description);
    }
    const ds_study_analyses *a = &s->analyses;
    ds_strbuf_printf(&c->html, "<nav><a href=\"#vehicle\">vehicle</a><a href=\"#dampers\">dampers</a>");
    if (a->modes) {
        ds_strbuf_printf(&c->html, "<a href=\"#modes\">modes</a>");
    }
    if (a->vary) {
        ds_strbuf_printf(&c->html, "<a href=\"#vary\">parameter study</a>");
    }
    if (a->frf) {
        ds_strbuf_printf(&c->html, "<a href=\"#frf\">frequency response</a>");
    }
    if (a->step) {
        ds_strbuf_printf(&c->html, "<a href=\"#step\">step</a>");
    }
    if (a->compare) {
        ds_strbuf_printf(&c->html, "<a href=\"#compare\">comparison</a>");
    }
    if (a->sweep) {
        ds_strbuf_printf(&c->html, "<a href=\"#sectors\">sectors</a>");
    }
    if (a->doe) {
        ds_strbuf_printf(&c->html, "<a href=\"#doe\">DoE</a>");
    }
    if (a->match) {
        ds_strbuf_printf(&c->html, "<a href=\"#match\">matching</a>");
    }
    if (a->doe) {
        ds_strbuf_printf(&c->html, "<a href=\"#requirement\">requirement</a>");
    }
    ds_strbuf_printf(&c->html, "</nav>\n");
}

static json_t *cases_json(const ds_study *s)
{
    json_t *o = json_object();
    for (size_t i = 0; i < s->n_cases; i++) {
        const ds_study_case *lc = &s->cases[i];
        const ds_road *r = &lc->road;
        json_t *e = json_object();
        if (r->kind == DS_ROAD_STEP) {
            json_object_set_new(e, "kind", json_string("step"));
            json_object_set_new(e, "amplitude", ds_json_number(r->amplitude));
            json_object_set_new(e, "ramp", ds_json_number(r->ramp));
        } else if (r->kind == DS_ROAD_SWEEP) {
            json_object_set_new(e, "kind", json_string("sweep"));
            json_object_set_new(e, "f0_hz", ds_json_number(r->f0_hz));
            json_object_set_new(e, "f1_hz", ds_json_number(r->f1_hz));
            json_object_set_new(e, "sweep_time", ds_json_number(r->sweep_time));
            json_object_set_new(e, "law", json_string(r->law == DS_SWEEP_LOG ? "log" : "linear"));
            if (r->amplitude_law == DS_AMPLITUDE_VELOCITY) {
                json_object_set_new(e, "velocity", ds_json_number(r->velocity));
            } else {
                json_object_set_new(e, "amplitude", ds_json_number(r->amplitude));
            }
        } else {
            json_object_set_new(e, "kind", json_string("profile"));
            json_object_set_new(e, "file", json_string(lc->profile_path));
            json_object_set_new(e, "points", json_integer((json_int_t)r->n));
        }
        json_object_set_new(e, "anti_phase", json_boolean(r->anti_phase));
        json_object_set_new(e, "duration", ds_json_number(lc->sim.duration));
        json_object_set_new(e, "rate", ds_json_number(lc->sim.rate));
        json_object_set_new(o, lc->name, e);
    }
    return o;
}

void ds_report_options_default(ds_report_options *opt)
{
    memset(opt, 0, sizeof *opt);
}

static ds_status run_all(rctx *c)
{
    const ds_study_analyses *a = &c->s->analyses;
    ds_status st = ds_model_build(&c->model, &c->s->vehicle, c->err);
    page_head(c);
    if (st == DS_OK) {
        st = do_vehicle(c);
    }
    if (st == DS_OK) {
        st = do_dampers(c);
        progress(c, 1, "dampers");
    }
    json_object_set_new(c->root, "load_cases", cases_json(c->s));
    /* Thesis order: modes (and their parameter study), frequency response, step comparison (and the full
     * metric comparison), sectors, DoE, matching, requirement chart. */
    if (st == DS_OK && a->modes) {
        st = do_modes(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "modes");
        }
    }
    if (st == DS_OK && a->vary) {
        st = do_vary(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "vary");
        }
    }
    if (st == DS_OK && a->frf) {
        st = do_frf(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "frf");
        }
    }
    if (st == DS_OK && a->step) {
        st = do_step(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "step");
        }
    }
    if (st == DS_OK && a->compare) {
        st = do_compare(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "compare");
        }
    }
    if (st == DS_OK && a->sweep) {
        st = do_sweep(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "sweep");
        }
    }
    if (st == DS_OK && a->doe) {
        st = do_doe(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "doe");
        }
    }
    if (st == DS_OK && a->match) {
        st = do_match(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "match");
        }
    }
    if (st == DS_OK && a->doe) {
        st = do_requirement(c);
        if (st != DS_OK) {
            ds_error_prefix(c->err, "requirement");
        }
    }
    if (st == DS_OK) {
        st = fv_figure(c);
    }
    ds_strbuf_printf(&c->html, "<footer class=\"meta\"><p>Files in this folder: results.json (every number), CSV tables "
                        "and time series, PNG/SVG plots. Made by dampspec.</p></footer>\n</body></html>\n");
    if (st == DS_OK && c->html.failed) {
        st = oom(c, "report");
    }
    return st;
}

static double total_units(const ds_study *s)
{
    const ds_study_analyses *a = &s->analyses;
    double t = 2;
    t += a->modes ? 1 : 0;
    t += a->vary ? 1 : 0;
    t += a->frf ? 1 : 0;
    t += a->step ? (double)s->n_dampers : 0;
    t += a->sweep ? (double)s->n_dampers : 0;
    t += a->compare ? 1 : 0;
    t += a->doe ? 9 : 0;
    t += a->match ? (double)a->n_ratios : 0;
    return t + 1;
}

ds_status ds_report_run(const ds_study *study, const char *dir, const ds_report_options *opt, ds_error *err)
{
    if (study == NULL) {
        return ds_error_set(err, DS_EINVAL, "study", NAN, "report: no study given");
    }
    if (dir == NULL || dir[0] == '\0') {
        dir = study->output_folder;
    }
    if (strlen(dir) > 3000) {
        return ds_error_set(err, DS_EINVAL, "output", NAN, "output folder name of %zu characters is too long",
                            strlen(dir));
    }
    /* "out/" names the folder out: without the slash, so the temporary is its sibling, not its child. */
    char name[3001];
    snprintf(name, sizeof name, "%s", dir);
    for (size_t n = strlen(name); n > 1 && name[n - 1] == '/'; n--) {
        name[n - 1] = '\0';
    }
    dir = name;
    if (strcmp(dir, "/") == 0 || strcmp(dir, ".") == 0 || strcmp(dir, "..") == 0) {
        return ds_error_set(err, DS_EINVAL, "output", NAN, "output folder '%s': choose a folder of its own", dir);
    }
    int exists = 0;
    ds_status st = check_target(dir, &exists, err);
    if (st != DS_OK) {
        return st;
    }
    rctx *c = calloc(1, sizeof *c);
    if (c == NULL) {
        return ds_error_set(err, DS_ENOMEM, "report", NAN, "report: out of memory");
    }
    c->s = study;
    c->opt = opt;
    c->err = err;
    c->total = total_units(study);
    /* The temporary folder is a sibling of dir, so the final rename stays on one file system. */
    snprintf(c->dir, sizeof c->dir, "%s.tmp-XXXXXX", dir);
    if (mkdtemp(c->dir) == NULL) {
        int e = errno;
        free(c);
        return ds_error_set(err, DS_EIO, "output", NAN, "cannot create a temporary folder beside '%s': %s", dir,
                            strerror(e));
    }
    chmod(c->dir, 0755); /* mkdtemp makes it private; the output is an ordinary folder */
    c->root = json_object();
    c->files = json_array();
    json_t *meta = json_object();
    json_object_set_new(meta, "title", json_string(study->title));
    json_object_set_new(meta, "description", json_string(study->description));
    json_object_set_new(meta, "source", json_string(study->source));
    json_object_set_new(c->root, "study", meta);
    st = run_all(c);
    if (st == DS_OK) {
        char p[4200];
        path_of(c, "report.html", p, sizeof p);
        FILE *f = fopen(p, "w");
        if (f == NULL || fwrite(c->html.s, 1, c->html.len, f) != c->html.len) {
            st = ds_error_set(err, DS_EIO, "output", NAN, "cannot write '%s'", p);
        }
        if (f != NULL && fclose(f) != 0 && st == DS_OK) {
            st = ds_error_set(err, DS_EIO, "output", NAN, "cannot write '%s'", p);
        }
        note_file(c, "report.html");
    }
    if (st == DS_OK) {
        note_file(c, "results.json");
        json_object_set_new(c->root, "files", c->files);
        c->files = NULL;
        char p[4200];
        path_of(c, "results.json", p, sizeof p);
        st = ds_json_dump_file(p, c->root, err);
    }
    if (st == DS_OK) {
        /* Swap: an old output moves aside (rename onto a fresh empty folder), the new one takes its name,
         * then the old one is removed. */
        char old[4200] = "";
        if (exists) {
            snprintf(old, sizeof old, "%s.old-XXXXXX", dir);
            if (mkdtemp(old) == NULL || rename(dir, old) != 0) {
                st = ds_error_set(err, DS_EIO, "output", NAN, "cannot move the old '%s' aside: %s", dir,
                                  strerror(errno));
                if (old[0] != '\0') {
                    rmdir(old);
                }
            }
        }
        if (st == DS_OK && rename(c->dir, dir) != 0) {
            st = ds_error_set(err, DS_EIO, "output", NAN, "cannot rename '%s' to '%s': %s", c->dir, dir,
                              strerror(errno));
            if (exists) {
                rename(old, dir);
            }
        } else if (st == DS_OK && exists) {
            remove_flat(old);
        }
    }
    if (st != DS_OK) {
        remove_flat(c->dir);
    }
    c->done = c->total; /* finished (or given up): the bar ends full either way */
    progress(c, 0, "done");
    json_decref(c->root);
    json_decref(c->files);
    free(c->html.s);
    ds_doe_result_free(c->doe);
    free(c);
    return st;
}
