/* design_band.c: the specification of a designed curve: rebound and compression force at the spec
 * velocities (and at the curve's knees, so the table through the rows is the curve itself), each with a
 * tolerance band. The band is relative, in force magnitude, with four widths: how much softer and how
 * much harder the rebound and the compression side may be. Its corner curves (rebound soft or hard
 * times compression soft or hard, as tables through the rows) are simulated exactly and every target
 * must hold on all four. The largest uniform width is found by bisection on its logarithm, then each
 * of the four widths is widened alone, the others held (so a target that binds on one side, as at an
 * optimum, leaves the other side its room). The targets are assumed to vary
 * monotonically between the corners (they do for the slopes of one direction and the usual metrics;
 * the corners are what is checked).
 * SPDX-License-Identifier: MIT */
#include "design_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BAND_MIN 1e-4       /* below this relative half-width the band is reported as 0 */
#define BISECT_UNIFORM 12   /* steps of the uniform bisection on log d: a 5000:1 range down to ~0.2 % of d */
#define BISECT_SIDE 7

ds_status ds_design_spec_table(const ds_design_spec_row rows[], size_t n, int rc, int cc, ds_damper *d,
                               ds_error *err)
{
    if (rows == NULL || d == NULL || n == 0 || 2 * n + 1 > DS_DAMPER_MAX_POINTS) {
        return ds_error_set(err, DS_EINVAL, "spec", (double)n, "spec table: 1 to %d rows",
                            (DS_DAMPER_MAX_POINTS - 1) / 2);
    }
    double v[DS_DAMPER_MAX_POINTS], f[DS_DAMPER_MAX_POINTS];
    size_t m = 0;
    for (size_t i = n; i-- > 0;) {
        const ds_design_spec_row *r = &rows[i];
        v[m] = -r->velocity;
        f[m++] = cc == 0 ? r->compression : cc == 1 ? r->compression_min : r->compression_max;
    }
    v[m] = 0.0;
    f[m++] = 0.0;
    for (size_t i = 0; i < n; i++) {
        const ds_design_spec_row *r = &rows[i];
        v[m] = r->velocity;
        f[m++] = rc == 0 ? r->rebound : rc == 1 ? r->rebound_min : r->rebound_max;
    }
    return ds_damper_table(d, v, f, m, err);
}

/* The rows: spec velocities, plus each finite knee of the curve not already among them, plus a row at
 * twice the largest knee when it lies beyond the last spec velocity (so the table's end slope is the
 * high-speed slope). */
static size_t make_rows(const ds_design_problem *p, const ds_damper *d, ds_design_spec_row rows[], size_t cap)
{
    double v[DS_DESIGN_MAX_SPEC + 4];
    int knee[DS_DESIGN_MAX_SPEC + 4];
    size_t n = 0;
    for (size_t i = 0; i < p->n_spec; i++) {
        v[n] = p->spec_velocities[i];
        knee[n++] = 0;
    }
    double extra[3] = {NAN, NAN, NAN};
    if (d->kind == DS_DAMPER_KNEE) {
        extra[0] = d->rebound.knee;
        extra[1] = d->compression.knee;
        double big = fmax(isfinite(extra[0]) ? extra[0] : 0.0, isfinite(extra[1]) ? extra[1] : 0.0);
        if (big >= p->spec_velocities[p->n_spec - 1]) {
            extra[2] = 2.0 * big;
        }
    }
    for (int e = 0; e < 3; e++) {
        if (!(extra[e] > 0.0) || !isfinite(extra[e]) || n >= cap) {
            continue;
        }
        int dup = 0;
        for (size_t i = 0; i < n; i++) {
            dup |= fabs(v[i] - extra[e]) <= 1e-12 * extra[e];
        }
        if (!dup) {
            v[n] = extra[e];
            knee[n++] = 1;
        }
    }
    /* sort ascending */
    for (size_t a = 1; a < n; a++) {
        for (size_t b = a; b > 0 && v[b] < v[b - 1]; b--) {
            double tv = v[b];
            v[b] = v[b - 1];
            v[b - 1] = tv;
            int tk = knee[b];
            knee[b] = knee[b - 1];
            knee[b - 1] = tk;
        }
    }
    for (size_t i = 0; i < n; i++) {
        rows[i].velocity = v[i];
        rows[i].is_knee = knee[i];
        rows[i].rebound = ds_damper_force(d, v[i]);
        rows[i].compression = ds_damper_force(d, -v[i]);
    }
    return n;
}

static void set_band(ds_design_spec_row rows[], size_t n, const double b[4])
{
    for (size_t i = 0; i < n; i++) {
        rows[i].rebound_min = rows[i].rebound * (1.0 - b[DS_DESIGN_BAND_REBOUND_SOFT]);
        rows[i].rebound_max = rows[i].rebound * (1.0 + b[DS_DESIGN_BAND_REBOUND_HARD]);
        /* compression forces are negative: min is the harder one */
        rows[i].compression_min = rows[i].compression * (1.0 + b[DS_DESIGN_BAND_COMPRESSION_HARD]);
        rows[i].compression_max = rows[i].compression * (1.0 - b[DS_DESIGN_BAND_COMPRESSION_SOFT]);
    }
}

typedef struct corner_job {
    const ds_design_ctx *c;
    const ds_design_result *r;
    ds_design_spec_row rows[DS_DESIGN_MAX_SPEC + 4];
    size_t n;
    ds_design_point pt[4];
    int ok[4];
} corner_job;

static int eval_corner(void *user, size_t k)
{
    corner_job *j = user;
    ds_damper d;
    ds_error err;
    ds_error_clear(&err);
    /* corner k: bit 0 rebound max (else min), bit 1 compression max (else min) */
    j->ok[k] = 0;
    if (ds_design_watch_stop(j->c)) {
        return 1; /* cancelled: the run says so when the band returns */
    }
    if (ds_design_spec_table(j->rows, j->n, (k & 1) ? 2 : 1, (k & 2) ? 2 : 1, &d, &err) != DS_OK) {
        return 1;
    }
    const ds_status st = ds_design_evaluate_damper(j->c->p, j->r->best.x, &d, &j->pt[k], &err);
    ds_design_watch_done(j->c);
    if (st != DS_OK) {
        return 1;
    }
    ds_design_judge(j->c, &j->pt[k]);
    j->ok[k] = 1;
    return 0;
}

/* 1 when all four corners at band b meet every target; their points in j->pt. */
static int corners_hold(corner_job *j, const double b[4], size_t *evals)
{
    set_band(j->rows, j->n, b);
    ds_design_parallel(4, j->c->threads, eval_corner, j);
    *evals += 4;
    for (int k = 0; k < 4; k++) {
        if (!j->ok[k] || !j->pt[k].feasible) {
            return 0;
        }
    }
    return 1;
}

/* Widen the widths selected by mask (bit k: b[k]) together, from their common value lo (which holds),
 * by bisection on the logarithm up to DS_DESIGN_BAND_MAX; b holds the result. */
static void widen(corner_job *j, double b[4], unsigned mask, double lo, size_t steps, size_t *evals)
{
    double t[4];
    memcpy(t, b, sizeof t);
    double a = lo, hi = DS_DESIGN_BAND_MAX;
    if (!(a > 0.0)) {
        for (int k = 0; k < 4; k++) {
            t[k] = (mask >> k) & 1u ? BAND_MIN : b[k];
        }
        if (!corners_hold(j, t, evals)) {
            return;
        }
        a = BAND_MIN;
    }
    for (size_t s = 0; s < steps; s++) {
        double mid = s == 0 ? hi : sqrt(a * hi);
        for (int k = 0; k < 4; k++) {
            t[k] = (mask >> k) & 1u ? mid : b[k];
        }
        if (corners_hold(j, t, evals)) {
            a = mid;
            if (s == 0) {
                break;
            }
        } else {
            hi = mid;
        }
    }
    for (int k = 0; k < 4; k++) {
        if ((mask >> k) & 1u) {
            b[k] = a;
        }
    }
}

ds_status ds_design_band(const ds_design_ctx *c, ds_design_result *r, ds_error *err)
{
    corner_job *j = calloc(1, sizeof *j);
    if (j == NULL) {
        return ds_error_set(err, DS_ENOMEM, "spec", NAN, "out of memory for the spec band");
    }
    j->c = c;
    j->r = r;
    j->n = make_rows(c->p, &r->best.damper, j->rows, DS_DESIGN_MAX_SPEC + 4);
    size_t evals = 0;
    double b[4] = {0.0, 0.0, 0.0, 0.0};
    /* All four together, then each alone with the others held. */
    widen(j, b, 15u, 0.0, BISECT_UNIFORM, &evals);
    for (int k = 0; k < 4; k++) {
        widen(j, b, 1u << k, b[k], BISECT_SIDE, &evals);
    }
    int limited = 0;
    for (int k = 0; k < 4; k++) {
        limited |= b[k] < DS_DESIGN_BAND_MAX;
    }
    /* The final check: the corners of the reported band, simulated once more as reported. */
    r->corners_ok = corners_hold(j, b, &evals);
    memcpy(r->corner, j->pt, sizeof r->corner);
    memcpy(r->band, b, sizeof b);
    r->band_limited = limited;
    r->n_spec = j->n;
    memcpy(r->spec, j->rows, j->n * sizeof *j->rows);
    r->band_evaluations = evals;
    free(j);
    return DS_OK;
}
