/* design_band.c: the specification of a designed curve: rebound and compression force at the spec
 * velocities (and at the curve's knees, so the table through the rows is the curve itself), each with a
 * tolerance band, and the robust nominal inside it.
 *
 * The band is a box of force scales per direction around the search's optimum F*(v): rebound forces
 * F*(v) s_r with s_r in [1 - w0, 1 + w1], compression F*(v) s_c with s_c in [1 - w2, 1 + w3] (w: how much
 * softer and harder each side may be). Its four corner curves (tables through the rows) are simulated
 * exactly and every target must hold on all four; the targets are taken to vary monotonically between
 * the corners (they do for the slopes of one direction and the usual metrics; the corners are what is
 * checked). The box grows from the optimum: every side not yet blocked grows by one common amount (found
 * by bisection on its logarithm), then each of those sides is pushed alone a little further; a side
 * whose push breaks a target is blocked there, and that target is what limits it. Rounds repeat until
 * every side is blocked or at the cap, so the box is as wide as the targets allow (to the bisection's
 * precision) on every side.
 *
 * At a constrained optimum a target binds, so the box has the optimum on its edge: a band of -0 % on
 * that side, which no supplier can build. The nominal is therefore moved into the box: to its centre
 * (each direction's scale (lo + hi) / 2, a symmetric band), but no further than DS_DESIGN_NOMINAL_SHIFT
 * from the optimum's forces, and under an objective only as far towards the centre as costs at most
 * DS_DESIGN_ROBUST_LOSS of the optimum's objective (the band is then asymmetric about the nominal).
 * From the new nominal a box is grown again and kept when it is wider (CENTRE_GAIN), at most
 * CENTRE_ROUNDS times, so the nominal can back off along the binding targets' edges into the room a
 * wider band needs. With `=` targets and no objective the nominal stays at the optimum, where the
 * targets were driven to their values. The band is the last box kept, which always holds the nominal.
 * SPDX-License-Identifier: MIT */
#include "design_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BAND_MIN 1e-4      /* the smallest side width tried; below it the side is reported as 0 */
#define BAND_PREC 0.03     /* bisection stops when hi / lo <= 1 + BAND_PREC */
#define BISECT_MAX 16      /* at most this many bisection steps per round */
#define NOMINAL_STEPS 6    /* bisection steps on the nominal's move when the objective loss limits it */
#define CACHE_MAX 256      /* corner curves remembered (each an exact evaluation) */
#define CENTRE_ROUNDS 2    /* boxes grown from a re-centred nominal, at most */
#define CENTRE_MOVED 1e-3  /* a centre closer than this (relative) to the nominal is where it is */
#define CENTRE_GAIN 0.05   /* a box grown from the new centre is kept when 5 % wider */

#define LIMIT_CAP DS_DESIGN_LIMIT_CAP
#define LIMIT_UNKNOWN DS_DESIGN_LIMIT_UNKNOWN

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

/* One corner curve of the box: the optimum's rows with rebound scale sr and compression scale sc. */
typedef struct corner_eval {
    double sr, sc;
    int ok;              /* 1: evaluated */
    ds_design_point pt;
} corner_eval;

typedef struct band_ctx {
    const ds_design_ctx *c;
    const double *x;                                /* free values of the optimum (vehicle variables) */
    ds_design_spec_row rows[DS_DESIGN_MAX_SPEC + 4]; /* the optimum's rows (scale 1) */
    size_t n;
    corner_eval cache[CACHE_MAX];                   /* every corner evaluated so far (while room) */
    size_t n_cache;
    corner_eval fresh[4];                           /* the corners evaluated in one call */
    size_t evals;
} band_ctx;

/* The table through the optimum's rows with each direction's forces scaled (the same products as the
 * reported min and max columns, so a corner here is the corner read back from spec.csv). */
static ds_status scaled_table(const band_ctx *b, double sr, double sc, ds_damper *d, ds_error *err)
{
    ds_design_spec_row rows[DS_DESIGN_MAX_SPEC + 4];
    for (size_t i = 0; i < b->n; i++) {
        rows[i] = b->rows[i];
        rows[i].rebound = b->rows[i].rebound * sr;
        rows[i].compression = b->rows[i].compression * sc;
    }
    return ds_design_spec_table(rows, b->n, 0, 0, d, err);
}

static int eval_fresh(void *user, size_t k)
{
    band_ctx *b = user;
    corner_eval *ce = &b->fresh[k];
    ds_damper d;
    ds_error err;
    ds_error_clear(&err);
    ce->ok = 0;
    if (ds_design_watch_stop(b->c)) {
        return 1; /* cancelled: the run says so when the band returns */
    }
    if (scaled_table(b, ce->sr, ce->sc, &d, &err) != DS_OK) {
        return 1;
    }
    const ds_status st = ds_design_evaluate_damper(b->c->p, b->x, &d, &ce->pt, &err);
    ds_design_watch_done(b->c);
    if (st != DS_OK) {
        return 1;
    }
    ds_design_judge(b->c, &ce->pt);
    ce->ok = 1;
    return 0;
}

/* A box of force scales: the point it grew from (s[0] rebound, s[1] compression, over the optimum's
 * forces) and its sides' relative widths from there, with what stops each side. */
typedef struct box {
    double s[2];
    double w[4];
    int limit[4];
} box;

/* The scales of corner k (bit 0: rebound hard, bit 1: compression hard) of a box about s with widths w. */
static void corner_scales(const double s[2], const double w[4], int k, double *sr, double *sc)
{
    *sr = s[0] * ((k & 1) ? 1.0 + w[DS_DESIGN_BAND_REBOUND_HARD] : 1.0 - w[DS_DESIGN_BAND_REBOUND_SOFT]);
    *sc = s[1] * ((k & 2) ? 1.0 + w[DS_DESIGN_BAND_COMPRESSION_HARD] : 1.0 - w[DS_DESIGN_BAND_COMPRESSION_SOFT]);
}

/* Lowest and highest scale of direction d (0 rebound, 1 compression) of a box. */
static double box_lo(const box *x, int d)
{
    return x->s[d] * (1.0 - x->w[2 * d]);
}

static double box_hi(const box *x, int d)
{
    return x->s[d] * (1.0 + x->w[2 * d + 1]);
}

/* The guaranteed band of a box: the smaller of the two directions' half-widths about their centres. */
static double box_quality(const box *x)
{
    double q = INFINITY;
    for (int d = 0; d < 2; d++) {
        q = fmin(q, (box_hi(x, d) - box_lo(x, d)) / (box_hi(x, d) + box_lo(x, d)));
    }
    return q;
}

static const corner_eval *find_corner(const band_ctx *b, double sr, double sc, size_t n_fresh)
{
    for (size_t i = 0; i < b->n_cache; i++) {
        if (b->cache[i].sr == sr && b->cache[i].sc == sc) {
            return &b->cache[i];
        }
    }
    for (size_t i = 0; i < n_fresh; i++) {
        if (b->fresh[i].sr == sr && b->fresh[i].sc == sc) {
            return &b->fresh[i];
        }
    }
    return NULL;
}

/* 1 when the four corners of box w meet every target (each corner curve evaluated once, the new ones
 * in parallel). On failure *limit is the target violated most on a failing corner (LIMIT_UNKNOWN when
 * a corner could not be evaluated). */
static int box_holds(band_ctx *b, const double s[2], const double w[4], int *limit)
{
    size_t n_fresh = 0;
    for (int k = 0; k < 4; k++) {
        double sr, sc;
        corner_scales(s, w, k, &sr, &sc);
        if (find_corner(b, sr, sc, n_fresh) == NULL) {
            b->fresh[n_fresh].sr = sr;
            b->fresh[n_fresh++].sc = sc;
        }
    }
    if (n_fresh > 0) {
        ds_design_parallel(n_fresh, b->c->threads, eval_fresh, b);
        b->evals += n_fresh;
    }
    int holds = 1;
    double worst = -1.0;
    *limit = LIMIT_UNKNOWN;
    for (int k = 0; k < 4; k++) {
        double sr, sc;
        corner_scales(s, w, k, &sr, &sc);
        const corner_eval *ce = find_corner(b, sr, sc, n_fresh);
        if (!ce->ok) {
            holds = 0;
            continue;
        }
        if (ce->pt.feasible) {
            continue;
        }
        holds = 0;
        for (size_t i = 0; i < b->c->p->n_targets; i++) {
            double v = ds_design_target_violation(b->c, i, ce->pt.target_value[i]);
            if (v > worst) {
                worst = v;
                *limit = (int)i;
            }
        }
    }
    for (size_t i = 0; i < n_fresh && b->n_cache < CACHE_MAX; i++) {
        b->cache[b->n_cache++] = b->fresh[i];
    }
    return holds;
}

/* 1 when the box x with the active sides grown by d holds. */
static int grown_holds(band_ctx *b, const box *x, const int active[4], double d, int *lim)
{
    double t[4];
    for (int k = 0; k < 4; k++) {
        t[k] = active[k] ? x->w[k] + d : x->w[k];
    }
    return box_holds(b, x->s, t, lim);
}

/* The largest common growth d in [0, dmax] of the active sides that holds: *lo holds, *hi (> *lo unless
 * *lo = dmax) does not, hi / lo <= 1 + BAND_PREC. The first tries bracket the hint (the expected size;
 * NaN: try dmax first), then bisection on the logarithm. */
static void common_amount(band_ctx *b, const box *x, const int active[4], double dmax, double hint, double *lo_out,
                          double *hi_out, int *lim)
{
    double lo = 0.0, hi = dmax;
    int hi_failed = 0;
    double g = isfinite(hint) && hint > BAND_MIN ? fmin(hint, dmax) : dmax;
    if (grown_holds(b, x, active, g, lim)) {
        lo = g;
        if (g < dmax) {
            double g2 = fmin(dmax, 4.0 * g);
            if (grown_holds(b, x, active, g2, lim)) {
                lo = g2;
            } else {
                hi = g2;
                hi_failed = 1;
            }
        }
    } else {
        hi = g;
        hi_failed = 1;
        double g2 = fmax(BAND_MIN, 0.25 * g);
        while (g2 < hi) {
            if (grown_holds(b, x, active, g2, lim)) {
                lo = g2;
                break;
            }
            hi = g2;
            g2 = g2 > BAND_MIN ? fmax(BAND_MIN, 0.25 * g2) : hi;
        }
    }
    if (lo >= dmax || !(lo > 0.0)) {
        *lo_out = lo;
        *hi_out = lo >= dmax ? dmax : hi;
        return;
    }
    for (int s = 0; s < BISECT_MAX && hi > lo * (1.0 + BAND_PREC); s++) {
        const double mid = sqrt(lo * hi);
        if (grown_holds(b, x, active, mid, lim)) {
            lo = mid;
        } else {
            hi = mid;
            hi_failed = 1;
        }
    }
    if (!hi_failed && grown_holds(b, x, active, hi, lim)) {
        lo = hi; /* dmax itself holds */
    }
    *lo_out = lo;
    *hi_out = hi;
}

/* Grow a box from its point x->s: rounds of growing every active side by one common amount, then
 * blocking the sides that cannot move alone; x->limit[k] gets what stops side k. */
static void grow_box(band_ctx *b, box *x, double hint)
{
    double last = hint;
    double *w = x->w;
    int *limit = x->limit;
    for (int k = 0; k < 4; k++) {
        w[k] = 0.0;
        limit[k] = LIMIT_UNKNOWN;
    }
    int active[4] = {1, 1, 1, 1};
    for (int round = 0; round < 5; round++) {
        double dmax = INFINITY;
        int n_active = 0;
        for (int k = 0; k < 4; k++) {
            if (active[k]) {
                n_active++;
                dmax = fmin(dmax, DS_DESIGN_BAND_MAX - w[k]);
            }
        }
        if (n_active == 0) {
            return;
        }
        double t[4], lo, hi;
        int lim = LIMIT_UNKNOWN;
        common_amount(b, x, active, dmax, round == 0 ? hint : last, &lo, &hi, &lim);
        last = lo > BAND_MIN ? lo : last;
        for (int k = 0; k < 4; k++) {
            if (active[k]) {
                w[k] += lo;
            }
        }
        /* sides at the cap are done; every other active side is pushed alone by the step that failed */
        int blocked_any = 0;
        const double push = hi - lo;
        for (int k = 0; k < 4; k++) {
            if (!active[k]) {
                continue;
            }
            if (w[k] >= DS_DESIGN_BAND_MAX * (1.0 - 1e-12)) {
                active[k] = 0;
                limit[k] = LIMIT_CAP;
                blocked_any = 1;
                continue;
            }
            memcpy(t, w, sizeof t);
            t[k] = fmin(DS_DESIGN_BAND_MAX, w[k] + (push > 0.0 ? push : BAND_MIN));
            int l2 = LIMIT_UNKNOWN;
            if (!box_holds(b, x->s, t, &l2)) {
                active[k] = 0;
                limit[k] = l2;
                blocked_any = 1;
            }
        }
        if (!blocked_any) {
            /* only moving together breaks a target: every active side is limited by that target */
            for (int k = 0; k < 4; k++) {
                if (active[k]) {
                    active[k] = 0;
                    limit[k] = lim;
                }
            }
        }
    }
}

/* The curve of the optimum with each direction's forces scaled, in the optimum's own form. */
static ds_status scaled_curve(const ds_damper *d, double sr, double sc, ds_damper *out, ds_error *err)
{
    switch (d->kind) {
    case DS_DAMPER_LINEAR:
    case DS_DAMPER_ASYMMETRIC:
        if (sr == sc && d->kind == DS_DAMPER_LINEAR) {
            return ds_damper_linear(out, d->rebound.ls * sr, err);
        }
        return ds_damper_asymmetric(out, d->rebound.ls * sr, d->compression.ls * sc, err);
    case DS_DAMPER_KNEE: {
        ds_damper_side rb = d->rebound, cp = d->compression;
        rb.ls *= sr;
        rb.hs *= sr;
        cp.ls *= sc;
        cp.hs *= sc;
        return ds_damper_knee(out, &rb, &cp, err);
    }
    case DS_DAMPER_TABLE: break;
    }
    double v[DS_DAMPER_MAX_POINTS + 1], f[DS_DAMPER_MAX_POINTS + 1];
    size_t m = 0;
    for (size_t i = 0; i < d->n_bp && m < DS_DAMPER_MAX_POINTS; i++) {
        v[m] = d->bp[i];
        f[m++] = ds_damper_force(d, d->bp[i]) * (d->bp[i] > 0.0 ? sr : sc);
    }
    return ds_damper_table(out, v, f, m, err);
}

/* Evaluate the nominal at scales (sr, sc); 1 when it meets every target within the objective loss. */
static int nominal_ok(band_ctx *b, const ds_design_point *opt, double sr, double sc, ds_design_point *pt,
                      double *loss)
{
    const ds_design_problem *p = b->c->p;
    ds_damper d;
    ds_error err;
    ds_error_clear(&err);
    if (ds_design_watch_stop(b->c) || scaled_curve(&opt->damper, sr, sc, &d, &err) != DS_OK) {
        return 0;
    }
    b->evals++;
    const ds_status st = ds_design_evaluate_damper(p, opt->x, &d, pt, &err);
    ds_design_watch_done(b->c);
    if (st != DS_OK) {
        return 0;
    }
    memcpy(pt->x, opt->x, sizeof pt->x);
    ds_design_judge(b->c, pt);
    *loss = ds_design_objective_loss(b->c, opt, pt);
    return pt->feasible && !(*loss > DS_DESIGN_ROBUST_LOSS);
}

/* Move the nominal from scales from[] towards to[]: all the way when it holds (feasible, objective loss
 * within DS_DESIGN_ROBUST_LOSS), else the largest fraction found by bisection. Returns the fraction
 * taken (0: none); r->best, r->nominal_scale and r->objective_loss follow the move. */
static double move_nominal(band_ctx *b, ds_design_result *r, const double from[2], const double to[2])
{
    ds_design_point pt;
    double loss = NAN, lo = 0.0, hi = 1.0;
    if (nominal_ok(b, &r->optimum, to[0], to[1], &pt, &loss)) {
        lo = 1.0;
    } else {
        for (int s = 0; s < NOMINAL_STEPS; s++) {
            const double mid = 0.5 * (lo + hi);
            ds_design_point q;
            double l2 = NAN;
            if (nominal_ok(b, &r->optimum, from[0] + mid * (to[0] - from[0]), from[1] + mid * (to[1] - from[1]), &q,
                           &l2)) {
                lo = mid;
                pt = q;
                loss = l2;
            } else {
                hi = mid;
            }
        }
    }
    if (lo > 0.0) {
        r->best = pt;
        for (int d = 0; d < 2; d++) {
            r->nominal_scale[d] = from[d] + lo * (to[d] - from[d]);
        }
        r->objective_loss = loss;
    }
    return lo;
}

/* The band and the nominal: the box grown from the optimum; then, unless `=` targets fix the nominal,
 * the nominal moved to the box's centre and a box grown from there, kept while it is wider (the best
 * box found so far always contains the nominal). */
static void band_and_nominal(band_ctx *b, ds_design_result *r, box *best)
{
    const ds_design_problem *p = b->c->p;
    best->s[0] = best->s[1] = 1.0;
    grow_box(b, best, NAN);
    r->best = r->optimum;
    r->nominal_scale[0] = r->nominal_scale[1] = 1.0;
    r->objective_loss = ds_design_objective_loss(b->c, &r->optimum, &r->optimum);
    int has_eq = 0;
    for (size_t i = 0; i < p->n_targets; i++) {
        has_eq |= p->targets[i].op == DS_DESIGN_EQ;
    }
    if (p->goal == DS_DESIGN_FEASIBLE && has_eq) {
        return; /* the `=` targets were driven to their values at the optimum: keep it */
    }
    for (int it = 0; it < CENTRE_ROUNDS; it++) {
        double to[2], from[2] = {r->nominal_scale[0], r->nominal_scale[1]};
        for (int d = 0; d < 2; d++) {
            to[d] = 0.5 * (box_lo(best, d) + box_hi(best, d));
            /* near the optimum: its free variables are the design space the targets were traded in */
            to[d] = fmin(1.0 + DS_DESIGN_NOMINAL_SHIFT, fmax(1.0 - DS_DESIGN_NOMINAL_SHIFT, to[d]));
        }
        if (fabs(to[0] / from[0] - 1.0) < CENTRE_MOVED && fabs(to[1] / from[1] - 1.0) < CENTRE_MOVED) {
            return;
        }
        if (move_nominal(b, r, from, to) < 1.0) {
            return; /* the objective loss (or a target) stops the nominal short of the centre */
        }
        box next;
        next.s[0] = to[0];
        next.s[1] = to[1];
        grow_box(b, &next, box_quality(best));

        if (!(box_quality(&next) > box_quality(best) * (1.0 + CENTRE_GAIN))) {
            return;
        }
        *best = next;
    }
}

typedef struct final_check {
    const ds_design_ctx *c;
    const double *x;
    ds_design_result *r;
    int ok[4];
} final_check;

static int eval_final(void *user, size_t k)
{
    final_check *f = user;
    ds_damper d;
    ds_error err;
    ds_error_clear(&err);
    ds_design_point *pt = &f->r->corner[k];
    memset(pt, 0, sizeof *pt);
    f->ok[k] = 0;
    if (ds_design_watch_stop(f->c) ||
        ds_design_spec_table(f->r->spec, f->r->n_spec, (k & 1) ? 2 : 1, (k & 2) ? 2 : 1, &d, &err) != DS_OK) {
        return 1;
    }
    f->ok[k] = ds_design_evaluate_damper(f->c->p, f->x, &d, pt, &err) == DS_OK;
    ds_design_watch_done(f->c);
    if (f->ok[k]) {
        ds_design_judge(f->c, pt);
    }
    return !f->ok[k];
}

ds_status ds_design_band(const ds_design_ctx *c, ds_design_result *r, ds_error *err)
{
    band_ctx *b = calloc(1, sizeof *b);
    if (b == NULL) {
        return ds_error_set(err, DS_ENOMEM, "spec", NAN, "out of memory for the spec band");
    }
    b->c = c;
    b->x = r->optimum.x;
    b->n = make_rows(c->p, &r->optimum.damper, b->rows, DS_DESIGN_MAX_SPEC + 4);
    box bx;
    band_and_nominal(b, r, &bx);

    /* The rows as reported: the nominal's forces and the box's; the band relative to the nominal. */
    const double sr = r->nominal_scale[0], sc = r->nominal_scale[1];
    for (size_t i = 0; i < b->n; i++) {
        ds_design_spec_row *row = &r->spec[i];
        const ds_design_spec_row *o = &b->rows[i];
        *row = *o;
        row->rebound = o->rebound * sr;
        row->compression = o->compression * sc;
        row->rebound_min = o->rebound * box_lo(&bx, 0);
        row->rebound_max = o->rebound * box_hi(&bx, 0);
        /* compression forces are negative: min is the harder one */
        row->compression_min = o->compression * box_hi(&bx, 1);
        row->compression_max = o->compression * box_lo(&bx, 1);
    }
    r->n_spec = b->n;
    r->band[DS_DESIGN_BAND_REBOUND_SOFT] = 1.0 - box_lo(&bx, 0) / sr;
    r->band[DS_DESIGN_BAND_REBOUND_HARD] = box_hi(&bx, 0) / sr - 1.0;
    r->band[DS_DESIGN_BAND_COMPRESSION_SOFT] = 1.0 - box_lo(&bx, 1) / sc;
    r->band[DS_DESIGN_BAND_COMPRESSION_HARD] = box_hi(&bx, 1) / sc - 1.0;
    int limited = 0;
    for (int k = 0; k < 4; k++) {
        if (r->band[k] < BAND_MIN) {
            r->band[k] = 0.0;
        }
        r->band_limit[k] = bx.limit[k];
        limited |= bx.limit[k] != LIMIT_CAP;
    }
    r->band_limited = limited;

    /* The final check: the corners of the reported rows (read as spec.csv's min and max columns are),
     * simulated once more. */
    final_check fc = {c, b->x, r, {0, 0, 0, 0}};
    ds_design_parallel(4, c->threads, eval_final, &fc);
    b->evals += 4;
    r->corners_ok = 1;
    for (int k = 0; k < 4; k++) {
        r->corners_ok &= fc.ok[k] && r->corner[k].feasible;
    }
    r->band_evaluations = b->evals;
    free(b);
    return DS_OK;
}
