/* stepinfo.c: step-response metrics with MATLAB stepinfo definitions (docs/metrics.md, thesis 2.5): rise time
 * 10 % -> 90 % of the final value, settling time = last instant outside +-2 %, overshoot, undershoot, peak;
 * and the run-level metrics of a step simulation, per coordinate and per damper mount, read from the
 * recorded channels by name. The final values come from the static equilibrium K q = Kt y_end.
 * SPDX-License-Identifier: MIT */
#include <dampspec/stepinfo.h>

#include <dampspec/equilibrium.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>

#define RISE_LOW 0.1       /* rise time starts at 10 % of the final value */
#define RISE_HIGH 0.9      /* and ends at 90 % */
#define SETTLING_BAND 0.02 /* settling band +-2 % of |final| */
/* A coordinate whose static value is below this fraction of the largest one is taken as settling at 0
 * (e.g. roll on an in-phase step): its overshoot, rise and settling are undefined and reported NaN. */
#define ZERO_FINAL_RTOL 1e-9

/* Time at which the straight line through (t0, y0), (t1, y1) reaches level. */
static double cross(double t0, double y0, double t1, double y1, double level)
{
    if (y1 == y0) {
        return t1;
    }
    return t0 + (level - y0) * (t1 - t0) / (y1 - y0);
}

ds_status ds_stepinfo_compute(const double t[], const double y[], size_t n, double y_final, ds_stepinfo *out,
                              ds_error *err)
{
    if (t == NULL || y == NULL || out == NULL) {
        return ds_error_set(err, DS_EINVAL, t == NULL ? "t" : (y == NULL ? "y" : "out"), NAN,
                            "stepinfo: %s is NULL: must point to storage", t == NULL ? "t" : (y == NULL ? "y" : "out"));
    }
    if (n < 2) {
        return ds_error_set(err, DS_EINVAL, "n", (double)n, "stepinfo: %zu samples: need at least 2", n);
    }
    if (!(isfinite(y_final) && y_final != 0.0)) {
        return ds_error_set(err, DS_EINVAL, "y_final", y_final, "stepinfo: final value %g: must be finite and non-zero",
                            y_final);
    }
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1]))) {
            return ds_error_set(err, DS_EINVAL, "t", t[i],
                                "stepinfo: t[%zu] = %g s: must be finite and above the previous sample", i, t[i]);
        }
        if (!isfinite(y[i])) {
            return ds_error_set(err, DS_EINVAL, "y", y[i], "stepinfo: y[%zu] = %g: must be finite", i, y[i]);
        }
    }

    /* Work on z = s y with s = sign(final), so the response rises towards F = |final| > 0; a negative step
     * is the mirror image (overshoot below the final value, and so on). */
    const double s = y_final > 0.0 ? 1.0 : -1.0;
    const double F = fabs(y_final);
    ds_stepinfo r;
    r.final = y_final;

    size_t i_peak = 0;
    double zmax = s * y[0], zmin = s * y[0];
    for (size_t i = 0; i < n; i++) {
        const double z = s * y[i];
        if (fabs(y[i]) > fabs(y[i_peak])) {
            i_peak = i; /* first sample of largest |y| */
        }
        zmax = fmax(zmax, z);
        zmin = fmin(zmin, z);
    }
    r.peak = y[i_peak];
    r.peak_time = t[i_peak];
    r.overshoot_pct = 100.0 * fmax(0.0, zmax - F) / F;
    r.undershoot_pct = 100.0 * fmax(0.0, s * y[0] - zmin) / F;

    /* Rise time as MATLAB computes it: the first sample at or above 90 %, and the last sample below 10 %
     * before it, each crossing interpolated linearly. A response that starts above 10 % rises from t[0]. */
    const double lo = RISE_LOW * F, hi = RISE_HIGH * F;
    r.rise_time = NAN;
    size_t i_hi = n;
    for (size_t i = 0; i < n; i++) {
        if (s * y[i] >= hi) {
            i_hi = i;
            break;
        }
    }
    if (i_hi < n) {
        const double t_hi = i_hi == 0 ? t[0] : cross(t[i_hi - 1], s * y[i_hi - 1], t[i_hi], s * y[i_hi], hi);
        double t_lo = t[0];
        for (size_t i = i_hi; i-- > 0;) {
            if (s * y[i] < lo) {
                t_lo = cross(t[i], s * y[i], t[i + 1], s * y[i + 1], lo);
                break;
            }
        }
        r.rise_time = t_hi - t_lo;
    }

    /* Settling: the last sample outside the band; the exit is interpolated on the edge it crosses.
     * A record that ends outside the band has not settled (NaN); one that never leaves it settles at t[0]. */
    const double band = SETTLING_BAND * F;
    size_t i_out = n;
    for (size_t i = n; i-- > 0;) {
        if (fabs(s * y[i] - F) > band) {
            i_out = i;
            break;
        }
    }
    if (i_out == n) {
        r.settled = 1;
        r.settling_time = t[0];
    } else if (i_out == n - 1) {
        r.settled = 0;
        r.settling_time = NAN;
    } else {
        r.settled = 1;
        const double z0 = s * y[i_out];
        const double edge = z0 > F ? F + band : F - band;
        r.settling_time = cross(t[i_out], z0, t[i_out + 1], s * y[i_out + 1], edge);
    }
    *out = r;
    return DS_OK;
}

/* ---- run-level metrics --------------------------------------------------------------------------- */

static const double *find_channel(const ds_channels *ch, const char *name)
{
    return ds_channels_get(ch, name);
}

static ds_status need_channel(const ds_channels *ch, const char *name, const double **out, ds_error *err)
{
    *out = find_channel(ch, name);
    if (*out == NULL) {
        return ds_error_set(err, DS_EINVAL, name, NAN,
                            "step metrics: channel '%s' is missing: the channels must come from a run of this model",
                            name);
    }
    return DS_OK;
}

/* The coordinates' static values once the road stands still at y_end (equilibrium.h). */
static ds_status static_final(const ds_model *model, const double y_end[], double q[], ds_error *err)
{
    ds_status st = ds_model_static_equilibrium(model, y_end, q, err);
    if (st != DS_OK) {
        ds_error_prefix(err, "step metrics");
    }
    return st;
}

static void signed_peak(const double x[], const double t[], size_t n, double *peak, double *when)
{
    size_t k = 0;
    for (size_t i = 1; i < n; i++) {
        if (fabs(x[i]) > fabs(x[k])) {
            k = i;
        }
    }
    *peak = x[k];
    *when = t[k];
}

static void min_max(const double x[], size_t n, double *lo, double *hi)
{
    *lo = x[0];
    *hi = x[0];
    for (size_t i = 1; i < n; i++) {
        *lo = fmin(*lo, x[i]);
        *hi = fmax(*hi, x[i]);
    }
}

/* Channel name "<prefix>_<what>", or "<what>" when prefix is empty. */
static void join(char *buf, size_t size, const char *prefix, const char *what)
{
    if (prefix == NULL || prefix[0] == '\0') {
        snprintf(buf, size, "%s", what);
    } else {
        snprintf(buf, size, "%s_%s", prefix, what);
    }
}

ds_status ds_step_metrics_compute(const ds_model *model, const ds_channels *ch, double amplitude, ds_step_metrics *out,
                                  ds_error *err)
{
    if (model == NULL || ch == NULL || out == NULL) {
        const char *which = model == NULL ? "model" : (ch == NULL ? "ch" : "out");
        return ds_error_set(err, DS_EINVAL, which, NAN, "step metrics: %s is NULL: must point to storage", which);
    }
    if (!(isfinite(amplitude) && amplitude != 0.0)) {
        return ds_error_set(err, DS_EINVAL, "amplitude", amplitude,
                            "step metrics: amplitude = %g m: must be finite and non-zero", amplitude);
    }
    if (model->dof < 1 || model->dof > DS_MAX_DOF || model->n_mounts > DS_MAX_MOUNTS ||
        model->n_wheels > DS_MAX_WHEELS) {
        return ds_error_set(err, DS_EINVAL, "model", (double)model->dof,
                            "step metrics: model has %zu coordinates, %zu wheels, %zu mounts: not a built model",
                            model->dof, model->n_wheels, model->n_mounts);
    }
    if (ch->n < 2 || ch->data == NULL) {
        return ds_error_set(err, DS_EINVAL, "ch", (double)ch->n, "step metrics: %zu samples: need at least 2", ch->n);
    }
    const size_t n = ch->n;
    ds_status st;
    const double *t;
    if ((st = need_channel(ch, "time", &t, err)) != DS_OK) {
        return st;
    }

    /* The road's final height per wheel (the "road" / "<w>_road" channels, which carry the anti-phase sign
     * and the wheelbase delay); the step amplitude where a run records no road channel. */
    double y_end[DS_MAX_WHEELS] = {0};
    for (size_t w = 0; w < model->n_wheels; w++) {
        char name[64];
        join(name, sizeof name, model->wheel[w], "road");
        const double *road = find_channel(ch, name);
        y_end[w] = road != NULL ? road[n - 1] : amplitude;
    }
    double q_final[DS_MAX_DOF];
    if ((st = static_final(model, y_end, q_final, err)) != DS_OK) {
        return st;
    }
    double q_scale = 0.0;
    for (size_t i = 0; i < model->dof; i++) {
        q_scale = fmax(q_scale, fabs(q_final[i]));
    }

    ds_step_metrics m;
    memset(&m, 0, sizeof m);
    m.n_bodies = model->dof;
    for (size_t i = 0; i < model->dof; i++) {
        const char *stem = model->coord[i];
        if (stem == NULL) {
            return ds_error_set(err, DS_EINVAL, "model", (double)i,
                                "step metrics: coordinate %zu has no channel stem: not a built model", i);
        }
        ds_step_body *b = &m.body[i];
        b->name = stem;
        char name[64];
        const double *x, *acc;
        /* Angles are recorded under the bare stem ("roll", "pitch"), translations as <stem>_displacement. */
        if (model->angular[i]) {
            snprintf(name, sizeof name, "%s", stem);
        } else {
            join(name, sizeof name, stem, "displacement");
        }
        if ((st = need_channel(ch, name, &x, err)) != DS_OK) {
            return st;
        }
        join(name, sizeof name, stem, "acceleration");
        if ((st = need_channel(ch, name, &acc, err)) != DS_OK) {
            return st;
        }
        join(name, sizeof name, stem, "jerk");
        const double *jerk = find_channel(ch, name);

        if (fabs(q_final[i]) > ZERO_FINAL_RTOL * q_scale) {
            if ((st = ds_stepinfo_compute(t, x, n, q_final[i], &b->info, err)) != DS_OK) {
                ds_error_prefix(err, stem);
                return st;
            }
        } else {
            /* Settles at 0: only the peak is meaningful. */
            b->info.final = 0.0;
            signed_peak(x, t, n, &b->info.peak, &b->info.peak_time);
            b->info.overshoot_pct = NAN;
            b->info.undershoot_pct = NAN;
            b->info.rise_time = NAN;
            b->info.settling_time = NAN;
            b->info.settled = 0;
        }
        signed_peak(acc, t, n, &b->peak_acceleration, &b->peak_acceleration_time);
        double sum = 0.0;
        for (size_t k = 0; k < n; k++) {
            sum += acc[k] * acc[k];
        }
        b->rms_acceleration = sqrt(sum / (double)n);
        if (jerk != NULL) {
            double when;
            signed_peak(jerk, t, n, &b->peak_jerk, &when);
        } else {
            b->peak_jerk = NAN;
        }
    }

    m.n_mounts = model->n_mounts;
    for (size_t j = 0; j < model->n_mounts; j++) {
        ds_step_mount *mt = &m.mount[j];
        const char *prefix = model->mount[j] != NULL ? model->mount[j] : "";
        mt->name = prefix;
        char name[64];
        const double *travel, *vel, *force;
        join(name, sizeof name, prefix, "travel");
        if ((st = need_channel(ch, name, &travel, err)) != DS_OK) {
            return st;
        }
        join(name, sizeof name, prefix, "damper_velocity");
        if ((st = need_channel(ch, name, &vel, err)) != DS_OK) {
            return st;
        }
        join(name, sizeof name, prefix, "damper_force");
        if ((st = need_channel(ch, name, &force, err)) != DS_OK) {
            return st;
        }
        min_max(travel, n, &mt->travel_min, &mt->travel_max);
        min_max(vel, n, &mt->velocity_min, &mt->velocity_max);
        min_max(force, n, &mt->force_min, &mt->force_max);
    }
    *out = m;
    return DS_OK;
}
