/* report_context.c: the report's run context helpers: progress, file notes, output paths, mount names and
 * the damper velocity range the F-v chart covers.
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

/* ---- the run context ------------------------------------------------------------------------------ */

void rp_progress(rctx *c, double units, const char *stage)
{
    c->done += units;
    if (c->opt != NULL && c->opt->progress != NULL) {
        double f = c->total > 0 ? c->done / c->total : 1;
        c->opt->progress(c->opt->progress_user, f > 1 ? 1 : f, stage);
    }
}

ds_status rp_oom(rctx *c, const char *what)
{
    return ds_error_set(c->err, DS_ENOMEM, what, NAN, "%s: out of memory", what);
}

void rp_path_of(const rctx *c, const char *name, char *out, size_t cap)
{
    snprintf(out, cap, "%s/%s", c->dir, name);
}

void rp_note_file(rctx *c, const char *name)
{
    json_array_append_new(c->files, json_string(name));
}

/* The same curve at every mount of the model. */
void rp_fill_mounts(const rctx *c, const ds_damper *d, ds_damper out[DS_MAX_MOUNTS])
{
    for (size_t j = 0; j < c->model.n_mounts; j++) {
        out[j] = *d;
    }
}

/* Mount-prefixed channel name: "damper_velocity" (quarter cars) or "left_damper_velocity". */
void rp_mount_channel(const ds_model *m, size_t j, const char *stem, char *out, size_t cap)
{
    if (m->mount[j] != NULL && m->mount[j][0] != '\0') {
        snprintf(out, cap, "%s_%s", m->mount[j], stem);
    } else {
        snprintf(out, cap, "%s", stem);
    }
}

/* Widen c's damper velocity range by every mount's damper velocity in run ch (for the F-v chart). */
void rp_note_velocities(rctx *c, const ds_channels *ch)
{
    for (size_t j = 0; j < c->model.n_mounts; j++) {
        char name[64];
        rp_mount_channel(&c->model, j, "damper_velocity", name, sizeof name);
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
double rp_nice_ceil(double x)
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
void rp_words(const char *name, char *out, size_t cap)
{
    snprintf(out, cap, "%s", name);
    for (char *p = out; *p; p++) {
        if (*p == '_') {
            *p = ' ';
        }
    }
}
