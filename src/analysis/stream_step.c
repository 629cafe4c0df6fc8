/* stream_step.c: step metrics computed while a step simulation runs (stream.h, step_live), so a run
 * that needs only its step numbers stores no channel. The definitions are those of stepinfo.c, sample
 * for sample: the final values are the static equilibrium K q = Kt y_end with y_end the road's height
 * under each wheel at the last sample, known before the run from the road itself (ds_sim_road_height)
 * and checked against the last recorded road sample at the end; rise time from the first sample at or
 * above 90 % and the last one below 10 % before it; settling from the last sample outside +-2 %; peaks
 * as the first sample of the largest magnitude; extremes with fmin / fmax.
 * SPDX-License-Identifier: MIT */
#include "stream_step_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/equilibrium.h>

#define RISE_LOW 0.1       /* as stepinfo.c */
#define RISE_HIGH 0.9
#define SETTLING_BAND 0.02
#define ZERO_FINAL_RTOL 1e-9

/* The running state of one coordinate's stepinfo. */
typedef struct coord_acc {
    size_t x, acc, jerk;  /* channel indices (jerk: (size_t)-1 when not recorded) */
    double F, s;          /* |final| and its sign; F = 0: a coordinate that settles at 0 */
    double q_final;
    double y_peak, t_peak;        /* first sample of the largest |y| */
    double zmax, zmin, z0;
    int have_hi;                  /* the first sample at or above 90 % was seen */
    double t_hi;                  /* its crossing */
    double lo_t0, lo_z0, lo_t1, lo_z1; /* the last sample below 10 % (and the next) before t_hi */
    int lo_seen, lo_need_next;
    double out_t0, out_z0, out_t1, out_z1; /* the last sample outside the settling band (and the next) */
    int out_seen, out_need_next;
    double prev_t, prev_z;
    double a_peak, a_peak_t, a_ss; /* acceleration: signed peak, its time, sum of squares */
    double j_peak;
} coord_acc;

typedef struct mount_acc {
    size_t travel, vel, force;
    double lo[3], hi[3];
} mount_acc;

struct ds_step_live {
    size_t n;                      /* samples seen */
    double t_first, t_prev;        /* the first and the latest sample's time */
    size_t t_ch;                   /* the time channel */
    size_t road_ch[DS_MAX_WHEELS]; /* road channel per wheel ((size_t)-1 when none) */
    double y_end[DS_MAX_WHEELS];   /* predicted final road heights */
    double last_road[DS_MAX_WHEELS];
    int bad;                       /* a non-finite or non-increasing sample was seen */
    size_t dof, n_mounts, n_wheels;
    const char *coord_name[DS_MAX_DOF];
    const char *mount_name[DS_MAX_MOUNTS];
    coord_acc c[DS_MAX_DOF];
    mount_acc m[DS_MAX_MOUNTS];
};

static void join(char *buf, size_t size, const char *prefix, const char *what)
{
    if (prefix == NULL || prefix[0] == '\0') {
        snprintf(buf, size, "%s", what);
    } else {
        snprintf(buf, size, "%s_%s", prefix, what);
    }
}

static size_t find(const ds_sim *sim, const char *name)
{
    const size_t n = ds_sim_channel_count(sim);
    for (size_t c = 0; c < n; c++) {
        if (strcmp(ds_sim_channel_name(sim, c), name) == 0) {
            return c;
        }
    }
    return (size_t)-1;
}

static ds_status need(const ds_sim *sim, const char *name, size_t *out, ds_error *err)
{
    *out = find(sim, name);
    if (*out == (size_t)-1) {
        return ds_error_set(err, DS_EINVAL, name, NAN, "step metrics: channel '%s' is missing from the run", name);
    }
    return DS_OK;
}

ds_step_live *ds_step_live_alloc(const ds_sim *sim, const ds_model *model, double amplitude, double rate,
                                 ds_error *err)
{
    if (!(isfinite(amplitude) && amplitude != 0.0)) {
        ds_error_set(err, DS_EINVAL, "amplitude", amplitude, "step metrics: amplitude = %g m: must be finite and non-zero",
                     amplitude);
        return NULL;
    }
    ds_step_live *s = calloc(1, sizeof *s);
    if (s == NULL) {
        ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the step accumulators");
        return NULL;
    }
    s->dof = model->dof;
    s->n_mounts = model->n_mounts;
    s->n_wheels = model->n_wheels;
    ds_status st = need(sim, "time", &s->t_ch, err);
    /* The last sample's road heights, from the road itself: the final values are needed from the start. */
    const double t_last = ds_sim_time(sim) + (double)(ds_sim_samples_left(sim) - 1) / rate;
    for (size_t w = 0; st == DS_OK && w < model->n_wheels; w++) {
        char name[64];
        join(name, sizeof name, model->wheel[w], "road");
        s->road_ch[w] = find(sim, name);
        s->y_end[w] = s->road_ch[w] != (size_t)-1 ? ds_sim_road_height(sim, w, t_last) : amplitude;
    }
    double q[DS_MAX_DOF] = {0};
    if (st == DS_OK) {
        st = ds_model_static_equilibrium(model, s->y_end, q, err);
    }
    double q_scale = 0.0;
    for (size_t i = 0; i < model->dof; i++) {
        q_scale = fmax(q_scale, fabs(q[i]));
    }
    for (size_t i = 0; st == DS_OK && i < model->dof; i++) {
        coord_acc *a = &s->c[i];
        const char *stem = model->coord[i];
        s->coord_name[i] = stem;
        char name[64];
        if (model->angular[i]) {
            snprintf(name, sizeof name, "%s", stem);
        } else {
            join(name, sizeof name, stem, "displacement");
        }
        st = need(sim, name, &a->x, err);
        join(name, sizeof name, stem, "acceleration");
        if (st == DS_OK) {
            st = need(sim, name, &a->acc, err);
        }
        join(name, sizeof name, stem, "jerk");
        a->jerk = find(sim, name);
        a->q_final = q[i];
        a->F = fabs(q[i]) > ZERO_FINAL_RTOL * q_scale ? fabs(q[i]) : 0.0;
        a->s = q[i] > 0.0 ? 1.0 : -1.0;
    }
    for (size_t j = 0; st == DS_OK && j < model->n_mounts; j++) {
        mount_acc *m = &s->m[j];
        const char *prefix = model->mount[j] != NULL ? model->mount[j] : "";
        s->mount_name[j] = prefix;
        char name[64];
        join(name, sizeof name, prefix, "travel");
        st = need(sim, name, &m->travel, err);
        join(name, sizeof name, prefix, "damper_velocity");
        if (st == DS_OK) {
            st = need(sim, name, &m->vel, err);
        }
        join(name, sizeof name, prefix, "damper_force");
        if (st == DS_OK) {
            st = need(sim, name, &m->force, err);
        }
    }
    if (st != DS_OK) {
        free(s);
        return NULL;
    }
    return s;
}

void ds_step_live_free(ds_step_live *s)
{
    free(s);
}

/* Time at which the straight line through (t0, y0), (t1, y1) reaches level (stepinfo.c's). */
static double cross(double t0, double y0, double t1, double y1, double level)
{
    if (y1 == y0) {
        return t1;
    }
    return t0 + (level - y0) * (t1 - t0) / (y1 - y0);
}

static void observe_coord(coord_acc *a, size_t i, double t, const double row[])
{
    const double y = row[a->x], acc = row[a->acc];
    if (i == 0 || fabs(y) > fabs(a->y_peak)) {
        a->y_peak = y;
        a->t_peak = t;
    }
    if (i == 0 || fabs(acc) > fabs(a->a_peak)) {
        a->a_peak = acc;
        a->a_peak_t = t;
    }
    a->a_ss += acc * acc;
    if (a->jerk != (size_t)-1 && (i == 0 || fabs(row[a->jerk]) > fabs(a->j_peak))) {
        a->j_peak = row[a->jerk];
    }
    if (a->F == 0.0) {
        return;
    }
    const double z = a->s * y, F = a->F;
    if (i == 0) {
        a->zmax = a->zmin = a->z0 = z;
    }
    a->zmax = fmax(a->zmax, z);
    a->zmin = fmin(a->zmin, z);
    /* rise */
    if (!a->have_hi) {
        if (a->lo_need_next) {
            a->lo_t1 = t;
            a->lo_z1 = z;
            a->lo_need_next = 0;
        }
        if (z >= RISE_HIGH * F) {
            a->have_hi = 1;
            a->t_hi = i == 0 ? t : cross(a->prev_t, a->prev_z, t, z, RISE_HIGH * F);
        } else if (z < RISE_LOW * F) {
            a->lo_seen = 1;
            a->lo_t0 = t;
            a->lo_z0 = z;
            a->lo_need_next = 1;
        }
    }
    /* settling */
    if (a->out_need_next) {
        a->out_t1 = t;
        a->out_z1 = z;
        a->out_need_next = 0;
    }
    if (fabs(z - F) > SETTLING_BAND * F) {
        a->out_seen = 1;
        a->out_t0 = t;
        a->out_z0 = z;
        a->out_need_next = 1;
    }
    a->prev_t = t;
    a->prev_z = z;
}

void ds_step_live_observe(ds_step_live *s, size_t i, const double row[])
{
    const double t = row[s->t_ch];
    if (!isfinite(t) || (s->n > 0 && !(t > s->t_prev))) {
        s->bad = 1;
    }
    if (s->n == 0) {
        s->t_first = t;
    }
    s->t_prev = t;
    for (size_t k = 0; k < s->dof; k++) {
        if (!isfinite(row[s->c[k].x])) {
            s->bad = 1;
        }
        observe_coord(&s->c[k], i, t, row);
    }
    for (size_t j = 0; j < s->n_mounts; j++) {
        mount_acc *m = &s->m[j];
        const size_t ch[3] = {m->travel, m->vel, m->force};
        for (int q = 0; q < 3; q++) {
            const double x = row[ch[q]];
            m->lo[q] = i == 0 ? x : fmin(m->lo[q], x);
            m->hi[q] = i == 0 ? x : fmax(m->hi[q], x);
        }
    }
    for (size_t w = 0; w < s->n_wheels; w++) {
        if (s->road_ch[w] != (size_t)-1) {
            s->last_road[w] = row[s->road_ch[w]];
        }
    }
    s->n++;
}

static void finish_coord(const coord_acc *a, size_t n, double t0, ds_step_body *b)
{
    ds_stepinfo *r = &b->info;
    if (a->F == 0.0) {
        r->final = 0.0;
        r->peak = a->y_peak;
        r->peak_time = a->t_peak;
        r->overshoot_pct = r->undershoot_pct = r->rise_time = r->settling_time = NAN;
        r->settled = 0;
    } else {
        const double F = a->F;
        r->final = a->q_final;
        r->peak = a->y_peak;
        r->peak_time = a->t_peak;
        r->overshoot_pct = 100.0 * fmax(0.0, a->zmax - F) / F;
        r->undershoot_pct = 100.0 * fmax(0.0, a->z0 - a->zmin) / F;
        r->rise_time = NAN;
        if (a->have_hi) {
            const double t_lo = a->lo_seen ? cross(a->lo_t0, a->lo_z0, a->lo_t1, a->lo_z1, RISE_LOW * F) : t0;
            r->rise_time = a->t_hi - t_lo;
        }
        if (!a->out_seen) {
            r->settled = 1;
            r->settling_time = t0;
        } else if (a->out_need_next) {
            r->settled = 0; /* the last sample is outside */
            r->settling_time = NAN;
        } else {
            r->settled = 1;
            const double edge = a->out_z0 > F ? F + SETTLING_BAND * F : F - SETTLING_BAND * F;
            r->settling_time = cross(a->out_t0, a->out_z0, a->out_t1, a->out_z1, edge);
        }
    }
    b->peak_acceleration = a->a_peak;
    b->peak_acceleration_time = a->a_peak_t;
    b->peak_jerk = a->jerk != (size_t)-1 ? a->j_peak : NAN;
    b->rms_acceleration = sqrt(a->a_ss / (double)n);
}

ds_status ds_step_live_finish(const ds_step_live *s, ds_step_metrics *out, ds_error *err)
{
    if (s->n < 2) {
        return ds_error_set(err, DS_EINVAL, "ch", (double)s->n, "step metrics: %zu samples: need at least 2", s->n);
    }
    if (s->bad) {
        return ds_error_set(err, DS_EINVAL, "y", NAN, "step metrics: a sample is not finite or not later than the last");
    }
    for (size_t w = 0; w < s->n_wheels; w++) {
        if (s->road_ch[w] != (size_t)-1 && s->last_road[w] != s->y_end[w]) {
            return ds_error_set(err, DS_ENUMERIC, "road", s->last_road[w],
                                "step metrics: the last road sample %.17g differs from the road's final height %.17g "
                                "known before the run",
                                s->last_road[w], s->y_end[w]);
        }
    }
    ds_step_metrics m;
    memset(&m, 0, sizeof m);
    m.n_bodies = s->dof;
    for (size_t i = 0; i < s->dof; i++) {
        m.body[i].name = s->coord_name[i];
        finish_coord(&s->c[i], s->n, s->t_first, &m.body[i]);
    }
    m.n_mounts = s->n_mounts;
    for (size_t j = 0; j < s->n_mounts; j++) {
        ds_step_mount *mt = &m.mount[j];
        const mount_acc *a = &s->m[j];
        mt->name = s->mount_name[j];
        mt->travel_min = a->lo[0];
        mt->travel_max = a->hi[0];
        mt->velocity_min = a->lo[1];
        mt->velocity_max = a->hi[1];
        mt->force_min = a->lo[2];
        mt->force_max = a->hi[2];
    }
    *out = m;
    return DS_OK;
}
