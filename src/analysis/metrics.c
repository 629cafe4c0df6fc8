/* metrics.c: the response catalogue: names like "body.overshoot_pct" or "wheel_displacement.time_rms@8:15"
 * parsed against a model and load case, and evaluated on a run through the step metrics (stepinfo.h),
 * the band RMS and the swept-sine estimate (bandrms.h, spectral.h) or whole-record statistics.
 * SPDX-License-Identifier: MIT */
#include <dampspec/metrics.h>

#include <dampspec/limits.h>
#include <dampspec/ride.h>

#include <dampspec/bandrms.h>
#include <dampspec/freq.h>
#include <dampspec/modes.h>
#include <dampspec/spectral.h>
#include <dampspec/equilibrium.h>
#include <dampspec/stepinfo.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- keys */

typedef struct key_def {
    const char *key;
    ds_metric_source source;
    int mount;          /* step: 1 for a mount key, 0 for a coordinate key */
    int band;           /* 1 if the key needs a band */
    ds_metric_best best;
    const char *words;  /* for ds_metric_describe */
} key_def;

static const key_def key_defs[] = {
    {"final", DS_METRIC_STEP, 0, 0, DS_BEST_NONE, "final value"},
    {"peak", DS_METRIC_STEP, 0, 0, DS_BEST_LOWER, "peak"},
    {"peak_time", DS_METRIC_STEP, 0, 0, DS_BEST_NONE, "peak time"},
    {"overshoot_pct", DS_METRIC_STEP, 0, 0, DS_BEST_LOWER, "overshoot"},
    {"undershoot_pct", DS_METRIC_STEP, 0, 0, DS_BEST_LOWER, "undershoot"},
    {"rise_time", DS_METRIC_STEP, 0, 0, DS_BEST_NONE, "rise time"},
    {"settling_time", DS_METRIC_STEP, 0, 0, DS_BEST_LOWER, "settling time"},
    {"peak_acceleration", DS_METRIC_STEP, 0, 0, DS_BEST_LOWER, "peak acceleration"},
    {"peak_acceleration_time", DS_METRIC_STEP, 0, 0, DS_BEST_NONE, "peak acceleration time"},
    {"peak_jerk", DS_METRIC_STEP, 0, 0, DS_BEST_LOWER, "peak jerk"},
    {"rms_acceleration", DS_METRIC_STEP, 0, 0, DS_BEST_LOWER, "RMS acceleration"},
    {"travel_min", DS_METRIC_STEP, 1, 0, DS_BEST_LOWER, "travel minimum (compression)"},
    {"travel_max", DS_METRIC_STEP, 1, 0, DS_BEST_LOWER, "travel maximum (rebound)"},
    {"velocity_min", DS_METRIC_STEP, 1, 0, DS_BEST_LOWER, "velocity minimum"},
    {"velocity_max", DS_METRIC_STEP, 1, 0, DS_BEST_LOWER, "velocity maximum"},
    {"force_min", DS_METRIC_STEP, 1, 0, DS_BEST_LOWER, "force minimum"},
    {"force_max", DS_METRIC_STEP, 1, 0, DS_BEST_LOWER, "force maximum"},
    {"time_rms", DS_METRIC_SWEEP, 0, 1, DS_BEST_LOWER, "time RMS"},
    {"spectral_rms", DS_METRIC_SWEEP, 0, 1, DS_BEST_LOWER, "spectral RMS |H|"},
    {"peak", DS_METRIC_SWEEP, 0, 1, DS_BEST_LOWER, "peak |H|"},
    {"peak_hz", DS_METRIC_SWEEP, 0, 1, DS_BEST_NONE, "peak frequency"},
    {"rms", DS_METRIC_RECORD, 0, 0, DS_BEST_LOWER, "RMS"},
    {"max_abs", DS_METRIC_RECORD, 0, 0, DS_BEST_LOWER, "largest |value|"},
};
#define N_KEYS (sizeof key_defs / sizeof key_defs[0])

static const char *const body_keys = "final, peak, peak_time, overshoot_pct, undershoot_pct, rise_time, "
                                     "settling_time, peak_acceleration[_time], peak_jerk, rms_acceleration";
static const char *const mount_keys = "travel_min/max, velocity_min/max, force_min/max";

/* "peak" is both a step key (a coordinate) and a band key (a channel); the band decides. */
static const key_def *find_key(const char *key, int has_band)
{
    const key_def *any = NULL;
    for (size_t i = 0; i < N_KEYS; i++) {
        if (strcmp(key_defs[i].key, key) == 0) {
            if (key_defs[i].band == has_band) {
                return &key_defs[i];
            }
            any = &key_defs[i];
        }
    }
    return any;
}

/* ---------------------------------------------------------------- names of a model */

#define MAX_NAMES 64
typedef struct name_list {
    size_t n;
    char name[MAX_NAMES][48];
    char unit[MAX_NAMES][16];
} name_list;

static void add_name(name_list *l, const char *prefix, const char *stem, const char *unit)
{
    if (l->n < MAX_NAMES) {
        snprintf(l->name[l->n], sizeof l->name[0], "%s%s%s", prefix, *prefix ? "_" : "", stem);
        snprintf(l->unit[l->n], sizeof l->unit[0], "%s", unit);
        l->n++;
    }
}

/* The recorded channels of a model (the list in sim.h), "time" excluded. */
static void channel_names(const ds_model *model, name_list *l)
{
    l->n = 0;
    for (size_t i = 0; i < model->dof; i++) {
        const char *c = model->coord[i];
        if (model->angular[i]) {
            add_name(l, "", c, "rad");
            add_name(l, c, "rate", "rad/s");
            add_name(l, c, "acceleration", "rad/s^2");
        } else {
            add_name(l, c, "displacement", "m");
            add_name(l, c, "velocity", "m/s");
            add_name(l, c, "acceleration", "m/s^2");
            if (i == 0) {
                add_name(l, c, "jerk", "m/s^3");
            }
        }
    }
    for (size_t w = 0; w < model->n_wheels; w++) {
        const char *p = model->wheel[w] ? model->wheel[w] : "";
        add_name(l, p, "road", "m");
        add_name(l, p, "road_velocity", "m/s");
        if (model->has_tyre) {
            add_name(l, p, "tyre_force", "N");
        }
    }
    for (size_t j = 0; j < model->n_mounts; j++) {
        const char *p = model->mount[j] ? model->mount[j] : "";
        add_name(l, p, "travel", "m");
        add_name(l, p, "damper_velocity", "m/s");
        add_name(l, p, "damper_force", "N");
        add_name(l, p, "damper_region", "");
    }
}

/* The step-metric subjects: coordinates, then mounts ("damper" or "<mount>_damper"). */
static void step_names(const ds_model *model, name_list *coords, name_list *mounts)
{
    coords->n = 0;
    mounts->n = 0;
    for (size_t i = 0; i < model->dof; i++) {
        add_name(coords, "", model->coord[i], model->angular[i] ? "rad" : "m");
    }
    for (size_t j = 0; j < model->n_mounts; j++) {
        add_name(mounts, model->mount[j] ? model->mount[j] : "", "damper", "");
    }
}

static long find_name(const name_list *l, const char *name)
{
    for (size_t i = 0; i < l->n; i++) {
        if (strcmp(l->name[i], name) == 0) {
            return (long)i;
        }
    }
    return -1;
}

static void join_names(const name_list *l, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < l->n && used < len; i++) {
        used += (size_t)snprintf(buf + used, len - used, "%s%s", i ? ", " : "", l->name[i]);
    }
}

/* ---------------------------------------------------------------- parse */

static int parse_hz(const char *s, size_t len, double *out)
{
    char tmp[48];
    if (len == 0 || len >= sizeof tmp) {
        return -1;
    }
    memcpy(tmp, s, len);
    tmp[len] = '\0';
    char *end = NULL;
    errno = 0;
    double x = strtod(tmp, &end);
    if (end == tmp || *end != '\0' || errno == ERANGE || !isfinite(x)) {
        return -1;
    }
    *out = x;
    return 0;
}

/* Unit of a step key for a subject of unit u ("m" or "rad", "" for mounts). */
static void step_unit(const char *key, const char *u, char *out, size_t len)
{
    if (strstr(key, "_time")) {
        snprintf(out, len, "s");
    } else if (strstr(key, "_pct")) {
        snprintf(out, len, "%%");
    } else if (strcmp(key, "peak_acceleration") == 0 || strcmp(key, "rms_acceleration") == 0) {
        snprintf(out, len, "%s/s^2", u);
    } else if (strcmp(key, "peak_jerk") == 0) {
        snprintf(out, len, "%s/s^3", u);
    } else if (strncmp(key, "travel", 6) == 0) {
        snprintf(out, len, "m");
    } else if (strncmp(key, "velocity", 8) == 0) {
        snprintf(out, len, "m/s");
    } else if (strncmp(key, "force", 5) == 0) {
        snprintf(out, len, "N");
    } else {
        snprintf(out, len, "%s", u);
    }
}

/* The ride family (ride.h): -1 when out's channel is not ride/tyre/travel, 0 parsed (out filled), 1 bad
 * (err filled). */
static int ride_parse(const char *text, const ds_model *model, const ds_road *road, ds_metric *out, ds_error *err)
{
    static const struct {
        const char *channel, *key, *unit;
    } defs[] = {
        {"ride", "aw", "m/s^2"}, {"ride", "vdv", "m/s^1.75"}, {"ride", "mtvv", "m/s^2"}, {"ride", "crest", ""},
        {"tyre", "dlc", ""},     {"tyre", "min_load", "N"},   {"travel", "rms", "m"},
        {"tyre", "lift_offs", ""}, {"tyre", "lift_off_share", ""}, {"travel", "min", "m"}, {"travel", "max", "m"},
        {"stops", "contacts", ""}, {"stops", "time", "s"},
    };
    const char *fam = out->channel;
    if (strcmp(fam, "ride") != 0 && strcmp(fam, "tyre") != 0 && strcmp(fam, "travel") != 0 &&
        strcmp(fam, "stops") != 0) {
        return -1;
    }
    for (size_t k = 0; k < sizeof defs / sizeof defs[0]; k++) {
        if (strcmp(fam, defs[k].channel) == 0 && strcmp(out->key, defs[k].key) == 0) {
            if (out->has_band) {
                ds_error_set(err, DS_EINVAL, "response", NAN, "response '%s': ride metrics take no band", text);
                return 1;
            }
            if (road->kind == DS_ROAD_STEP && strcmp(fam, "ride") == 0) {
                ds_error_set(err, DS_EINVAL, "response", NAN,
                             "response '%s': comfort metrics need a road, a sweep or a profile, not a step", text);
                return 1;
            }
            if (strcmp(fam, "tyre") == 0 && !model->has_tyre) {
                ds_error_set(err, DS_EINVAL, "response", NAN, "response '%s': %s has no tyre", text,
                             ds_model_kind_name(model->kind));
                return 1;
            }
            snprintf(out->name, sizeof out->name, "%s", text);
            out->source = DS_METRIC_RIDE;
            out->best = strcmp(out->key, "min_load") == 0 || strcmp(out->key, "crest") == 0 ? DS_BEST_NONE
                                                                                             : DS_BEST_LOWER;
            snprintf(out->unit, sizeof out->unit, "%s", defs[k].unit);
            return 0;
        }
    }
    if (strcmp(fam, "travel") == 0) {
        return -1; /* "travel" is also a recorded channel (travel.rms is handled above) */
    }
    ds_error_set(err, DS_EINVAL, "response", NAN,
                 "unknown ride metric '%s'; accepted: ride.aw, ride.vdv, ride.mtvv, ride.crest, tyre.dlc, "
                 "tyre.min_load, tyre.lift_offs, tyre.lift_off_share, travel.rms, travel.min, travel.max, "
                 "stops.contacts, stops.time",
                 text);
    return 1;
}

/* Value of a ride metric on a run (the window starts after a random road's fade-in). */
static ds_status ride_value(const ds_model *model, const ds_road *road, const ds_channels *ch, const ds_metric *m,
                            double *value, ds_error *err)
{
    size_t i0 = 0;
    if (road->kind == DS_ROAD_RANDOM && road->lines != NULL) {
        i0 = (size_t)llround(road->lines->fade * ch->rate);
    }
    if (i0 + 2 > ch->n) {
        i0 = 0;
    }
    const int quarter = model->kind == DS_MODEL_QUARTER1 || model->kind == DS_MODEL_QUARTER2;
    const int counted = strcmp(m->key, "lift_offs") == 0 || strcmp(m->key, "lift_off_share") == 0 ||
                        strcmp(m->channel, "stops") == 0;
    if (counted) {
        /* From the exactly located events (no limits: none, so 0). */
        ds_limit_summary ls;
        ds_ride_limit_summary(ch->events, ch->n_events, (double)i0 / ch->rate, (double)(ch->n - 1) / ch->rate, &ls);
        *value = strcmp(m->key, "lift_offs") == 0        ? (double)ls.total_lift_offs
                 : strcmp(m->key, "lift_off_share") == 0 ? ls.max_flight_share
                 : strcmp(m->key, "contacts") == 0       ? (double)ls.total_contacts
                                                         : ls.total_stop_time;
        return DS_OK;
    }
    if (strcmp(m->channel, "ride") == 0) {
        const double *a = ds_channels_get(ch, quarter ? "body_acceleration" : "bounce_acceleration");
        if (a == NULL) {
            return ds_error_set(err, DS_EINVAL, "response", NAN, "response '%s': no body acceleration", m->name);
        }
        ds_comfort cf;
        ds_status st = ds_ride_comfort(DS_WEIGHTING_WK, a, ch->n, ch->rate, i0, &cf, NULL, err);
        if (st != DS_OK) {
            return st;
        }
        *value = strcmp(m->key, "aw") == 0    ? cf.aw
                 : strcmp(m->key, "vdv") == 0 ? cf.vdv
                 : strcmp(m->key, "mtvv") == 0 ? cf.mtvv
                                               : cf.crest;
        return DS_OK;
    }
    if (strcmp(m->channel, "tyre") == 0) {
        ds_static_state ss;
        ds_model_static_state(model, &ss);
        double worst = strcmp(m->key, "dlc") == 0 ? -INFINITY : INFINITY;
        for (size_t w = 0; w < model->n_wheels; w++) {
            char name[64];
            if (model->wheel[w][0]) {
                snprintf(name, sizeof name, "%s_tyre_force", model->wheel[w]);
            } else {
                snprintf(name, sizeof name, "tyre_force");
            }
            const double *f = ds_channels_get(ch, name);
            ds_road_holding rh;
            if (f == NULL) {
                continue;
            }
            ds_status st = ds_ride_road_holding(f, ch->n, ch->rate, i0, ss.tyre_load[w], &rh, err);
            if (st != DS_OK) {
                return st;
            }
            worst = strcmp(m->key, "dlc") == 0 ? fmax(worst, rh.dlc) : fmin(worst, rh.min_load);
        }
        *value = worst;
        return DS_OK;
    }
    /* travel.rms: the largest RMS over the mounts; travel.min / max: the extremes over all mounts. */
    double worst = strcmp(m->key, "min") == 0 ? INFINITY : (strcmp(m->key, "max") == 0 ? -INFINITY : 0.0);
    for (size_t j = 0; j < model->n_mounts; j++) {
        char name[64];
        if (model->mount[j][0]) {
            snprintf(name, sizeof name, "%s_travel", model->mount[j]);
        } else {
            snprintf(name, sizeof name, "travel");
        }
        const double *x = ds_channels_get(ch, name);
        if (x != NULL) {
            double rms, lo, hi;
            ds_ride_rms_range(x, ch->n, i0, &rms, &lo, &hi);
            worst = strcmp(m->key, "min") == 0 ? fmin(worst, lo) : (strcmp(m->key, "max") == 0 ? fmax(worst, hi)
                                                                                                  : fmax(worst, rms));
        }
    }
    *value = worst;
    return DS_OK;
}

ds_status ds_metric_parse(const char *text, const ds_model *model, const ds_road *road, ds_metric *m,
                          ds_error *err)
{
    if (text == NULL || model == NULL || road == NULL || m == NULL) {
        return ds_error_set(err, DS_EINVAL, "response", NAN, "ds_metric_parse: NULL argument");
    }
    const char *dot = strchr(text, '.');
    const char *at = strchr(text, '@');
    if (dot == NULL || dot == text || (at && at < dot) || dot[1] == '\0' || dot + 1 == at) {
        return ds_error_set(err, DS_EPARSE, "response", NAN,
                            "response '%s': expected CHANNEL.KEY[@LO:HI], e.g. body.overshoot_pct or "
                            "wheel_displacement.time_rms@8:15",
                            text);
    }
    ds_metric out;
    memset(&out, 0, sizeof out);
    size_t clen = (size_t)(dot - text);
    size_t klen = at ? (size_t)(at - dot - 1) : strlen(dot + 1);
    if (clen >= sizeof out.channel || klen >= sizeof out.key) {
        return ds_error_set(err, DS_EPARSE, "response", NAN, "response '%s': channel or key too long", text);
    }
    memcpy(out.channel, text, clen);
    memcpy(out.key, dot + 1, klen);
    out.has_band = at != NULL;
    out.lo_hz = NAN;
    out.hi_hz = NAN;
    if (at) {
        const char *colon = strchr(at + 1, ':');
        if (colon == NULL || parse_hz(at + 1, (size_t)(colon - at - 1), &out.lo_hz) != 0 ||
            parse_hz(colon + 1, strlen(colon + 1), &out.hi_hz) != 0) {
            return ds_error_set(err, DS_EPARSE, "response", NAN,
                                "response '%s': band must be @LO:HI in Hz, e.g. @8:15", text);
        }
        if (!(out.lo_hz >= 0.0) || !(out.hi_hz > out.lo_hz)) {
            return ds_error_set(err, DS_EINVAL, "response", out.lo_hz,
                                "response '%s': band %g:%g Hz must have 0 <= LO < HI", text, out.lo_hz, out.hi_hz);
        }
    }
    int ride_status = ride_parse(text, model, road, &out, err);
    if (ride_status >= 0) {
        if (ride_status == 0) {
            *m = out;
            return DS_OK;
        }
        return err ? err->code : DS_EINVAL;
    }
    const key_def *kd = find_key(out.key, out.has_band);
    if (kd == NULL) {
        const char *accepted = out.has_band ? "time_rms, spectral_rms, peak, peak_hz (band metrics of a sweep)"
                               : road->kind == DS_ROAD_STEP ? body_keys
                                                            : "rms, max_abs (or a band metric with @LO:HI)";
        return ds_error_set(err, DS_EINVAL, "response", NAN, "unknown metric '%s' in '%s'; accepted: %s%s%s",
                            out.key, text, accepted, road->kind == DS_ROAD_STEP && !out.has_band ? "; mounts: " : "",
                            road->kind == DS_ROAD_STEP && !out.has_band ? mount_keys : "");
    }
    if (kd->band != out.has_band) {
        return ds_error_set(err, DS_EINVAL, "response", NAN, "response '%s': metric %s %s", text, out.key,
                            kd->band ? "needs a band @LO:HI (Hz)" : "takes no band");
    }
    out.source = kd->source;
    out.best = kd->best;
    char list[1024];
    if (kd->source == DS_METRIC_STEP) {
        if (road->kind != DS_ROAD_STEP) {
            return ds_error_set(err, DS_EINVAL, "response", NAN,
                                "response '%s': step metric needs a step input (--step), not a %s", text,
                                road->kind == DS_ROAD_SWEEP ? "sweep" : "profile");
        }
        name_list coords, mounts;
        step_names(model, &coords, &mounts);
        const name_list *subjects = kd->mount ? &mounts : &coords;
        long idx = find_name(subjects, out.channel);
        if (idx < 0) {
            join_names(subjects, list, sizeof list);
            return ds_error_set(err, DS_EINVAL, "response", NAN, "response '%s': unknown %s '%s' for %s; accepted: %s",
                                text, kd->mount ? "mount" : "coordinate", out.channel,
                                ds_model_kind_name(model->kind), list);
        }
        step_unit(out.key, subjects->unit[idx], out.unit, sizeof out.unit);
    } else {
        if (kd->source == DS_METRIC_SWEEP && road->kind != DS_ROAD_SWEEP) {
            return ds_error_set(err, DS_EINVAL, "response", NAN,
                                "response '%s': band metric needs a sweep input (--sweep)", text);
        }
        name_list ch;
        channel_names(model, &ch);
        long idx = find_name(&ch, out.channel);
        if (idx < 0) {
            join_names(&ch, list, sizeof list);
            return ds_error_set(err, DS_EINVAL, "response", NAN, "response '%s': unknown channel '%s' for %s; accepted: %s",
                                text, out.channel, ds_model_kind_name(model->kind), list);
        }
        if (kd->source == DS_METRIC_SWEEP) {
            if (!(out.lo_hz < road->f1_hz && out.hi_hz > road->f0_hz)) {
                return ds_error_set(err, DS_EINVAL, "response", out.lo_hz,
                                    "response '%s': band %g:%g Hz lies outside the sweep %g:%g Hz", text,
                                    out.lo_hz, out.hi_hz, road->f0_hz, road->f1_hz);
            }
            if (strcmp(out.key, "time_rms") == 0) {
                snprintf(out.unit, sizeof out.unit, "%s", ch.unit[idx]);
            } else if (strcmp(out.key, "peak_hz") == 0) {
                snprintf(out.unit, sizeof out.unit, "Hz");
            } else if (snprintf(out.unit, sizeof out.unit, "%s/m", ch.unit[idx][0] ? ch.unit[idx] : "1") >=
                       (int)sizeof out.unit) {
                /* Gains per metre of road: every channel unit of the models is short enough. */
                return ds_error_set(err, DS_EINVAL, "response", NAN, "response '%s': unit '%s/m' is too long", text,
                                    ch.unit[idx]);
            }
        } else {
            snprintf(out.unit, sizeof out.unit, "%s", ch.unit[idx]);
        }
    }
    int w = out.has_band ? snprintf(out.name, sizeof out.name, "%s.%s@%.15g:%.15g", out.channel, out.key,
                                    out.lo_hz, out.hi_hz)
                         : snprintf(out.name, sizeof out.name, "%s.%s", out.channel, out.key);
    if (w < 0 || (size_t)w >= sizeof out.name) {
        /* The canonical name identifies the row (compare, doe, design): never a cut one. */
        return ds_error_set(err, DS_EINVAL, "response", NAN,
                            "response '%s': its canonical name would be longer than %zu characters", text,
                            sizeof out.name - 1);
    }
    *m = out;
    return DS_OK;
}

size_t ds_metric_describe(const ds_metric *m, char *buf, size_t len)
{
    if (m == NULL) {
        return (size_t)snprintf(buf, len, "%s", "");
    }
    char chan[48];
    snprintf(chan, sizeof chan, "%s", m->channel);
    for (char *p = chan; *p; p++) {
        if (*p == '_') {
            *p = ' ';
        }
    }
    const key_def *kd = find_key(m->key, m->has_band);
    const char *words = kd ? kd->words : m->key;
    if (m->has_band) {
        return (size_t)snprintf(buf, len, "%s %s in %.15g-%.15g Hz", chan, words, m->lo_hz, m->hi_hz);
    }
    return (size_t)snprintf(buf, len, "%s %s", chan, words);
}

size_t ds_metrics_default_bands(double lo_hz[], double hi_hz[])
{
    static const double lo[4] = {0.0, 1.0, 3.0, 8.0};
    static const double hi[4] = {1.0, 3.0, 8.0, 15.0};
    for (size_t i = 0; i < 4; i++) {
        lo_hz[i] = lo[i];
        hi_hz[i] = hi[i];
    }
    return 4;
}

/* ---------------------------------------------------------------- step finals */

/* A coordinate whose final value is at most this fraction of the largest one settles at 0 (the rule of
 * ds_step_metrics_compute, stepinfo.h): overshoot, rise and settling are undefined for it. */
#define ZERO_FINAL_RTOL 1e-9

/* The final values of a step's coordinates without running it: the static equilibrium K q = Kt y_end
 * (at rest the dampers carry no force), y_end = the step height on every wheel, with the second wheel's
 * sign flipped for an anti-phase step. Writes zero[i] = 1 for a coordinate that settles at 0. Returns
 * 0, or -1 when K is singular (then nothing is known: every zero[i] = 0). */
static int step_final_zero(const ds_model *model, const ds_road *road, int zero[])
{
    const size_t dof = model->dof;
    double y_end[DS_MAX_WHEELS], q[DS_MAX_DOF];
    for (size_t i = 0; i < DS_MAX_DOF; i++) {
        zero[i] = 0;
    }
    if (dof == 0 || dof > DS_MAX_DOF || road->kind != DS_ROAD_STEP) {
        return -1;
    }
    for (size_t w = 0; w < model->n_wheels && w < DS_MAX_WHEELS; w++) {
        y_end[w] = ds_model_wheel_sign(model, w, road->anti_phase) * road->amplitude;
    }
    if (ds_model_static_equilibrium(model, y_end, q, NULL) != DS_OK) {
        return -1;
    }
    double scale = 0.0;
    for (size_t i = 0; i < dof; i++) {
        scale = fmax(scale, fabs(q[i]));
    }
    for (size_t i = 0; i < dof; i++) {
        zero[i] = !(fabs(q[i]) > ZERO_FINAL_RTOL * scale);
    }
    return 0;
}

/* Coordinates the road input does not move at all, by the car's symmetry (roll under an in-phase input
 * of a symmetric half car, bounce under an anti-phase one): their response to the road is zero at every
 * frequency, so anything a run measures on them is rounding noise (~1e-16 of the moving ones). Found
 * from the linear frequency response at three unrelated frequencies with a nominal damping (symmetry
 * does not depend on it): quiet[i] = 1 where |q_i| <= QUIET_RTOL * the largest |q_j| at all three
 * (angles per m of road and displacements per m compare through lever arms of order 1 m). */
#define QUIET_RTOL 1e-9
#define QUIET_NOMINAL_C 1500.0 /* [N s/m] any positive damping: only which coordinates move matters */
static void quiet_coordinates(const ds_model *model, const ds_road *road, int quiet[])
{
    for (size_t i = 0; i < DS_MAX_DOF; i++) {
        quiet[i] = 0;
    }
    if (model->dof < 2 || model->dof > DS_MAX_DOF) {
        return;
    }
    static const double f_hz[3] = {0.731, 2.93, 9.71};
    double c_mount[DS_MAX_MOUNTS];
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        c_mount[j] = QUIET_NOMINAL_C;
    }
    ds_frf_point pt[3];
    if (ds_frf_compute_linear(model, c_mount, road->anti_phase, f_hz, 3, pt, NULL) != DS_OK) {
        return;
    }
    double big = 0.0, mag[DS_MAX_DOF] = {0};
    for (size_t f = 0; f < 3; f++) {
        for (size_t i = 0; i < model->dof; i++) {
            double m = ds_frf_mag(pt[f].q_re[i], pt[f].q_im[i]);
            mag[i] = fmax(mag[i], m);
            big = fmax(big, m);
        }
    }
    for (size_t i = 0; i < model->dof; i++) {
        quiet[i] = big > 0.0 && mag[i] <= QUIET_RTOL * big;
    }
}

/* Index of coordinate name in model, or -1. */
static long coord_index(const ds_model *model, const char *name)
{
    for (size_t i = 0; i < model->dof; i++) {
        if (model->coord[i] != NULL && strcmp(model->coord[i], name) == 0) {
            return (long)i;
        }
    }
    return -1;
}

/* The step keys measured against the final value: undefined for a coordinate that settles at 0. */
static int needs_final(const char *key)
{
    return strcmp(key, "overshoot_pct") == 0 || strcmp(key, "undershoot_pct") == 0 ||
           strcmp(key, "rise_time") == 0 || strcmp(key, "settling_time") == 0;
}

size_t ds_metric_undefined_reason(const ds_metric *m, const ds_model *model, const ds_road *road, char *buf,
                                  size_t len)
{
    if (m == NULL) {
        return (size_t)snprintf(buf, len, "%s", "");
    }
    if (m->source == DS_METRIC_STEP && needs_final(m->key) && model != NULL && road != NULL) {
        int zero[DS_MAX_DOF];
        long i = coord_index(model, m->channel);
        if (i >= 0 && step_final_zero(model, road, zero) == 0 && zero[i]) {
            return (size_t)snprintf(buf, len, "its final value is 0 for this load case");
        }
    }
    const char *why = "not a finite number";
    if (strcmp(m->key, "settling_time") == 0) {
        why = "did not settle";
    } else if (strcmp(m->key, "rise_time") == 0) {
        why = "did not rise to 90 % of its final value";
    } else if (strcmp(m->key, "peak_jerk") == 0) {
        why = "no jerk channel";
    } else if (m->source == DS_METRIC_SWEEP) {
        why = "no samples or bins in the band";
    }
    return (size_t)snprintf(buf, len, "%s", why);
}

/* ---------------------------------------------------------------- sweep duration */

ds_status ds_metrics_sweep_record(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                  const ds_road *road, double *duration, ds_error *err)
{
    if (model == NULL || dampers == NULL || road == NULL || duration == NULL) {
        return ds_error_set(err, DS_EINVAL, NULL, NAN, "sweep record: model, dampers, road and duration are required");
    }
    if (road->kind != DS_ROAD_SWEEP) {
        return ds_error_set(err, DS_EINVAL, "road", NAN, "sweep record: the road is not a sweep");
    }
    /* The slowest decay rate sigma = |Re p| of the linearised car: its free response after the sweep's
     * end falls as exp(-sigma t), so 30 / sigma seconds take it to e^-30 (1e-13) of where it was. A
     * failure of the modes (out of memory, a numerical failure) is the caller's to report: a default
     * length would silently change the record and every number read from it. */
    ds_modes modes;
    ds_status st = ds_modes_compute(model, dampers, n_dampers, &modes, err);
    if (st != DS_OK) {
        return st;
    }
    double sigma = INFINITY;
    for (size_t k = 0; k < modes.n; k++) {
        double s = fabs(modes.mode[k].re);
        if (s > 0.0 && s < sigma) {
            sigma = s;
        }
    }
    /* No decaying mode at all (an undamped car) is an outcome, not a failure: the documented fallback. */
    double tail = isfinite(sigma) ? ceil(DS_METRICS_RING_OUT_TIME_CONSTANTS / sigma) : DS_METRICS_RING_OUT_FALLBACK_S;
    if (tail < DS_METRICS_RING_OUT_MIN_S) {
        tail = DS_METRICS_RING_OUT_MIN_S;
    }
    *duration = road->sweep_time + tail;
    return DS_OK;
}

double ds_metrics_sweep_duration(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                 const ds_road *road)
{
    double d = NAN;
    return ds_metrics_sweep_record(model, dampers, n_dampers, road, &d, NULL) == DS_OK ? d : NAN;
}

/* ---------------------------------------------------------------- default and full sets */

typedef struct set_builder {
    const ds_model *model;
    const ds_road *road;
    ds_metric *out;
    size_t cap;
    size_t n;
} set_builder;

static void add_metric(set_builder *b, const char *text)
{
    ds_metric m;
    if (ds_metric_parse(text, b->model, b->road, &m, NULL) == DS_OK) {
        if (b->n < b->cap) {
            b->out[b->n] = m;
        }
        b->n++;
    }
}

/* The displacement and acceleration channel of each coordinate (skip[i] = 1: leave coordinate i out;
 * skip may be NULL). */
static size_t default_channels(const ds_model *model, const int skip[], char names[][48], size_t cap)
{
    size_t n = 0;
    for (size_t i = 0; i < model->dof && n + 2 <= cap; i++) {
        if (skip != NULL && skip[i]) {
            continue;
        }
        if (model->angular[i]) {
            snprintf(names[n++], 48, "%s", model->coord[i]);
        } else {
            snprintf(names[n++], 48, "%s_displacement", model->coord[i]);
        }
        snprintf(names[n++], 48, "%s_acceleration", model->coord[i]);
    }
    return n;
}

/* Default channels plus every mount's travel and every wheel's tyre force. */
static size_t all_channels(const ds_model *model, char names[][48], size_t cap)
{
    size_t n = default_channels(model, NULL, names, cap);
    for (size_t j = 0; j < model->n_mounts && n < cap; j++) {
        const char *p = model->mount[j] ? model->mount[j] : "";
        snprintf(names[n++], 48, "%s%stravel", p, *p ? "_" : "");
    }
    for (size_t w = 0; model->has_tyre && w < model->n_wheels && n < cap; w++) {
        const char *p = model->wheel[w] ? model->wheel[w] : "";
        snprintf(names[n++], 48, "%s%styre_force", p, *p ? "_" : "");
    }
    return n;
}

static void add_band_metrics(set_builder *b, char names[][48], size_t n_names, const char *const keys[],
                             size_t n_keys)
{
    double lo[4], hi[4];
    size_t nb = ds_metrics_default_bands(lo, hi);
    char text[DS_METRIC_NAME_MAX + 32];
    for (size_t c = 0; c < n_names; c++) {
        for (size_t k = 0; k < n_keys; k++) {
            for (size_t i = 0; i < nb; i++) {
                if (lo[i] < b->road->f1_hz && hi[i] > b->road->f0_hz) {
                    snprintf(text, sizeof text, "%s.%s@%g:%g", names[c], keys[k], lo[i], hi[i]);
                    add_metric(b, text);
                }
            }
        }
    }
}

size_t ds_metrics_default(const ds_model *model, const ds_road *road, ds_metric out[], size_t cap)
{
    if (model == NULL || road == NULL) {
        return 0;
    }
    set_builder b = {model, road, out, out ? cap : 0, 0};
    /* Only what the load case can define: no coordinate the input cannot move (its numbers would be
     * rounding noise, and a DoE would read their "effects" as physics). */
    int quiet[DS_MAX_DOF];
    quiet_coordinates(model, road, quiet);
    char names[2 * DS_MAX_DOF][48];
    size_t n = default_channels(model, quiet, names, 2 * DS_MAX_DOF);
    char text[DS_METRIC_NAME_MAX + 32];
    if (road->kind == DS_ROAD_SWEEP) {
        static const char *const keys[] = {"time_rms"};
        add_band_metrics(&b, names, n, keys, 1);
    } else if (road->kind == DS_ROAD_STEP) {
        static const char *const keys[] = {"peak", "overshoot_pct", "settling_time", "peak_acceleration"};
        /* A coordinate the load case leaves at 0 at rest (roll under an in-phase step) has no overshoot
         * or settling time: the set holds only what the load case defines. */
        int zero[DS_MAX_DOF];
        step_final_zero(model, road, zero);
        for (size_t i = 0; i < model->dof; i++) {
            for (size_t k = 0; k < 4 && !quiet[i]; k++) {
                if (zero[i] && needs_final(keys[k])) {
                    continue;
                }
                snprintf(text, sizeof text, "%s.%s", model->coord[i], keys[k]);
                add_metric(&b, text);
            }
        }
    } else {
        for (size_t c = 0; c < n; c++) {
            snprintf(text, sizeof text, "%s.rms", names[c]);
            add_metric(&b, text);
            snprintf(text, sizeof text, "%s.max_abs", names[c]);
            add_metric(&b, text);
        }
    }
    return b.n;
}

size_t ds_metrics_all(const ds_model *model, const ds_road *road, ds_metric out[], size_t cap)
{
    if (model == NULL || road == NULL) {
        return 0;
    }
    set_builder b = {model, road, out, out ? cap : 0, 0};
    char names[2 * DS_MAX_DOF + DS_MAX_MOUNTS + DS_MAX_WHEELS][48];
    size_t n = all_channels(model, names, sizeof names / sizeof names[0]);
    char text[DS_METRIC_NAME_MAX + 32];
    if (road->kind == DS_ROAD_SWEEP) {
        static const char *const keys[] = {"time_rms", "spectral_rms", "peak", "peak_hz"};
        add_band_metrics(&b, names, n, keys, 4);
    } else if (road->kind == DS_ROAD_STEP) {
        name_list coords, mounts;
        step_names(model, &coords, &mounts);
        for (size_t i = 0; i < coords.n; i++) {
            for (size_t k = 0; k < N_KEYS; k++) {
                if (key_defs[k].source == DS_METRIC_STEP && !key_defs[k].mount) {
                    snprintf(text, sizeof text, "%s.%s", coords.name[i], key_defs[k].key);
                    add_metric(&b, text);
                }
            }
        }
        for (size_t j = 0; j < mounts.n; j++) {
            for (size_t k = 0; k < N_KEYS; k++) {
                if (key_defs[k].source == DS_METRIC_STEP && key_defs[k].mount) {
                    snprintf(text, sizeof text, "%s.%s", mounts.name[j], key_defs[k].key);
                    add_metric(&b, text);
                }
            }
        }
    } else {
        for (size_t c = 0; c < n; c++) {
            snprintf(text, sizeof text, "%s.rms", names[c]);
            add_metric(&b, text);
            snprintf(text, sizeof text, "%s.max_abs", names[c]);
            add_metric(&b, text);
        }
    }
    return b.n;
}

/* ---------------------------------------------------------------- evaluation */

double ds_metric_step_value(const ds_step_metrics *sm, const ds_model *model, const ds_metric *m, int *found)
{
    *found = 1;
    for (size_t i = 0; i < sm->n_bodies; i++) {
        const ds_step_body *b = &sm->body[i];
        if (b->name == NULL || strcmp(b->name, m->channel) != 0) {
            continue;
        }
        const char *k = m->key;
        if (strcmp(k, "final") == 0) return b->info.final;
        if (strcmp(k, "peak") == 0) return b->info.peak;
        if (strcmp(k, "peak_time") == 0) return b->info.peak_time;
        if (strcmp(k, "overshoot_pct") == 0) return b->info.overshoot_pct;
        if (strcmp(k, "undershoot_pct") == 0) return b->info.undershoot_pct;
        if (strcmp(k, "rise_time") == 0) return b->info.rise_time;
        if (strcmp(k, "settling_time") == 0) return b->info.settling_time;
        if (strcmp(k, "peak_acceleration") == 0) return b->peak_acceleration;
        if (strcmp(k, "peak_acceleration_time") == 0) return b->peak_acceleration_time;
        if (strcmp(k, "peak_jerk") == 0) return b->peak_jerk;
        if (strcmp(k, "rms_acceleration") == 0) return b->rms_acceleration;
    }
    for (size_t j = 0; j < sm->n_mounts && j < model->n_mounts; j++) {
        const ds_step_mount *mt = &sm->mount[j];
        char name[48];
        const char *p = mt->name ? mt->name : "";
        snprintf(name, sizeof name, "%s%sdamper", p, *p ? "_" : "");
        if (strcmp(name, m->channel) != 0) {
            continue;
        }
        const char *k = m->key;
        if (strcmp(k, "travel_min") == 0) return mt->travel_min;
        if (strcmp(k, "travel_max") == 0) return mt->travel_max;
        if (strcmp(k, "velocity_min") == 0) return mt->velocity_min;
        if (strcmp(k, "velocity_max") == 0) return mt->velocity_max;
        if (strcmp(k, "force_min") == 0) return mt->force_min;
        if (strcmp(k, "force_max") == 0) return mt->force_max;
    }
    *found = 0;
    return NAN;
}

static int bands_overlap(double lo1, double hi1, double lo2, double hi2)
{
    return lo1 < hi2 && lo2 < hi1;
}

/* time_rms of every metric of one channel, with as few calls to ds_bandrms_time as the non-overlap rule
 * of a ds_bands allows (each call evaluates the sweep frequency of every sample once). */
static ds_status time_rms_channel(const ds_road *road, const ds_channels *ch, const double *x, const ds_metric m[],
                                  size_t n, const char *channel, double values[], char *done, ds_error *err)
{
    for (;;) {
        ds_bands bands;
        bands.n = 0;
        size_t which[DS_METRICS_MAX];
        size_t band_of[DS_METRICS_MAX];
        size_t n_which = 0;
        for (size_t i = 0; i < n; i++) {
            if (done[i] || m[i].source != DS_METRIC_SWEEP || strcmp(m[i].key, "time_rms") != 0 ||
                strcmp(m[i].channel, channel) != 0) {
                continue;
            }
            size_t b;
            int clash = 0;
            for (b = 0; b < bands.n; b++) {
                if (bands.band[b].lo_hz == m[i].lo_hz && bands.band[b].hi_hz == m[i].hi_hz) {
                    break;
                }
                clash |= bands_overlap(bands.band[b].lo_hz, bands.band[b].hi_hz, m[i].lo_hz, m[i].hi_hz);
            }
            if (b == bands.n) {
                if (clash || bands.n == DS_BANDS_MAX) {
                    continue; /* next call */
                }
                bands.band[bands.n].lo_hz = m[i].lo_hz;
                bands.band[bands.n].hi_hz = m[i].hi_hz;
                bands.n++;
            }
            which[n_which] = i;
            band_of[n_which] = b;
            n_which++;
        }
        if (n_which == 0) {
            return DS_OK;
        }
        double rms[DS_BANDS_MAX];
        ds_status st = ds_bandrms_time(road, ch->rate, x, ch->n, &bands, rms, bands.n, err);
        if (st != DS_OK) {
            return st;
        }
        for (size_t w = 0; w < n_which; w++) {
            values[which[w]] = rms[band_of[w]];
            done[which[w]] = 1;
        }
    }
}

static const double *get_channel(const ds_channels *ch, const char *name, ds_error *err, ds_status *st)
{
    const double *x = ds_channels_get(ch, name);
    if (x == NULL) {
        *st = ds_error_set(err, DS_EINVAL, "response", NAN, "the run has no channel '%s'", name);
    }
    return x;
}

/* The swept-sine estimate of every channel the spectral metrics need, and their band values. */
static ds_status spectral_metrics(const ds_model *model, const ds_damper dampers[], const ds_road *road,
                                  const ds_channels *ch, const ds_metric m[], size_t n, double values[], char *done,
                                  ds_error *err)
{
    ds_spectral_options so;
    ds_spectral_options_default(&so);
    so.method = DS_SPECTRAL_SWEEP;
    so.rate = ch->rate;
    /* Only the swept range carries input energy: outside it the ratio of spectra is noise. */
    so.fmin_hz = road->f0_hz;
    so.fmax_hz = fmin(road->f1_hz, 0.5 * ch->rate);
    char road_name[48];
    const char *w = model->wheel[0] ? model->wheel[0] : "";
    snprintf(road_name, sizeof road_name, "%s%sroad", w, *w ? "_" : "");
    ds_status st = DS_OK;
    const double *u = get_channel(ch, road_name, err, &st);
    if (u == NULL) {
        return st;
    }
    ds_error local; /* says why when the caller passes no record (DS_ENOMEM, not a guess) */
    ds_error_clear(&local);
    ds_spectral *sp = ds_spectral_alloc(ch->n, &so, err != NULL ? err : &local);
    if (sp == NULL) {
        return err != NULL ? err->code : local.code;
    }
    size_t nb = ds_spectral_bins(sp);
    double *f_hz = malloc(2 * nb * sizeof *f_hz);
    if (f_hz == NULL) {
        ds_spectral_free(sp);
        return ds_error_set(err, DS_ENOMEM, "bins", (double)nb, "out of memory for %zu bins", nb);
    }
    double *mag = f_hz + nb;
    st = ds_spectral_frequencies(sp, f_hz, nb, err);
    if (st == DS_OK) {
        st = ds_spectral_set_run_input(sp, model, road, ch, road_name, err); /* jumps declared */
    }
    for (size_t i = 0; st == DS_OK && i < n; i++) {
        if (done[i] || m[i].source != DS_METRIC_SWEEP || strcmp(m[i].key, "time_rms") == 0) {
            continue;
        }
        const double *y = get_channel(ch, m[i].channel, err, &st);
        if (y == NULL) {
            break;
        }
        st = ds_spectral_estimate_run(sp, model, dampers, road, ch, m[i].channel, mag, NULL, NULL, nb, err);
        /* Every metric on this channel shares the estimate. */
        for (size_t j = i; st == DS_OK && j < n; j++) {
            if (done[j] || m[j].source != DS_METRIC_SWEEP || strcmp(m[j].key, "time_rms") == 0 ||
                strcmp(m[j].channel, m[i].channel) != 0) {
                continue;
            }
            ds_bands one = {1, {{m[j].lo_hz, m[j].hi_hz}}};
            if (strcmp(m[j].key, "spectral_rms") == 0) {
                st = ds_bandrms_spectral(f_hz, mag, nb, &one, &values[j], 1, err);
            } else {
                ds_band_peak pk;
                st = ds_bandrms_peaks(f_hz, mag, nb, &one, &pk, 1, err);
                values[j] = strcmp(m[j].key, "peak") == 0 ? pk.mag : pk.f_hz;
            }
            done[j] = 1;
        }
    }
    free(f_hz);
    ds_spectral_free(sp);
    return st;
}

ds_status ds_metrics_from_channels(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                   const ds_road *road, const ds_channels *ch, const ds_metric m[], size_t n,
                                   double values[], ds_error *err)
{
    (void)dampers;
    (void)n_dampers;
    if (model == NULL || road == NULL || ch == NULL || (n > 0 && (m == NULL || values == NULL))) {
        return ds_error_set(err, DS_EINVAL, "metrics", NAN, "ds_metrics_from_channels: NULL argument");
    }
    ds_model excited; /* the road's wheel pattern, as the run had it (ds_sim_alloc applies it too) */
    if (road->excitation != 0) {
        excited = *model;
        ds_status st = ds_model_excite_road(&excited, road, err);
        if (st != DS_OK) {
            return st;
        }
        model = &excited;
    }
    if (n > DS_METRICS_MAX) {
        return ds_error_set(err, DS_EINVAL, "metrics", (double)n, "%zu metrics: at most %d per evaluation", n,
                            DS_METRICS_MAX);
    }
    double tmp[DS_METRICS_MAX];
    char done[DS_METRICS_MAX];
    memset(done, 0, sizeof done);
    int need_step = 0, need_spectral = 0;
    for (size_t i = 0; i < n; i++) {
        tmp[i] = NAN;
        if (m[i].source == DS_METRIC_STEP) {
            need_step = 1;
            if (road->kind != DS_ROAD_STEP) {
                return ds_error_set(err, DS_EINVAL, "response", NAN, "response '%s' needs a step run", m[i].name);
            }
        } else if (m[i].source == DS_METRIC_SWEEP) {
            if (road->kind != DS_ROAD_SWEEP) {
                return ds_error_set(err, DS_EINVAL, "response", NAN, "response '%s' needs a sweep run", m[i].name);
            }
            if (m[i].hi_hz > 0.5 * ch->rate) {
                return ds_error_set(err, DS_EINVAL, "response", m[i].hi_hz,
                                    "response '%s': band edge %g Hz is above the Nyquist frequency %g Hz",
                                    m[i].name, m[i].hi_hz, 0.5 * ch->rate);
            }
            need_spectral |= strcmp(m[i].key, "time_rms") != 0;
        }
    }
    ds_status st = DS_OK;
    if (need_step) {
        ds_step_metrics sm;
        st = ds_step_metrics_compute(model, ch, road->amplitude, &sm, err);
        if (st != DS_OK) {
            return st;
        }
        for (size_t i = 0; i < n; i++) {
            if (m[i].source == DS_METRIC_STEP) {
                int found = 0;
                tmp[i] = ds_metric_step_value(&sm, model, &m[i], &found);
                if (!found) {
                    return ds_error_set(err, DS_EINVAL, "response", NAN, "the step metrics have no '%s'", m[i].name);
                }
                done[i] = 1;
            }
        }
    }
    for (size_t i = 0; i < n; i++) {
        if (!done[i] && m[i].source == DS_METRIC_RIDE) {
            st = ride_value(model, road, ch, &m[i], &tmp[i], err);
            if (st != DS_OK) {
                return st;
            }
            done[i] = 1;
        }
    }
    for (size_t i = 0; i < n; i++) {
        if (done[i]) {
            continue;
        }
        const double *x = get_channel(ch, m[i].channel, err, &st);
        if (x == NULL) {
            return st;
        }
        if (m[i].source == DS_METRIC_RECORD) {
            double acc = 0.0, big = 0.0;
            for (size_t s = 0; s < ch->n; s++) {
                acc += x[s] * x[s];
                big = fmax(big, fabs(x[s]));
            }
            tmp[i] = strcmp(m[i].key, "rms") == 0 ? (ch->n ? sqrt(acc / (double)ch->n) : NAN) : big;
            done[i] = 1;
        } else if (strcmp(m[i].key, "time_rms") == 0) {
            st = time_rms_channel(road, ch, x, m, n, m[i].channel, tmp, done, err);
            if (st != DS_OK) {
                return st;
            }
        }
    }
    if (need_spectral) {
        st = spectral_metrics(model, dampers, road, ch, m, n, tmp, done, err);
        if (st != DS_OK) {
            return st;
        }
    }
    memcpy(values, tmp, n * sizeof *values);
    return DS_OK;
}

ds_status ds_metrics_evaluate(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                              const ds_road *road, const ds_sim_options *opt, const ds_metric m[], size_t n,
                              double values[], ds_error *err)
{
    ds_channels *ch = NULL;
    ds_sim_options o;
    /* The road's wheel pattern (road.h excitation) on a copy of the model, so the run and every figure read
     * from it (a step's final values, the quiet coordinates, the spectral inputs) see the same wheels. */
    ds_model excited;
    if (model != NULL && road != NULL && road->excitation != 0) {
        excited = *model;
        ds_status st = ds_model_excite_road(&excited, road, err);
        if (st != DS_OK) {
            return st;
        }
        model = &excited;
    }
    if (opt != NULL && road != NULL && road->kind == DS_ROAD_SWEEP && opt->duration == DS_METRICS_DURATION_AUTO) {
        /* The sweep plus its ring-out, so the whole-record estimate sees the response die away. */
        o = *opt;
        ds_status st = ds_metrics_sweep_record(model, dampers, n_dampers, road, &o.duration, err);
        if (st != DS_OK) {
            return st;
        }
        opt = &o;
    }
    ds_status st = ds_simulate(model, dampers, n_dampers, road, opt, &ch, err);
    if (st != DS_OK) {
        return st;
    }
    st = ds_metrics_from_channels(model, dampers, n_dampers, road, ch, m, n, values, err);
    ds_channels_free(ch);
    return st;
}
