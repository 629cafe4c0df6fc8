/* sim.c: the simulation driver (docs/simulation.md). Each internal step advances the state with the exact
 * transition of the current linear region (every damper on one piece of its curve) and the road as a
 * Hermite polynomial of its closed-form jets; when a damper velocity leaves its piece, the step is split
 * at the crossing instant, located by safeguarded Newton iteration on the region's closed-form solution,
 * and continued in the neighbouring region. Road discontinuities (step edges, ramp corners, the end of a
 * sweep, profile samples, the wheelbase delay) split steps too; a jump in road height applies the impulse
 * that the road-rate terms carry.
 * SPDX-License-Identifier: MIT */
#include <dampspec/sim.h>

#include <dampspec/budget.h>
#include <dampspec/limits.h>

#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sim_impl.h"

#define MAX_CROSSINGS_PER_STEP 256   /* a step needing more is a numerical failure, not physics */
#define EVENT_TIME_TOLERANCE 1e-9    /* events this close to a step end (in steps) count as at the end */
#define NEWTON_MAX_ITERATIONS 60
#define CROSSING_SIGMA_TOLERANCE 1e-14 /* crossing instant resolved to this fraction of a segment */
#define MAX_REGION_POOL 4096 /* regions kept at once; past it the cache starts afresh (flush_regions) */


struct ds_sim {
    ds_model model;
    ds_damper damper[DS_MAX_MOUNTS];
    ds_road road;
    ds_sim_options opt;
    ds_region_ws ws;
    size_t n;                  /* state dimension */
    double h;                  /* internal step [s] */
    size_t step_index;         /* internal steps done: t = step_index h (plus the split within) */
    size_t steps_per_sample;
    double x[DS_MAX_STATE];    /* state [q; qdot] */
    size_t region;             /* index into the pool map */
    double J[DS_MAX_WHEELS][3]; /* road y, ydot, yddot per wheel at the current time (right limits) */
    size_t n_region_slots;     /* product of piece counts */
    size_t radix[DS_MAX_MOUNTS];
    uint64_t *hash_key;        /* region key -> pool index by open addressing; index -1: empty */
    int32_t *hash_index;
    size_t hash_mask;          /* table size - 1 (a power of two) */
    ds_region_limits limits;   /* lift-off and stops (sim_limits.c) */
    int limited;               /* 1 when lift-off or a stop is on */
    ds_limit_event *events;    /* contact and stop events located so far */
    size_t n_events, cap_events;
    ds_region_sys *pool;
    size_t pool_used, pool_cap;
    const ch_desc *ch;
    size_t n_ch;
    size_t slot_of_channel[DS_MAX_CHANNELS]; /* value table index of each channel */
    ds_sim_stats stats;
    int started;
    int started_regions;       /* 1 once the first region is chosen (changes after it are events) */
};

void ds_sim_options_default(ds_sim_options *opt)
{
    opt->duration = 5.0;
    opt->rate = 1000.0;
    opt->substeps = 1;
    opt->input_order = 5;
    opt->max_samples = 0;
    opt->gravity = 0;
    opt->lift_off = 0;
    opt->bump_gap = 0.0;
    opt->bump_k = 0.0;
    opt->rebound_gap = 0.0;
    opt->rebound_k = 0.0;
    opt->max_bytes = 0.0;
}

/* ---- the car's limits: switching functions beside the damper breakpoints ---- */

/* What a region watches: a damper velocity against a breakpoint, a tyre's total load in contact, its
 * touch-down function in flight (min of load and k_t x compression: contact is both positive), or a
 * mount's travel against a stop gap. The region is left when side (value - B) > 0. */
typedef enum watch_kind { W_DAMPER, W_LOAD, W_TOUCH, W_TRAVEL } watch_kind;

typedef struct watch {
    watch_kind kind;
    size_t index; /* mount or wheel */
    double B;
    double side;
} watch;

#define MAX_WATCHES (2 * DS_MAX_MOUNTS + DS_MAX_WHEELS + 2 * DS_MAX_MOUNTS)

/* The switching functions of region sys. */
static size_t region_watches(const ds_sim *s, const ds_region_sys *sys, watch out[MAX_WATCHES])
{
    size_t n = 0;
    for (size_t j = 0; j < s->model.n_mounts; j++) {
        if (isfinite(sys->hi[j])) {
            out[n++] = (watch){W_DAMPER, j, sys->hi[j], 1.0};
        }
        if (isfinite(sys->lo[j])) {
            out[n++] = (watch){W_DAMPER, j, sys->lo[j], -1.0};
        }
    }
    if (!s->limited) {
        return n;
    }
    for (size_t w = 0; s->limits.lift_off && w < s->model.n_wheels; w++) {
        out[n++] = sys->flying[w] ? (watch){W_TOUCH, w, 0.0, 1.0} : (watch){W_LOAD, w, 0.0, -1.0};
    }
    const ds_region_limits *L = &s->limits;
    for (size_t j = 0; j < s->model.n_mounts; j++) {
        if (sys->stop[j] == DS_STOP_BUMP) {
            out[n++] = (watch){W_TRAVEL, j, -L->bump_gap, 1.0};
        } else if (sys->stop[j] == DS_STOP_REBOUND) {
            out[n++] = (watch){W_TRAVEL, j, L->rebound_gap, -1.0};
        } else {
            if (L->bump_k > 0.0) {
                out[n++] = (watch){W_TRAVEL, j, -L->bump_gap, -1.0};
            }
            if (L->rebound_k > 0.0) {
                out[n++] = (watch){W_TRAVEL, j, L->rebound_gap, 1.0};
            }
        }
    }
    return n;
}

const double *ds_channels_get(const ds_channels *ch, const char *name)
{
    size_t i = ds_channels_index(ch, name);
    return i == (size_t)-1 ? NULL : ch->data + i * ch->n;
}

size_t ds_channels_index(const ds_channels *ch, const char *name)
{
    if (ch == NULL || name == NULL) {
        return (size_t)-1;
    }
    for (size_t i = 0; i < ch->n_ch; i++) {
        if (strcmp(ch->name[i], name) == 0) {
            return i;
        }
    }
    return (size_t)-1;
}

void ds_channels_free(ds_channels *ch)
{
    if (ch == NULL) {
        return;
    }
    free(ch->data);
    free(ch->events);
    free(ch);
}

/* ---- road jets per wheel ---- */

static void wheel_jet(const ds_sim *s, size_t w, double t, int left, double jet_out[3])
{
    double sign = ds_model_wheel_sign(&s->model, w, s->road.anti_phase);
    ds_road_jet jet;
    double tw = t - s->model.delay[w];
    /* A limit at a delayed wheel's event is asked for at t = event + delay, rounded, and t - delay may then
     * fall a rounding error on the wrong side of the event (a rear step or sweep end seen one step late, as
     * a ramp). Snap tw onto a road event within the event tolerance so the side asked for is the side taken. */
    double tol = EVENT_TIME_TOLERANCE * s->h, at[1];
    if (ds_road_events(&s->road, tw - tol, tw + tol, at, 1) > 0) {
        tw = at[0];
    }
    /* The half-roll car's wheels run on the road's two tracks (left, right), the full car's too (fl, fr, rl,
     * rr: left wheels on track 0, right on 1, the rear delayed); the other cars on one. */
    size_t track = s->model.kind == DS_MODEL_HALF_ROLL ? w : (s->model.kind == DS_MODEL_FULL ? w % 2 : 0);
    ds_road_eval_track(&s->road, track, tw, left, &jet);
    jet_out[0] = sign * jet.y;
    jet_out[1] = sign * jet.ydot;
    jet_out[2] = sign * jet.yddot;
}

double ds_sim_road_height(const ds_sim *sim, size_t w, double t)
{
    if (sim == NULL || w >= sim->model.n_wheels) {
        return NAN;
    }
    double jet[3];
    wheel_jet(sim, w, t, 0, jet);
    return jet[0];
}

/* Hermite data for the segment [ta, tb] from the jets at both ends (ja right limits at ta, jb left at tb). */
static void segment_jets(const ds_sim *s, const double ja[DS_MAX_WHEELS][3], const double jb[DS_MAX_WHEELS][3],
                         double J[DS_MAX_WHEELS][DS_SIM_MAX_JET])
{
    unsigned order = s->opt.input_order;
    for (size_t w = 0; w < s->model.n_wheels; w++) {
        if (order == 1) {
            J[w][0] = ja[w][0];
            J[w][1] = jb[w][0];
        } else if (order == 3) {
            J[w][0] = ja[w][0];
            J[w][1] = ja[w][1];
            J[w][2] = jb[w][0];
            J[w][3] = jb[w][1];
        } else {
            for (size_t m = 0; m < 3; m++) {
                J[w][m] = ja[w][m];
                J[w][3 + m] = jb[w][m];
            }
        }
    }
}

static void jets_at(const ds_sim *s, double t, int left, double j[DS_MAX_WHEELS][3])
{
    for (size_t w = 0; w < s->model.n_wheels; w++) {
        wheel_jet(s, w, t, left, j[w]);
    }
}

/* ---- regions ---- */

/* A region: the piece of every damper, the contact of every wheel and the state of every stop. */
typedef struct region_key {
    size_t piece[DS_MAX_MOUNTS];
    int flying[DS_MAX_WHEELS];
    int stop[DS_MAX_MOUNTS];
} region_key;

static region_key key_of(const ds_sim *s, const ds_region_sys *sys)
{
    region_key k;
    memset(&k, 0, sizeof k);
    for (size_t j = 0; j < s->model.n_mounts; j++) {
        k.piece[j] = sys->piece[j];
        k.stop[j] = sys->stop[j];
    }
    for (size_t w = 0; w < s->model.n_wheels; w++) {
        k.flying[w] = sys->flying[w];
    }
    return k;
}

static uint64_t code_of(const ds_sim *s, const region_key *k)
{
    uint64_t code = 0;
    for (size_t j = 0; j < s->model.n_mounts; j++) {
        code += (uint64_t)k->piece[j] * s->radix[j];
    }
    uint64_t limits = 0;
    for (size_t w = 0; w < s->model.n_wheels; w++) {
        limits = 2 * limits + (uint64_t)k->flying[w];
    }
    for (size_t j = 0; j < s->model.n_mounts; j++) {
        limits = 3 * limits + (uint64_t)k->stop[j];
    }
    return code + (uint64_t)s->n_region_slots * limits;
}

/* The table slot of code: its own, or the empty one where it would go. */
static size_t probe(const ds_sim *s, uint64_t code)
{
    size_t h = (size_t)((code * UINT64_C(0x9E3779B97F4A7C15)) >> 20) & s->hash_mask;
    while (s->hash_index[h] >= 0 && s->hash_key[h] != code) {
        h = (h + 1) & s->hash_mask;
    }
    return h;
}

/* The cache is full (many-point curves at several mounts, e.g. four 255-point dyno tables on a full car:
 * about 4e9 possible regions, thousands visited): start it afresh. A region's matrices depend on its key
 * and the step alone, so one rebuilt on a later visit is the same to the bit and no result changes. The
 * current region (s->region) is kept, moved to slot 0; the slots above keep their old contents until
 * rebuilt over, and the first new region avoids the current one's old slot, so an index a caller copied
 * before the call (advance_segment's `from`) still reads the region it named. */
static void flush_regions(ds_sim *s)
{
    const size_t cur = s->region;
    if (cur != 0) {
        memcpy(&s->pool[0], &s->pool[cur], sizeof s->pool[0]);
    }
    for (size_t i = 0; i <= s->hash_mask; i++) {
        s->hash_index[i] = -1;
    }
    region_key k = key_of(s, &s->pool[0]);
    uint64_t code = code_of(s, &k);
    size_t h = probe(s, code);
    s->hash_key[h] = code;
    s->hash_index[h] = 0;
    s->region = 0;
    s->pool_used = cur == 1 ? 2 : 1;
    s->stats.region_flushes++;
}

static ds_status region_get(ds_sim *s, const region_key *key, size_t *pool_index, ds_error *err)
{
    uint64_t code = code_of(s, key);
    size_t h = probe(s, code);
    if (s->hash_index[h] >= 0) {
        *pool_index = (size_t)s->hash_index[h];
        return DS_OK;
    }
    if (s->pool_used == s->pool_cap) {
        flush_regions(s);
        h = probe(s, code);
    }
    ds_region_sys *sys = &s->pool[s->pool_used];
    memset(sys, 0, sizeof *sys);
    for (size_t j = 0; j < s->model.n_mounts; j++) {
        sys->piece[j] = key->piece[j];
        sys->stop[j] = key->stop[j];
    }
    for (size_t w = 0; w < s->model.n_wheels; w++) {
        sys->flying[w] = key->flying[w];
    }
    ds_status st = ds_region_build(sys, &s->ws, &s->model, s->damper, s->limited ? &s->limits : NULL, s->h, err);
    if (st != DS_OK) {
        return st;
    }
    s->hash_key[h] = code;
    s->hash_index[h] = (int32_t)s->pool_used;
    *pool_index = s->pool_used++;
    s->stats.regions++;
    return DS_OK;
}

/* g_j . qrate + gy_j . yrate: the damper velocity from coordinate and road rates, or its acceleration
 * from their derivatives. */
static double mount_rate(const ds_sim *s, size_t j, const double qrate[], const double yrate[])
{
    double v = 0.0;
    for (size_t i = 0; i < s->model.dof; i++) {
        v += s->model.g[j][i] * qrate[i];
    }
    for (size_t w = 0; w < s->model.n_wheels; w++) {
        v += s->model.gy[j][w] * yrate[w];
    }
    return v;
}

/* Damper velocity of mount j for state x = [q; qdot] and road rates yd. */
static double damper_velocity(const ds_sim *s, size_t j, const double x[], const double yd[])
{
    return mount_rate(s, j, x + s->model.dof, yd);
}

/* xdot = A x + B0 y + B1 yd + b for region sys. */
static void state_derivative(const ds_sim *s, const ds_region_sys *sys, const double x[], const double y[],
                             const double yd[], double xd[])
{
    size_t n = s->n;
    for (size_t i = 0; i < n; i++) {
        double v = sys->b[i];
        for (size_t k = 0; k < n; k++) {
            v += sys->A[i][k] * x[k];
        }
        for (size_t w = 0; w < s->model.n_wheels; w++) {
            v += sys->B0[i][w] * y[w] + sys->B1[i][w] * yd[w];
        }
        xd[i] = v;
    }
}

/* Damper acceleration dv/dt of mount j, from the full (piece-independent) force balance. */
static double damper_acceleration(const ds_sim *s, const ds_region_sys *sys, size_t j, const double x[],
                                  const double y[], const double yd[], const double ydd[])
{
    double xd[DS_MAX_STATE];
    state_derivative(s, sys, x, y, yd, xd);
    return mount_rate(s, j, xd + s->model.dof, ydd);
}

/* Total load of tyre w [N] (static load plus the linear tyre's force variation) and k_t times its
 * compression, for state x and road y, yd; rates from xd (the state's derivative) and yd, ydd. */
static void tyre_contact(const ds_sim *s, size_t w, const double x[], const double xd[], const double y[],
                         const double yd[], const double ydd[], double out[4])
{
    const ds_model *m = &s->model;
    size_t q = m->wheel_dof[w];
    double S = s->limits.static_load[w];
    out[0] = S + m->k_tyre[w] * (y[w] - x[q]) + m->c_tyre[w] * (yd[w] - x[m->dof + q]);
    out[1] = S + m->k_tyre[w] * (y[w] - x[q]);
    if (xd != NULL) {
        out[2] = m->k_tyre[w] * (yd[w] - xd[q]) + m->c_tyre[w] * (ydd[w] - xd[m->dof + q]);
        out[3] = m->k_tyre[w] * (yd[w] - xd[q]);
    }
}

/* Travel of mount j [m]: g_j . q + gy_j . y. */
static double mount_travel(const ds_sim *s, size_t j, const double x[], const double y[])
{
    return mount_rate(s, j, x, y);
}

/* Value of a switching function at state x in region sys, and (rate != NULL) its time derivative. */
static double watch_value(const ds_sim *s, const ds_region_sys *sys, const watch *wt, const double x[],
                          const double y[], const double yd[], const double ydd[], double *rate)
{
    double xd[DS_MAX_STATE];
    if (rate != NULL) {
        state_derivative(s, sys, x, y, yd, xd);
    }
    switch (wt->kind) {
    case W_DAMPER:
        if (rate != NULL) {
            *rate = mount_rate(s, wt->index, xd + s->model.dof, ydd);
        }
        return damper_velocity(s, wt->index, x, yd);
    case W_TRAVEL:
        if (rate != NULL) {
            *rate = mount_rate(s, wt->index, xd, yd);
        }
        return mount_travel(s, wt->index, x, y);
    default: {
        double c[4] = {0.0, 0.0, 0.0, 0.0};
        tyre_contact(s, wt->index, x, rate != NULL ? xd : NULL, y, yd, ydd, c);
        int load = wt->kind == W_LOAD || c[0] <= c[1];
        if (rate != NULL) {
            *rate = load ? c[2] : c[3];
        }
        return load ? c[0] : c[1];
    }
    }
}

/* Record a contact or stop event at state x and road y, yd; DS_ENOMEM if the log cannot grow. */
static ds_status log_event(ds_sim *s, double t, ds_limit_event_kind kind, size_t index, int rebound, const double x[],
                           const double y[], const double yd[], ds_error *err)
{
    if (s->n_events == s->cap_events) {
        size_t cap = s->cap_events ? 2 * s->cap_events : 64;
        ds_limit_event *e = realloc(s->events, cap * sizeof *e);
        if (e == NULL) {
            return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the contact and stop events");
        }
        s->events = e;
        s->cap_events = cap;
    }
    ds_limit_event *e = &s->events[s->n_events++];
    *e = (ds_limit_event){.t = t, .kind = kind, .index = index, .rebound = rebound};
    if (kind == DS_EVENT_LIFT_OFF || kind == DS_EVENT_TOUCH_DOWN) {
        size_t q = s->model.wheel_dof[index];
        e->x = x[q];
        e->xdot = x[s->model.dof + q];
        e->y = y[index];
        e->ydot = yd[index];
    } else {
        e->x = mount_travel(s, index, x, y);
        e->xdot = mount_rate(s, index, x + s->model.dof, yd);
    }
    return DS_OK;
}

/* Events between the limit states of two regions, at time t, state x, road y, yd. */
static ds_status log_changes(ds_sim *s, const ds_region_sys *a, const ds_region_sys *b, double t, const double x[],
                             const double y[], const double yd[], ds_error *err)
{
    ds_status st = DS_OK;
    for (size_t w = 0; w < s->model.n_wheels && st == DS_OK; w++) {
        if (a->flying[w] != b->flying[w]) {
            st = log_event(s, t, b->flying[w] ? DS_EVENT_LIFT_OFF : DS_EVENT_TOUCH_DOWN, w, 0, x, y, yd, err);
        }
    }
    for (size_t j = 0; j < s->model.n_mounts && st == DS_OK; j++) {
        if (a->stop[j] != DS_STOP_FREE && a->stop[j] != b->stop[j]) {
            st = log_event(s, t, DS_EVENT_STOP_RELEASE, j, a->stop[j] == DS_STOP_REBOUND, x, y, yd, err);
        }
        if (st == DS_OK && b->stop[j] != DS_STOP_FREE && a->stop[j] != b->stop[j]) {
            st = log_event(s, t, DS_EVENT_STOP_ENGAGE, j, b->stop[j] == DS_STOP_REBOUND, x, y, yd, err);
        }
    }
    return st;
}

/* The region of state x: each damper's piece by velocity, ties at a breakpoint broken by the direction of
 * motion (F is continuous, so the acceleration there does not depend on the piece chosen); each tyre in
 * contact when its load and compression are both positive; each stop engaged past its gap. */
static ds_status select_region(ds_sim *s, double t, const double x[], const double y[], const double yd[],
                               const double ydd[], size_t *pool_index, ds_error *err)
{
    region_key key;
    memset(&key, 0, sizeof key);
    for (size_t j = 0; j < s->model.n_mounts; j++) {
        double v = damper_velocity(s, j, x, yd);
        key.piece[j] = ds_damper_piece(&s->damper[j], v);
        double tr = mount_travel(s, j, x, y);
        if (s->limits.bump_k > 0.0 && tr < -s->limits.bump_gap) {
            key.stop[j] = DS_STOP_BUMP;
        } else if (s->limits.rebound_k > 0.0 && tr > s->limits.rebound_gap) {
            key.stop[j] = DS_STOP_REBOUND;
        }
    }
    for (size_t w = 0; s->limits.lift_off && w < s->model.n_wheels; w++) {
        double c[4];
        tyre_contact(s, w, x, NULL, y, yd, ydd, c);
        key.flying[w] = !(c[0] > 0.0 && c[1] > 0.0);
    }
    size_t idx;
    ds_status st = region_get(s, &key, &idx, err);
    if (st != DS_OK) {
        return st;
    }
    int changed = 0;
    for (size_t j = 0; j < s->model.n_mounts; j++) {
        const ds_damper *d = &s->damper[j];
        double v = damper_velocity(s, j, x, yd);
        size_t p = key.piece[j];
        if (p > 0 && v == d->bp[p - 1]) {
            double a = damper_acceleration(s, &s->pool[idx], j, x, y, yd, ydd);
            if (a < 0.0) {
                key.piece[j] = p - 1;
                changed = 1;
            }
        }
    }
    if (changed) {
        st = region_get(s, &key, &idx, err);
        if (st != DS_OK) {
            return st;
        }
    }
    if (s->limited && s->started_regions) {
        st = log_changes(s, &s->pool[*pool_index], &s->pool[idx], t, x, y, yd, err);
        if (st != DS_OK) {
            return st;
        }
    }
    *pool_index = idx;
    return DS_OK;
}

/* ---- one segment with crossings ---- */

static void poly_rates(const ds_sim *s, const ds_road_poly *p, double sigma, double y[], double yd[], double ydd[])
{
    for (size_t w = 0; w < s->model.n_wheels; w++) {
        ds_road_poly_eval(p, w, s->opt.input_order, sigma, &y[w], &yd[w], &ydd[w]);
    }
}

/* g(sigma) = side (value(sigma) - B) of switching function wt and its derivative, from the exact solution.
 * With known != NULL the state at sigma is already known and is used as x instead of being evaluated
 * again. */
static void crossing_function(const ds_sim *s, const ds_region_sys *sys, const ds_modal_forcing *mf,
                              const ds_road_poly *p, const watch *wt, double sigma, const double known[],
                              double *g, double *dg, double x[])
{
    if (known != NULL) {
        memcpy(x, known, s->n * sizeof x[0]);
    } else {
        ds_modal_eval(mf, sys, &s->ws, p, sigma, x);
    }
    double y[DS_MAX_WHEELS], yd[DS_MAX_WHEELS], ydd[DS_MAX_WHEELS];
    poly_rates(s, p, sigma, y, yd, ydd);
    double a;
    double v = watch_value(s, sys, wt, x, y, yd, ydd, &a);
    *g = wt->side * (v - wt->B);
    *dg = wt->side * a * p->length; /* d/dsigma */
}

/* Start for the crossing search: the root in (lo, hi) of the cubic Hermite interpolant of g from its
 * values and slopes at both ends (g(lo) <= 0 < g(hi)); its error is of 4th order in the step, so one or
 * two exact Newton steps finish the job. Falls back to the secant if the cubic misbehaves. */
static double hermite_root(double lo, double hi, double glo, double ghi, double dglo, double dghi)
{
    double L = hi - lo;
    double secant = lo - glo * L / (ghi - glo);
    if (!(secant > lo && secant < hi)) {
        secant = 0.5 * (lo + hi);
    }
    /* p(u) = h00 glo + h10 L dglo + h01 ghi + h11 L dghi, u in [0, 1] */
    double u = (secant - lo) / L;
    for (int it = 0; it < 8; it++) {
        double u2 = u * u, u3 = u2 * u;
        double pv = (2 * u3 - 3 * u2 + 1) * glo + (u3 - 2 * u2 + u) * L * dglo + (-2 * u3 + 3 * u2) * ghi +
                    (u3 - u2) * L * dghi;
        double dp = (6 * u2 - 6 * u) * glo + (3 * u2 - 4 * u + 1) * L * dglo + (-6 * u2 + 6 * u) * ghi +
                    (3 * u2 - 2 * u) * L * dghi;
        if (dp == 0.0) {
            break;
        }
        double next = u - pv / dp;
        if (!(next > 0.0 && next < 1.0)) {
            return secant;
        }
        if (fabs(next - u) < 1e-15) {
            u = next;
            break;
        }
        u = next;
    }
    double sig = lo + u * L;
    return sig > lo && sig < hi ? sig : secant;
}

/* Earliest sigma in (lo, hi] where g crosses zero, with g(lo) <= 0 < g(hi): safeguarded Newton. The state
 * at the returned instant (the last one evaluated) goes to x_out. */
static double locate_crossing(const ds_sim *s, const ds_region_sys *sys, const ds_modal_forcing *mf,
                              const ds_road_poly *p, const watch *wt, double lo, double hi, double glo, double ghi,
                              double dglo, double dghi, double x_out[])
{
    double sig = hermite_root(lo, hi, glo, ghi, dglo, dghi);
    for (int it = 0; it < NEWTON_MAX_ITERATIONS; it++) {
        double g, dg;
        crossing_function(s, sys, mf, p, wt, sig, NULL, &g, &dg, x_out);
        if (g > 0.0) {
            hi = sig;
        } else {
            lo = sig;
        }
        if (g == 0.0) {
            return sig;
        }
        double next = dg != 0.0 ? sig - g / dg : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) {
            next = 0.5 * (lo + hi);
        }
        /* Newton converges quadratically: once the update is this small the evaluated instant is the
         * crossing to well below the tolerance, and its state is the one to keep. */
        if (fabs(next - sig) <= CROSSING_SIGMA_TOLERANCE || hi - lo <= CROSSING_SIGMA_TOLERANCE) {
            break;
        }
        sig = next;
    }
    return sig;
}

/* The region entered when switching function wt of region sys is crossed. */
static region_key neighbour(const ds_sim *s, const ds_region_sys *sys, const watch *wt)
{
    region_key k = key_of(s, sys);
    size_t i = wt->index;
    switch (wt->kind) {
    case W_DAMPER:
        k.piece[i] = wt->side > 0.0 ? k.piece[i] + 1 : k.piece[i] - 1;
        break;
    case W_LOAD:
        k.flying[i] = 1;
        break;
    case W_TOUCH:
        k.flying[i] = 0;
        break;
    case W_TRAVEL:
        k.stop[i] = k.stop[i] != DS_STOP_FREE ? DS_STOP_FREE : (wt->side < 0.0 ? DS_STOP_BUMP : DS_STOP_REBOUND);
        break;
    }
    return k;
}

/* 1 when state x with road y, yd at a step's end is outside region sys (some switching function crossed). */
static int outside_region(const ds_sim *s, const ds_region_sys *sys, const double x[], const double y[],
                          const double yd[])
{
    watch wl[MAX_WATCHES];
    size_t nw = region_watches(s, sys, wl);
    for (size_t k = 0; k < nw; k++) {
        double v = watch_value(s, sys, &wl[k], x, y, yd, NULL, NULL);
        if (wl[k].side * (v - wl[k].B) > 0.0) {
            return 1;
        }
    }
    return 0;
}

/* Advance x over one segment of length L = p->length, starting at time t0, from sigma = 0 to 1 in region
 * *ridx, splitting at every crossing of a switching function (damper breakpoint, tyre contact, stop gap).
 * x_end (may be NULL) is the end state in the starting region when already known. */
static ds_status advance_segment(ds_sim *s, const ds_road_poly *p, double t0, double x[], size_t *ridx,
                                 const double x_end[], ds_error *err)
{
    double sigma0 = 0.0;
    double xa[DS_MAX_STATE];
    memcpy(xa, x, sizeof xa);
    for (int pass = 0; pass < MAX_CROSSINGS_PER_STEP; pass++) {
        ds_region_sys *sys = &s->pool[*ridx];
        ds_modal_forcing mf;
        ds_modal_forcing_init(&mf, sys, &s->ws, p, sigma0, xa);
        double xe[DS_MAX_STATE];
        if (pass == 0 && x_end != NULL) {
            memcpy(xe, x_end, sizeof xe); /* the fast path already has the end state of this region */
        } else {
            ds_modal_eval(&mf, sys, &s->ws, p, 1.0, xe);
        }
        double y[DS_MAX_WHEELS], yd[DS_MAX_WHEELS], ydd[DS_MAX_WHEELS];
        poly_rates(s, p, 1.0, y, yd, ydd);

        double best = INFINITY;
        double xbest[DS_MAX_STATE] = {0};
        watch wl[MAX_WATCHES];
        size_t n_watch = region_watches(s, sys, wl);
        size_t best_k = 0;
        for (size_t k = 0; k < n_watch; k++) {
            const watch *wt = &wl[k];
            double v = watch_value(s, sys, wt, xe, y, yd, ydd, NULL);
            if (!(wt->side * (v - wt->B) > 0.0)) {
                continue;
            }
            double xt[DS_MAX_STATE], xc[DS_MAX_STATE];
            double glo, dglo, ghi, dghi;
            crossing_function(s, sys, &mf, p, wt, sigma0, xa, &glo, &dglo, xt);
            crossing_function(s, sys, &mf, p, wt, 1.0, xe, &ghi, &dghi, xt);
            double lo = sigma0;
            if (glo >= 0.0) {
                /* We start on (or, by rounding, just past) this boundary, having just come in through it:
                 * find an instant strictly inside before searching for the exit. */
                int found = 0;
                for (int i = 1; i <= 50; i++) {
                    double cand = sigma0 + (1.0 - sigma0) * ldexp(1.0, -i);
                    double gc, dgc;
                    crossing_function(s, sys, &mf, p, wt, cand, NULL, &gc, &dgc, xt);
                    if (gc < 0.0) {
                        lo = cand;
                        glo = gc;
                        dglo = dgc;
                        found = 1;
                        break;
                    }
                }
                if (!found) {
                    lo = sigma0; /* tangential: cross at once */
                    glo = 0.0;
                }
            }
            double sc;
            if (glo == 0.0 && lo == sigma0) {
                sc = sigma0;
                memcpy(xc, xa, sizeof xc);
            } else {
                sc = locate_crossing(s, sys, &mf, p, wt, lo, 1.0, glo, ghi, dglo, dghi, xc);
            }
            if (sc < best) {
                best = sc;
                best_k = k;
                memcpy(xbest, xc, sizeof xbest);
            }
        }
        if (best == INFINITY) {
            memcpy(x, xe, sizeof xe);
            return DS_OK;
        }
        /* Move to the crossing and switch to the neighbouring region. */
        memcpy(xa, xbest, sizeof xa);
        const watch *wt = &wl[best_k];
        region_key key = neighbour(s, sys, wt);
        size_t from = *ridx;
        ds_status st = region_get(s, &key, ridx, err);
        if (st != DS_OK) {
            return st;
        }
        if (wt->kind == W_DAMPER) {
            s->stats.crossings++;
        } else {
            double yb[DS_MAX_WHEELS], ydb[DS_MAX_WHEELS], yddb[DS_MAX_WHEELS];
            poly_rates(s, p, best, yb, ydb, yddb);
            st = log_changes(s, &s->pool[from], &s->pool[*ridx], t0 + best * p->length, xbest, yb, ydb, err);
            if (st != DS_OK) {
                return st;
            }
        }
        sigma0 = best;
    }
    /* Chattering: with a mode far faster than the step (a tiny mass next to a stiff damper piece) the damper
     * velocity is pinned to a breakpoint and flips across it. Say which mode and how fast. */
    const ds_region_sys *sys = &s->pool[*ridx];
    double fastest = 0.0;
    for (size_t i = 0; i < s->n; i++) {
        fastest = fmax(fastest, cabs(sys->lam[i]));
    }
    return ds_error_set(err, DS_ENUMERIC, NULL, fastest,
                        "the damper velocity chatters across a breakpoint at t = %.9g s (more than %d crossings in one "
                        "%.3g s step): the car's fastest mode, |p| = %.3g rad/s, is far faster than the damper curve "
                        "allows; check the masses and rates (a tiny mass?)",
                        (double)s->step_index * s->h, MAX_CROSSINGS_PER_STEP, s->h, fastest);
}

/* Velocity jump from a jump dy of the road heights at one instant: the road-rate terms carry dy delta(t).
 * A damper tied to the road (quarter1) sees an unbounded velocity during the impulse, so it acts with the
 * slope of its outermost piece in that direction. */
static ds_status apply_jump(ds_sim *s, const double dy[], const double y_after[], ds_error *err)
{
    double c[DS_MAX_MOUNTS];
    for (size_t j = 0; j < s->model.n_mounts; j++) {
        const ds_damper *d = &s->damper[j];
        double dv = 0.0;
        for (size_t w = 0; w < s->model.n_wheels; w++) {
            dv += s->model.gy[j][w] * dy[w];
        }
        c[j] = dv > 0.0 ? d->slope[d->n_bp] : d->slope[0];
    }
    double A[DS_MAX_STATE][DS_MAX_STATE], B0[DS_MAX_STATE][DS_MAX_WHEELS], B1[DS_MAX_STATE][DS_MAX_WHEELS];
    ds_model_state_space(&s->model, c, NULL, A, B0, B1, NULL);
    double dy_eff[DS_MAX_WHEELS];
    for (size_t w = 0; w < s->model.n_wheels; w++) {
        dy_eff[w] = dy[w];
        if (s->limits.lift_off) {
            /* A tyre only pushes: a road falling away gives no (pulling) impulse, and a road rising into
             * the wheel only the part of its rise that ends in compression (d_after, the tyre's compression
             * just after the jump). */
            size_t q = s->model.wheel_dof[w];
            double d_after = s->limits.static_load[w] / s->model.k_tyre[w] + y_after[w] - s->x[q];
            dy_eff[w] = dy[w] > 0.0 ? fmax(0.0, fmin(dy[w], d_after)) : 0.0;
        }
    }
    for (size_t i = 0; i < s->n; i++) {
        for (size_t w = 0; w < s->model.n_wheels; w++) {
            s->x[i] += B1[i][w] * dy_eff[w];
        }
    }
    (void)err;
    return DS_OK;
}

/* Process the road events at time t: jets jump from left limits to right limits. */
static ds_status cross_event(ds_sim *s, double t, ds_error *err)
{
    double jl[DS_MAX_WHEELS][3], jr[DS_MAX_WHEELS][3];
    jets_at(s, t, 1, jl);
    jets_at(s, t, 0, jr);
    double dy[DS_MAX_WHEELS];
    int jump = 0;
    for (size_t w = 0; w < s->model.n_wheels; w++) {
        dy[w] = jr[w][0] - jl[w][0];
        jump |= dy[w] != 0.0;
    }
    if (jump) {
        double y_after[DS_MAX_WHEELS];
        for (size_t w = 0; w < s->model.n_wheels; w++) {
            y_after[w] = jr[w][0];
        }
        ds_status st = apply_jump(s, dy, y_after, err);
        if (st != DS_OK) {
            return st;
        }
    }
    s->stats.events++;
    double y[DS_MAX_WHEELS], yd[DS_MAX_WHEELS], ydd[DS_MAX_WHEELS];
    for (size_t w = 0; w < s->model.n_wheels; w++) {
        y[w] = jr[w][0];
        yd[w] = jr[w][1];
        ydd[w] = jr[w][2];
    }
    return select_region(s, t, s->x, y, yd, ydd, &s->region, err);
}

/* Road events of every wheel that belong to the step (ta, tb]: those in (ta + tol, tb + tol], so an
 * event that rounding puts a hair after tb is still handled at tb, and never twice. Sorted, duplicates
 * dropped, clamped to tb; returns the count. */
static size_t step_events(const ds_sim *s, double ta, double tb, double ev[], size_t cap)
{
    size_t n = 0;
    double tol = EVENT_TIME_TOLERANCE * s->h;
    for (size_t w = 0; w < s->model.n_wheels; w++) {
        double buf[64];
        double d = s->model.delay[w];
        size_t k = ds_road_events(&s->road, ta + tol - d, tb + tol - d, buf, 64);
        if (k > 64) {
            k = 64;
        }
        for (size_t i = 0; i < k && n < cap; i++) {
            ev[n++] = fmin(buf[i] + d, tb);
        }
    }
    for (size_t i = 1; i < n; i++) {
        double v = ev[i];
        size_t k = i;
        while (k > 0 && ev[k - 1] > v) {
            ev[k] = ev[k - 1];
            k--;
        }
        ev[k] = v;
    }
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        if (m == 0 || ev[i] - ev[m - 1] > tol) {
            ev[m++] = ev[i];
        }
    }
    return m;
}

/* One internal step from t = step_index h to (step_index + 1) h. */
static ds_status internal_step(ds_sim *s, ds_error *err)
{
    double ta = (double)s->step_index * s->h;
    double tb = (double)(s->step_index + 1) * s->h;
    double ev[130];
    size_t n_ev = step_events(s, ta, tb, ev, 128);
    ds_status st;
    if (n_ev == 0) {
        /* Fast path: the precomputed exact transition of the region, then check every damper stayed on
         * its piece; if not, redo the step with crossings located. */
        double jb[DS_MAX_WHEELS][3];
        jets_at(s, tb, 1, jb);
        double Jseg[DS_MAX_WHEELS][DS_SIM_MAX_JET];
        double ja[DS_MAX_WHEELS][3];
        for (size_t w = 0; w < s->model.n_wheels; w++) {
            for (size_t m = 0; m < 3; m++) {
                ja[w][m] = s->J[w][m];
            }
        }
        segment_jets(s, ja, jb, Jseg);
        const ds_region_sys *sys = &s->pool[s->region];
        double xe[DS_MAX_STATE];
        size_t n = s->n;
        size_t nz = n + s->model.n_wheels * s->ws.n_jet;
        double z[DS_MAX_STATE + DS_MAX_WHEELS * DS_SIM_MAX_JET];
        memcpy(z, s->x, n * sizeof z[0]);
        for (size_t w = 0; w < s->model.n_wheels; w++) {
            memcpy(z + n + w * s->ws.n_jet, Jseg[w], s->ws.n_jet * sizeof z[0]);
        }
        for (size_t i = 0; i < n; i++) {
            double v = sys->Gam[i];
            const double *row = sys->T[i];
            for (size_t k = 0; k < nz; k++) {
                v += row[k] * z[k];
            }
            xe[i] = v;
        }
        double y[DS_MAX_WHEELS], yd[DS_MAX_WHEELS];
        for (size_t w = 0; w < s->model.n_wheels; w++) {
            y[w] = jb[w][0];
            yd[w] = jb[w][1];
        }
        int inside = 1;
        if (s->limited) {
            inside = !outside_region(s, sys, xe, y, yd);
        } else {
            for (size_t j = 0; j < s->model.n_mounts; j++) {
                double v = damper_velocity(s, j, xe, yd);
                if (v > sys->hi[j] || v < sys->lo[j]) {
                    inside = 0;
                }
            }
        }
        if (inside) {
            memcpy(s->x, xe, sizeof xe);
        } else {
            ds_road_poly p;
            ds_road_poly_from_jets(&p, &s->ws, Jseg, s->h);
            st = advance_segment(s, &p, ta, s->x, &s->region, xe, err);
            if (st != DS_OK) {
                return st;
            }
        }
        memcpy(s->J, jb, sizeof jb); /* no event: left and right limits agree */
    } else {
        double t = ta;
        double tol = EVENT_TIME_TOLERANCE * s->h;
        for (size_t e = 0; e <= n_ev; e++) {
            double tn = e < n_ev ? ev[e] : tb;
            if (e == n_ev && tb - t <= tol) {
                break; /* the last event was the step end itself */
            }
            if (tn > t) {
                double jb[DS_MAX_WHEELS][3], ja[DS_MAX_WHEELS][3];
                jets_at(s, tn, 1, jb);
                for (size_t w = 0; w < s->model.n_wheels; w++) {
                    for (size_t m = 0; m < 3; m++) {
                        ja[w][m] = s->J[w][m];
                    }
                }
                double Jseg[DS_MAX_WHEELS][DS_SIM_MAX_JET];
                segment_jets(s, ja, jb, Jseg);
                ds_road_poly p;
                ds_road_poly_from_jets(&p, &s->ws, Jseg, tn - t);
                st = advance_segment(s, &p, t, s->x, &s->region, NULL, err);
                if (st != DS_OK) {
                    return st;
                }
                t = tn;
            }
            if (e < n_ev) {
                st = cross_event(s, ev[e], err);
                if (st != DS_OK) {
                    return st;
                }
                jets_at(s, ev[e], 0, s->J);
            }
        }
        jets_at(s, tb, 0, s->J);
    }
    s->step_index++;
    s->stats.steps++;
    return DS_OK;
}

/* ---- public API ---- */

static ds_status check_options(const ds_sim_options *opt, size_t n_ch, ds_error *err)
{
    if (!(opt->duration > 0.0) || !isfinite(opt->duration)) {
        return ds_error_set(err, DS_EINVAL, "duration", opt->duration,
                            "duration = %g s: must be a finite number > 0", opt->duration);
    }
    if (!(opt->rate > 0.0) || !isfinite(opt->rate)) {
        return ds_error_set(err, DS_EINVAL, "rate", opt->rate, "rate = %g Hz: must be a finite number > 0",
                            opt->rate);
    }
    if (opt->substeps < 1 || opt->substeps > 10000) {
        return ds_error_set(err, DS_EINVAL, "substeps", (double)opt->substeps,
                            "substeps = %u: must be 1 to 10000", opt->substeps);
    }
    if (!(opt->bump_k >= 0.0) || !isfinite(opt->bump_k) || !(opt->rebound_k >= 0.0) || !isfinite(opt->rebound_k)) {
        int b = !(opt->bump_k >= 0.0) || !isfinite(opt->bump_k);
        return ds_error_set(err, DS_EINVAL, b ? "bump_k" : "rebound_k", b ? opt->bump_k : opt->rebound_k,
                            "%s = %g N/m: must be a finite number > 0 (0: no stop)", b ? "bump_k" : "rebound_k",
                            b ? opt->bump_k : opt->rebound_k);
    }
    if ((opt->bump_k > 0.0 && !(opt->bump_gap > 0.0 && isfinite(opt->bump_gap))) ||
        (opt->rebound_k > 0.0 && !(opt->rebound_gap > 0.0 && isfinite(opt->rebound_gap)))) {
        int b = opt->bump_k > 0.0 && !(opt->bump_gap > 0.0 && isfinite(opt->bump_gap));
        return ds_error_set(err, DS_EINVAL, b ? "bump_gap" : "rebound_gap", b ? opt->bump_gap : opt->rebound_gap,
                            "%s = %g m: must be a finite number > 0 (travel from static equilibrium)",
                            b ? "bump_gap" : "rebound_gap", b ? opt->bump_gap : opt->rebound_gap);
    }
    if (opt->input_order != 1 && opt->input_order != 3 && opt->input_order != 5) {
        return ds_error_set(err, DS_EINVAL, "input_order", (double)opt->input_order,
                            "input_order = %u: must be 1, 3 or 5", opt->input_order);
    }
    double samples = floor(opt->duration * opt->rate + 1e-9) + 1.0;
    double limit = opt->max_samples ? (double)opt->max_samples
                                    : floor(ds_budget_bytes(opt->max_bytes) / (sizeof(double) * (double)n_ch));
    if (samples > limit) {
        return ds_error_set(err, DS_ETOOBIG, "duration", opt->duration,
                            "duration %g s at rate %g Hz is %.0f samples of %zu channels: more than the %.0f "
                            "samples allowed (%.3g GB); shorten the run, lower the rate or raise --max-memory",
                            opt->duration, opt->rate, samples, n_ch, limit,
                            limit * (double)n_ch * sizeof(double) / 1e9);
    }
    return DS_OK;
}

size_t ds_sim_model_channels(ds_model_kind kind)
{
    size_t n_ch = 0;
    (void)ds_sim_channel_table(kind, &n_ch);
    return n_ch;
}

ds_sim *ds_sim_alloc(const ds_model *model, const ds_damper dampers[], size_t n_dampers, const ds_road *road,
                     const ds_sim_options *opt, ds_error *err)
{
    if (model == NULL || dampers == NULL || road == NULL || opt == NULL) {
        ds_error_set(err, DS_EINVAL, NULL, NAN, "ds_sim_alloc: model, dampers, road and options are required");
        return NULL;
    }
    if (n_dampers != model->n_mounts) {
        ds_error_set(err, DS_EBADLEN, "dampers", (double)n_dampers,
                     "%zu dampers given: the %s model has %zu damper mounts", n_dampers,
                     ds_model_kind_name(model->kind), model->n_mounts);
        return NULL;
    }
    size_t n_ch;
    const ch_desc *ch = ds_sim_channel_table(model->kind, &n_ch);
    if (check_options(opt, n_ch, err) != DS_OK) {
        return NULL;
    }
    ds_sim *s = calloc(1, sizeof *s);
    if (s == NULL) {
        ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the simulation");
        return NULL;
    }
    s->model = *model;
    /* The road's wheel pattern (road.h excitation), when it names one, on the simulator's copy. */
    if (ds_model_excite_road(&s->model, road, err) != DS_OK) {
        free(s);
        return NULL;
    }
    for (size_t j = 0; j < n_dampers; j++) {
        s->damper[j] = dampers[j];
    }
    s->road = *road;
    s->opt = *opt;
    s->ch = ch;
    s->n_ch = n_ch;
    for (size_t c = 0; c < n_ch; c++) {
        static const size_t base[] = {
            [CH_TIME] = SLOT_TIME,
            [CH_ROAD] = SLOT_ROAD,
            [CH_ROAD_RATE] = SLOT_ROAD_RATE,
            [CH_Q] = SLOT_Q,
            [CH_QDOT] = SLOT_QDOT,
            [CH_QDDOT] = SLOT_QDDOT,
            [CH_JERK] = SLOT_JERK,
            [CH_TRAVEL] = SLOT_TRAVEL,
            [CH_DAMPER_VELOCITY] = SLOT_DAMPER_VELOCITY,
            [CH_DAMPER_FORCE] = SLOT_DAMPER_FORCE,
            [CH_DAMPER_REGION] = SLOT_DAMPER_REGION,
            [CH_TYRE_FORCE] = SLOT_TYRE,
        };
        s->slot_of_channel[c] = base[ch[c].kind] + ch[c].index;
    }
    s->n = 2 * model->dof;
    s->steps_per_sample = opt->substeps;
    s->h = 1.0 / (opt->rate * (double)opt->substeps);
    s->n_region_slots = 1;
    for (size_t j = 0; j < model->n_mounts; j++) {
        s->radix[j] = s->n_region_slots;
        s->n_region_slots *= s->damper[j].n_bp + 1;
    }
    /* The car's limits: each wheel that may fly doubles the regions, each mount with stops triples them. */
    double n_regions = (double)s->n_region_slots;
    if (opt->lift_off || opt->bump_k > 0.0 || opt->rebound_k > 0.0) {
        if (opt->lift_off && !model->has_tyre) {
            ds_error_set(err, DS_EINVAL, "lift_off", 1.0, "lift-off needs a tyre: the %s model has none",
                         ds_model_kind_name(model->kind));
            free(s);
            return NULL;
        }
        s->limited = 1;
        s->limits.lift_off = opt->lift_off;
        s->limits.bump_gap = opt->bump_gap;
        s->limits.bump_k = opt->bump_k;
        s->limits.rebound_gap = opt->rebound_gap;
        s->limits.rebound_k = opt->rebound_k;
        n_regions *= pow(opt->lift_off ? 2.0 : 1.0, (double)model->n_wheels) *
                     pow(opt->bump_k > 0.0 || opt->rebound_k > 0.0 ? 3.0 : 1.0, (double)model->n_mounts);
    }
    if (model->has_tyre) {
        ds_static_state ss;
        ds_model_static_state(model, &ss);
        for (size_t w = 0; w < model->n_wheels; w++) {
            s->limits.static_load[w] = ss.tyre_load[w];
        }
    }
    s->pool_cap = n_regions < MAX_REGION_POOL ? (size_t)n_regions : MAX_REGION_POOL;
    size_t table = 16;
    while (table < 2 * s->pool_cap) {
        table *= 2;
    }
    s->hash_mask = table - 1;
    s->hash_key = malloc(table * sizeof *s->hash_key);
    s->hash_index = malloc(table * sizeof *s->hash_index);
    s->pool = malloc(s->pool_cap * sizeof *s->pool);
    if (s->hash_key == NULL || s->hash_index == NULL || s->pool == NULL) {
        ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the damper regions");
        ds_sim_free(s);
        return NULL;
    }
    for (size_t i = 0; i < table; i++) {
        s->hash_index[i] = -1;
    }
    if (ds_region_ws_init(&s->ws, s->n, model->n_wheels, opt->input_order, err) != DS_OK) {
        ds_sim_free(s);
        return NULL;
    }
    /* At rest at t = 0; the road's events at t = 0 (a step edge) are applied at once, so the first
     * recorded sample is the state just after them. */
    jets_at(s, 0.0, 1, s->J);
    double y[DS_MAX_WHEELS] = {0}, yd[DS_MAX_WHEELS] = {0}, ydd[DS_MAX_WHEELS] = {0};
    for (size_t w = 0; w < model->n_wheels; w++) {
        y[w] = s->J[w][0];
        yd[w] = s->J[w][1];
        ydd[w] = s->J[w][2];
    }
    if (select_region(s, 0.0, s->x, y, yd, ydd, &s->region, err) != DS_OK) {
        ds_sim_free(s);
        return NULL;
    }
    s->started_regions = 1;
    double ev[8];
    size_t n0 = 0;
    for (size_t w = 0; w < model->n_wheels; w++) {
        double d = model->delay[w];
        n0 += ds_road_events(road, -1.0 - d, EVENT_TIME_TOLERANCE * s->h - d, ev, 8);
    }
    if (n0 > 0) {
        if (cross_event(s, 0.0, err) != DS_OK) {
            ds_sim_free(s);
            return NULL;
        }
        jets_at(s, 0.0, 0, s->J);
    }
    return s;
}

void ds_sim_free(ds_sim *sim)
{
    if (sim == NULL) {
        return;
    }
    ds_region_ws_free(&sim->ws);
    free(sim->hash_key);
    free(sim->hash_index);
    free(sim->pool);
    free(sim->events);
    free(sim);
}

ds_status ds_sim_step(ds_sim *sim, ds_error *err)
{
    for (size_t k = 0; k < sim->steps_per_sample; k++) {
        ds_status st = internal_step(sim, err);
        if (st != DS_OK) {
            return st;
        }
    }
    return DS_OK;
}

double ds_sim_time(const ds_sim *sim)
{
    return (double)sim->step_index * sim->h;
}

void ds_sim_state(const ds_sim *sim, double q[], double qdot[])
{
    size_t dof = sim->model.dof;
    for (size_t i = 0; i < dof; i++) {
        q[i] = sim->x[i];
        qdot[i] = sim->x[dof + i];
    }
}

void ds_sim_get_stats(const ds_sim *sim, ds_sim_stats *stats)
{
    *stats = sim->stats;
    stats->limit_events = sim->n_events;
}

const ds_limit_event *ds_sim_limit_events(const ds_sim *sim, size_t *n)
{
    *n = sim->n_events;
    return sim->n_events ? sim->events : NULL;
}

/* Every channel's value at the current instant, in channel order, into row[0..n_ch). */
static void sample_row(const ds_sim *s, double row[])
{
    const ds_model *m = &s->model;
    size_t dof = m->dof;
    double y[DS_MAX_WHEELS], yd[DS_MAX_WHEELS], ydd[DS_MAX_WHEELS];
    for (size_t w = 0; w < m->n_wheels; w++) {
        y[w] = s->J[w][0];
        yd[w] = s->J[w][1];
        ydd[w] = s->J[w][2];
    }
    const ds_region_sys *sys = &s->pool[s->region];
    /* The upper half of xdot is qdot itself (A = [[0, I], [..]]): only the lower rows are computed.
     * acc = lower rows of A x + B0 y + B1 yd + b; jerk = lower rows of A xdot + B0 yd + B1 ydd. */
    double xd[DS_MAX_STATE], xdd[DS_MAX_STATE];
    size_t n = s->n;
    for (size_t r = 0; r < dof; r++) {
        xd[r] = s->x[dof + r];
    }
    for (size_t r = dof; r < n; r++) {
        double v = sys->b[r];
        for (size_t k = 0; k < n; k++) {
            v += sys->A[r][k] * s->x[k];
        }
        for (size_t w = 0; w < m->n_wheels; w++) {
            v += sys->B0[r][w] * y[w] + sys->B1[r][w] * yd[w];
        }
        xd[r] = v;
    }
    for (size_t r = dof; r < n; r++) {
        double v = 0.0;
        for (size_t k = 0; k < n; k++) {
            v += sys->A[r][k] * xd[k];
        }
        for (size_t w = 0; w < m->n_wheels; w++) {
            v += sys->B0[r][w] * yd[w] + sys->B1[r][w] * ydd[w];
        }
        xdd[r] = v;
    }
    /* Every quantity a channel can show, in one table (layout: value_slot), then one gather per channel. */
    double val[VALUE_SLOTS];
    val[SLOT_TIME] = ds_sim_time(s);
    for (size_t w = 0; w < m->n_wheels; w++) {
        size_t q = m->wheel_dof[w];
        val[SLOT_ROAD + w] = y[w];
        val[SLOT_ROAD_RATE + w] = yd[w];
        val[SLOT_TYRE + w] = sys->flying[w] ? -s->limits.static_load[w] /* in flight: no load at all */
                                            : m->k_tyre[w] * (y[w] - s->x[q]) + m->c_tyre[w] * (yd[w] - s->x[dof + q]);
    }
    for (size_t k = 0; k < dof; k++) {
        val[SLOT_Q + k] = s->x[k];
        val[SLOT_QDOT + k] = s->x[dof + k];
        val[SLOT_QDDOT + k] = xd[dof + k];
        val[SLOT_JERK + k] = xdd[dof + k];
    }
    for (size_t j = 0; j < m->n_mounts; j++) {
        double v = damper_velocity(s, j, s->x, yd);
        double tr = 0.0;
        for (size_t q = 0; q < dof; q++) {
            tr += m->g[j][q] * s->x[q];
        }
        for (size_t w = 0; w < m->n_wheels; w++) {
            tr += m->gy[j][w] * y[w];
        }
        val[SLOT_TRAVEL + j] = tr;
        val[SLOT_DAMPER_VELOCITY + j] = v;
        val[SLOT_DAMPER_FORCE + j] = ds_damper_force(&s->damper[j], v);
        val[SLOT_DAMPER_REGION + j] = (double)ds_damper_region(&s->damper[j], v);
    }
    for (size_t c = 0; c < s->n_ch; c++) {
        row[c] = val[s->slot_of_channel[c]];
    }
}

/* Write every channel's value at the current instant into column i. */
static void record(const ds_sim *s, ds_channels *out, size_t i)
{
    double row[DS_MAX_CHANNELS];
    sample_row(s, row);
    double *col = out->data + i;
    size_t stride = out->n;
    for (size_t c = 0; c < s->n_ch; c++, col += stride) {
        *col = row[c];
    }
}

size_t ds_sim_channel_count(const ds_sim *sim)
{
    return sim->n_ch;
}

const char *ds_sim_channel_name(const ds_sim *sim, size_t c)
{
    return c < sim->n_ch ? sim->ch[c].name : NULL;
}

const char *ds_sim_channel_unit(const ds_sim *sim, size_t c)
{
    return c < sim->n_ch ? sim->ch[c].unit : NULL;
}

size_t ds_sim_samples_left(const ds_sim *sim)
{
    double remaining = sim->opt.duration - ds_sim_time(sim);
    return (size_t)floor(remaining * sim->opt.rate + 1e-9) + 1;
}

/* The streaming path (issue 15): the same samples as ds_sim_run, handed to the observer one row at a
 * time instead of being stored, so a summary costs no memory traffic beyond the row. */
ds_status ds_sim_run_observed(ds_sim *sim, ds_sim_observer observer, void *user, size_t *n_done, ds_error *err)
{
    if (observer == NULL) {
        return ds_error_set(err, DS_EINVAL, "observer", NAN, "observer is NULL");
    }
    const size_t n = ds_sim_samples_left(sim);
    double row[DS_MAX_CHANNELS];
    size_t i = 0;
    ds_status st = DS_OK;
    for (; i < n; i++) {
        if (i > 0) {
            st = ds_sim_step(sim, err);
            if (st != DS_OK) {
                break;
            }
        }
        sample_row(sim, row);
        if (observer(user, i, row, sim->n_ch) != 0) {
            i++;
            break;
        }
    }
    if (n_done != NULL) {
        *n_done = i;
    }
    return st;
}

ds_status ds_sim_run(ds_sim *sim, ds_channels **out, ds_error *err)
{
    size_t n = ds_sim_samples_left(sim);
    ds_channels *ch = calloc(1, sizeof *ch);
    if (ch == NULL) {
        return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the channels");
    }
    ch->n = n;
    ch->n_ch = sim->n_ch;
    ch->rate = sim->opt.rate;
    for (size_t c = 0; c < sim->n_ch; c++) {
        ch->name[c] = sim->ch[c].name;
        ch->unit[c] = sim->ch[c].unit;
    }
    ch->data = malloc(n * sim->n_ch * sizeof *ch->data);
    if (ch->data == NULL) {
        free(ch);
        /* The size was accepted by check_options: failing now is the machine's memory, not the input. */
        return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for %zu samples of %zu channels (%.3g GB)",
                            n, sim->n_ch, (double)n * (double)sim->n_ch * (double)sizeof *ch->data / 1e9);
    }
    for (size_t i = 0; i < n; i++) {
        if (i > 0) {
            ds_status st = ds_sim_step(sim, err);
            if (st != DS_OK) {
                ds_channels_free(ch);
                return st;
            }
        }
        record(sim, ch, i);
    }
    if (sim->n_events > 0) {
        ch->events = malloc(sim->n_events * sizeof *ch->events);
        if (ch->events == NULL) {
            ds_channels_free(ch);
            return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the contact and stop events");
        }
        memcpy(ch->events, sim->events, sim->n_events * sizeof *ch->events);
        ch->n_events = sim->n_events;
    }
    *out = ch;
    return DS_OK;
}

ds_status ds_simulate(const ds_model *model, const ds_damper dampers[], size_t n_dampers, const ds_road *road,
                      const ds_sim_options *opt, ds_channels **out, ds_error *err)
{
    /* A local record when the caller passes none, so the status says why (DS_ENOMEM, DS_ETOOBIG, ...). */
    ds_error local;
    ds_error_clear(&local);
    ds_sim *s = ds_sim_alloc(model, dampers, n_dampers, road, opt, err != NULL ? err : &local);
    if (s == NULL) {
        return err != NULL ? err->code : local.code;
    }
    ds_status st = ds_sim_run(s, out, err);
    ds_sim_free(s);
    return st;
}
