/* report_tables.c: the report's tables: table cells (5 significant digits) and its CSV files (numeric
 * tables, tables with named rows, run channels), each written only when CSV is an output format.
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"
#include <dampspec/number_text.h>

/* ---- numbers ------------------------------------------------------------------------------------ */

/* A number for a table cell: 5 significant digits, "-" when undefined. */
const char *rp_cell(double x, char out[40])
{
    if (!isfinite(x)) {
        snprintf(out, 40, "-");
    } else {
        snprintf(out, 40, "%.5g", x);
    }
    return out;
}

/* ---- files ---------------------------------------------------------------------------------------- */

/* A CSV table (csv.h: shortest exact numbers, NaN as an empty field) when CSV is an output format. */
ds_status rp_write_csv(rctx *c, const char *name, const char *const header[], const double *const cols[], size_t n_cols,
                       size_t n_rows)
{
    if (!(c->s->output_formats & DS_STUDY_OUT_CSV)) {
        return DS_OK;
    }
    char path[4200];
    rp_path_of(c, name, path, sizeof path);
    ds_status st = ds_csv_write_table(path, header, n_cols, cols, n_rows, c->err);
    if (st == DS_OK) {
        rp_note_file(c, name);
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
    fputs(ds_number_format(t, sizeof t, x), f);
}

/* A table whose rows are named: n_lab text columns first (labels[row * n_lab + j]), then the numeric
 * columns as rp_write_csv, so each CSV reads on its own (metric names, not indices into results.json). */
ds_status rp_write_labelled_csv(rctx *c, const char *name, size_t n_lab, const char *const lab_header[],
                                const char *const labels[], const char *const header[], const double *const cols[],
                                size_t n_cols, size_t n_rows)
{
    if (!(c->s->output_formats & DS_STUDY_OUT_CSV)) {
        return DS_OK;
    }
    char path[4200];
    rp_path_of(c, name, path, sizeof path);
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
        rp_note_file(c, name);
    }
    return st;
}

/* Every channel of a run as CSV (csv.h): time first, "name [unit]" headers. Full-rate histories are
 * large (a 200 s sweep at 1 kHz is 18 MB per damper): written only when the study asks
 * (`output.histories: true`, `dampspec run --histories`). */
ds_status rp_write_channels_csv(rctx *c, const char *name, const ds_channels *ch)
{
    if (!(c->s->output_formats & DS_STUDY_OUT_CSV) || !c->s->output_histories) {
        return DS_OK;
    }
    char path[4200];
    rp_path_of(c, name, path, sizeof path);
    ds_status st = ds_csv_write_channels(path, ch, c->err);
    if (st == DS_OK) {
        rp_note_file(c, name);
    }
    return st;
}
