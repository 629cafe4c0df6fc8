/* doe.c: two-level full factorial Design of Experiments (thesis 3.3.5, 4.3.2; docs/doe-and-matching.md): factors and
 * their application to a vehicle and damper, the Yates-ordered design, effects by Yates' algorithm,
 * Pareto ranks, and the runs executed on the shared batch runner (batch.h) into per-run slots (bit-identical
 * for any thread count).
 * SPDX-License-Identifier: MIT */
#include <dampspec/doe.h>

#include <dampspec/batch.h>
#include <dampspec/budget.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---------------------------------------------------------------- factors */

typedef struct damper_factor_def {
    const char *name;
    ds_doe_target target;
    const char *unit;
    int is_knee; /* level must be > 0 (knees, ratio); slopes only >= 0 */
} damper_factor_def;

static const damper_factor_def damper_defs[] = {
    {"ls", DS_DOE_LS, "N s/m", 0},
    {"hs", DS_DOE_HS, "N s/m", 0},
    {"knee", DS_DOE_KNEE, "m/s", 1},
    {"ls_rebound", DS_DOE_LS_REBOUND, "N s/m", 0},
    {"ls_compression", DS_DOE_LS_COMPRESSION, "N s/m", 0},
    {"hs_rebound", DS_DOE_HS_REBOUND, "N s/m", 0},
    {"hs_compression", DS_DOE_HS_COMPRESSION, "N s/m", 0},
    {"knee_rebound", DS_DOE_KNEE_REBOUND, "m/s", 1},
    {"knee_compression", DS_DOE_KNEE_COMPRESSION, "m/s", 1},
    {"ratio", DS_DOE_RATIO, "", 1},
};
#define N_DAMPER_DEFS (sizeof damper_defs / sizeof damper_defs[0])

static const damper_factor_def *find_damper_def(const char *name)
{
    for (size_t i = 0; i < N_DAMPER_DEFS; i++) {
        if (strcmp(damper_defs[i].name, name) == 0) {
            return &damper_defs[i];
        }
    }
    return NULL;
}

static int is_vehicle_param(ds_model_kind kind, const char *name)
{
    const char *names[32];
    size_t n = ds_vehicle_param_names(kind, names, 32);
    if (n > 32) {
        n = 32;
    }
    for (size_t i = 0; i < n; i++) {
        if (strcmp(names[i], name) == 0) {
            return 1;
        }
    }
    return 0;
}

/* The accepted factor names of a model kind, for messages. */
static void accepted_names(ds_model_kind kind, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < N_DAMPER_DEFS && used < len; i++) {
        used += (size_t)snprintf(buf + used, len - used, "%s%s", i ? ", " : "", damper_defs[i].name);
    }
    const char *names[32];
    size_t n = ds_vehicle_param_names(kind, names, 32);
    if (n > 32) {
        n = 32;
    }
    for (size_t i = 0; i < n && used < len; i++) {
        used += (size_t)snprintf(buf + used, len - used, ", %s", names[i]);
    }
}

static int parse_level(const char *text, size_t len, double *out)
{
    char tmp[64];
    if (len == 0 || len >= sizeof tmp) {
        return -1;
    }
    memcpy(tmp, text, len);
    tmp[len] = '\0';
    char *end = NULL;
    errno = 0;
    double x = strtod(tmp, &end);
    while (end && isspace((unsigned char)*end)) {
        end++;
    }
    if (end == tmp || *end != '\0' || errno == ERANGE || !isfinite(x)) {
        return -1;
    }
    *out = x;
    return 0;
}

/* Check one level of a vehicle parameter by setting it on the kind's reference car. */
static ds_status check_vehicle_level(ds_model_kind kind, const char *name, double x, ds_error *err)
{
    ds_vehicle v;
    ds_vehicle_default(&v, kind);
    ds_status st = ds_vehicle_set(&v, name, x, err);
    if (st != DS_OK) {
        return st;
    }
    ds_error inner;
    ds_error_clear(&inner);
    if (ds_vehicle_check(&v, &inner) != DS_OK) {
        return ds_error_set(err, DS_EINVAL, name, x, "factor %s level %g %s is not accepted: %s", name, x,
                            ds_vehicle_param_unit(name), inner.msg);
    }
    return DS_OK;
}

ds_status ds_doe_factor_parse(const char *text, ds_model_kind kind, ds_doe_factor *f, ds_error *err)
{
    if (text == NULL || f == NULL) {
        return ds_error_set(err, DS_EINVAL, "factor", NAN, "factor text and output must not be NULL");
    }
    const char *eq = strchr(text, '=');
    if (eq == NULL || eq == text) {
        return ds_error_set(err, DS_EPARSE, "factor", NAN,
                            "factor '%s': expected NAME=LOW:HIGH (e.g. hs=500:2000)", text);
    }
    size_t name_len = (size_t)(eq - text);
    ds_doe_factor out;
    memset(&out, 0, sizeof out);
    if (name_len >= sizeof out.name) {
        return ds_error_set(err, DS_EINVAL, "factor", NAN, "factor name in '%s' is too long", text);
    }
    memcpy(out.name, text, name_len);
    out.name[name_len] = '\0';
    const char *colon = strchr(eq + 1, ':');
    if (colon == NULL) {
        return ds_error_set(err, DS_EPARSE, out.name, NAN,
                            "factor '%s': expected NAME=LOW:HIGH with two levels separated by ':'", text);
    }
    double lo = 0.0, hi = 0.0;
    if (parse_level(eq + 1, (size_t)(colon - eq - 1), &lo) != 0 ||
        parse_level(colon + 1, strlen(colon + 1), &hi) != 0) {
        return ds_error_set(err, DS_EPARSE, out.name, NAN,
                            "factor '%s': levels must be finite numbers, as NAME=LOW:HIGH", text);
    }
    /* "MOUNT.NAME": a damper factor on some of the model's mounts. */
    const char *base_name = out.name;
    const char *dot = strchr(out.name, '.');
    if (dot != NULL) {
        size_t mlen = (size_t)(dot - out.name);
        ds_vehicle dv;
        ds_vehicle_default(&dv, kind);
        ds_model dm;
        int sel[DS_MAX_MOUNTS];
        char names[160] = "";
        if (ds_model_build(&dm, &dv, NULL) == DS_OK) {
            ds_model_mount_names(&dm, names, sizeof names);
        }
        if (mlen == 0 || mlen >= sizeof out.mount) {
            return ds_error_set(err, DS_EINVAL, out.name, NAN, "factor '%s': expected MOUNT.NAME (mounts: %s)",
                                out.name, names);
        }
        memcpy(out.mount, out.name, mlen);
        out.mount[mlen] = '\0';
        base_name = dot + 1;
        if (ds_model_mount_select(&dm, out.mount, sel) == 0) {
            return ds_error_set(err, DS_EINVAL, out.name, NAN,
                                "factor '%s': the %s model has no mount '%s' (its mounts: %s)", out.name,
                                ds_model_kind_name(kind), out.mount, names);
        }
        if (find_damper_def(base_name) == NULL) {
            return ds_error_set(err, DS_EINVAL, out.name, NAN,
                                "factor '%s': only damper factors take a mount (ls, hs, knee, ls_rebound, ...)",
                                out.name);
        }
    }
    const damper_factor_def *def = find_damper_def(base_name);
    if (def != NULL) {
        out.target = def->target;
        snprintf(out.unit, sizeof out.unit, "%s", def->unit);
        double bad = def->is_knee ? (lo <= 0.0 ? lo : (hi <= 0.0 ? hi : NAN)) : (lo < 0.0 ? lo : NAN);
        if (!isnan(bad)) {
            return ds_error_set(err, DS_EINVAL, out.name, bad, "factor %s = %g %s: must be %s", out.name, bad,
                                def->unit, def->is_knee ? "> 0" : ">= 0");
        }
    } else if (is_vehicle_param(kind, out.name)) {
        out.target = DS_DOE_VEHICLE;
        snprintf(out.unit, sizeof out.unit, "%s", ds_vehicle_param_unit(out.name));
        ds_status st = check_vehicle_level(kind, out.name, lo, err);
        if (st == DS_OK) {
            st = check_vehicle_level(kind, out.name, hi, err);
        }
        if (st != DS_OK) {
            return st;
        }
    } else {
        char names[512];
        accepted_names(kind, names, sizeof names);
        return ds_error_set(err, DS_EINVAL, out.name, NAN, "unknown factor '%s' for %s; accepted: %s", out.name,
                            ds_model_kind_name(kind), names);
    }
    if (!(lo < hi)) {
        return ds_error_set(err, DS_EINVAL, out.name, lo, "factor %s: low level %g must be below high level %g",
                            out.name, lo, hi);
    }
    out.low = lo;
    out.high = hi;
    /* Column label: the name in upper case, with the thesis's "KP" for the knee point ("FRONT.KP"). */
    if (strncmp(base_name, "knee", 4) == 0) {
        snprintf(out.label, sizeof out.label, "%s%sKP%s", out.mount, out.mount[0] ? "." : "", base_name + 4);
    } else {
        snprintf(out.label, sizeof out.label, "%s", out.name);
    }
    for (char *p = out.label; *p; p++) {
        *p = (char)toupper((unsigned char)*p);
    }
    *f = out;
    return DS_OK;
}

/* Which damper quantities a factor sets, as bits, so two factors setting one quantity are caught. */
enum { Q_LS_R = 1, Q_LS_C = 2, Q_HS_R = 4, Q_HS_C = 8, Q_KN_R = 16, Q_KN_C = 32 };

static unsigned quantities(ds_doe_target t)
{
    switch (t) {
    case DS_DOE_LS: return Q_LS_R | Q_LS_C;
    case DS_DOE_HS: return Q_HS_R | Q_HS_C;
    case DS_DOE_KNEE: return Q_KN_R | Q_KN_C;
    case DS_DOE_LS_REBOUND: return Q_LS_R;
    case DS_DOE_LS_COMPRESSION: return Q_LS_C;
    case DS_DOE_HS_REBOUND: return Q_HS_R;
    case DS_DOE_HS_COMPRESSION: return Q_HS_C;
    case DS_DOE_KNEE_REBOUND: return Q_KN_R;
    case DS_DOE_KNEE_COMPRESSION: return Q_KN_C;
    case DS_DOE_RATIO: return Q_LS_C | Q_HS_C;
    case DS_DOE_VEHICLE: return 0;
    }
    return 0;
}

ds_status ds_doe_factors_check(const ds_doe_factor f[], size_t k, ds_error *err)
{
    if (k < 1 || k > DS_DOE_MAX_FACTORS) {
        return ds_error_set(err, DS_EINVAL, "factors", (double)k, "%zu factors: a design takes 1 to %d", k,
                            DS_DOE_MAX_FACTORS);
    }
    if (f == NULL) {
        return ds_error_set(err, DS_EINVAL, "factors", NAN, "factor array must not be NULL");
    }
    for (size_t i = 0; i < k; i++) {
        if (!(f[i].low < f[i].high) || !isfinite(f[i].low) || !isfinite(f[i].high)) {
            return ds_error_set(err, DS_EINVAL, f[i].name, f[i].low,
                                "factor %s: levels %g:%g must be finite with low < high", f[i].name, f[i].low,
                                f[i].high);
        }
        for (size_t j = 0; j < i; j++) {
            if (strcmp(f[i].name, f[j].name) == 0) {
                return ds_error_set(err, DS_EINVAL, f[i].name, NAN, "factor %s is given twice", f[i].name);
            }
            if ((quantities(f[i].target) & quantities(f[j].target)) &&
                (f[i].mount[0] == '\0' || f[j].mount[0] == '\0' || strcmp(f[i].mount, f[j].mount) == 0)) {
                return ds_error_set(err, DS_EINVAL, f[i].name, NAN,
                                    "factors %s and %s set the same damper quantity; keep one", f[j].name,
                                    f[i].name);
            }
        }
    }
    return DS_OK;
}

/* ---------------------------------------------------------------- applying settings */

/* A base damper as two knee sides; knee = +inf on a side that is one straight line. */
static ds_status base_sides(const ds_damper *d, ds_damper_side *reb, ds_damper_side *comp, ds_error *err)
{
    switch (d->kind) {
    case DS_DAMPER_LINEAR:
    case DS_DAMPER_ASYMMETRIC:
    case DS_DAMPER_KNEE:
        *reb = d->rebound;
        *comp = d->compression;
        if (d->kind != DS_DAMPER_KNEE) {
            reb->hs = reb->ls;
            comp->hs = comp->ls;
            reb->knee = INFINITY;
            comp->knee = INFINITY;
        }
        if (!(reb->knee > 0.0)) {
            reb->knee = INFINITY;
        }
        if (!(comp->knee > 0.0)) {
            comp->knee = INFINITY;
        }
        return DS_OK;
    case DS_DAMPER_TABLE:
        break;
    }
    return ds_error_set(err, DS_EINVAL, "damper", NAN,
                        "damper factors need a linear, asymmetric or knee base damper, not a table");
}

/* compression / rebound of a base quantity; 1 when the rebound value is 0 or either is infinite. */
static double base_ratio(double comp, double reb)
{
    if (reb > 0.0 && isfinite(reb) && isfinite(comp)) {
        return comp / reb;
    }
    return 1.0;
}

ds_status ds_doe_apply(const ds_doe_factor f[], size_t k, const double x[], const ds_vehicle *base_vehicle,
                       const ds_damper *base_damper, ds_vehicle *vehicle, ds_damper *damper, ds_error *err)
{
    if (f == NULL || x == NULL || base_vehicle == NULL || base_damper == NULL || vehicle == NULL ||
        damper == NULL) {
        return ds_error_set(err, DS_EINVAL, "doe", NAN, "ds_doe_apply: NULL argument");
    }
    ds_vehicle v = *base_vehicle;
    int any_damper = 0, knee_set = 0, hs_set = 0;
    for (size_t i = 0; i < k; i++) {
        if (f[i].target == DS_DOE_VEHICLE) {
            ds_status st = ds_vehicle_set(&v, f[i].name, x[i], err);
            if (st != DS_OK) {
                return st;
            }
        } else {
            any_damper = 1;
            unsigned q = quantities(f[i].target);
            knee_set |= (q & (Q_KN_R | Q_KN_C)) != 0;
            hs_set |= (q & (Q_HS_R | Q_HS_C)) != 0 && f[i].target != DS_DOE_RATIO;
        }
    }
    ds_error inner;
    ds_error_clear(&inner);
    if (ds_vehicle_check(&v, &inner) != DS_OK) {
        if (err) {
            *err = inner;
        }
        return inner.code;
    }
    if (!any_damper) {
        *vehicle = v;
        *damper = *base_damper;
        return DS_OK;
    }
    ds_damper_side reb, comp;
    ds_status st = base_sides(base_damper, &reb, &comp, err);
    if (st != DS_OK) {
        return st;
    }
    int base_has_knee = isfinite(reb.knee) || isfinite(comp.knee);
    if (hs_set && !base_has_knee && !knee_set) {
        return ds_error_set(err, DS_EINVAL, "hs", NAN,
                            "a high-speed slope factor needs a knee: the base damper has none; add a knee "
                            "factor or give the base as --rebound LS,HS,KNEE");
    }
    const double r_ls = base_ratio(comp.ls, reb.ls);
    const double r_hs = base_ratio(comp.hs, reb.hs);
    const double r_knee = base_ratio(comp.knee, reb.knee);
    /* Pass 1: both-direction factors keep the base's compression/rebound ratio of their quantity. */
    for (size_t i = 0; i < k; i++) {
        switch (f[i].target) {
        case DS_DOE_LS: reb.ls = x[i]; comp.ls = r_ls * x[i]; break;
        case DS_DOE_HS: reb.hs = x[i]; comp.hs = r_hs * x[i]; break;
        case DS_DOE_KNEE: reb.knee = x[i]; comp.knee = r_knee * x[i]; break;
        default: break;
        }
    }
    /* Pass 2: the ratio sets both compression slopes from the rebound ones. */
    for (size_t i = 0; i < k; i++) {
        if (f[i].target == DS_DOE_RATIO) {
            comp.ls = x[i] * reb.ls;
            comp.hs = x[i] * reb.hs;
        }
    }
    /* Pass 3: per-direction factors. */
    for (size_t i = 0; i < k; i++) {
        switch (f[i].target) {
        case DS_DOE_LS_REBOUND: reb.ls = x[i]; break;
        case DS_DOE_LS_COMPRESSION: comp.ls = x[i]; break;
        case DS_DOE_HS_REBOUND: reb.hs = x[i]; break;
        case DS_DOE_HS_COMPRESSION: comp.hs = x[i]; break;
        case DS_DOE_KNEE_REBOUND: reb.knee = x[i]; break;
        case DS_DOE_KNEE_COMPRESSION: comp.knee = x[i]; break;
        default: break;
        }
    }
    ds_damper d;
    if (!isfinite(reb.knee) && !isfinite(comp.knee)) {
        /* No knee anywhere: each side is one straight line, the high-speed slope follows the low one. */
        if (reb.ls == comp.ls) {
            st = ds_damper_linear(&d, reb.ls, err);
        } else {
            st = ds_damper_asymmetric(&d, reb.ls, comp.ls, err);
        }
    } else {
        /* A side without a knee is a straight line: give it the other side's knee with HS = LS, which
         * is the same force curve (a harmless breakpoint). */
        if (!isfinite(reb.knee)) {
            reb.knee = comp.knee;
            reb.hs = reb.ls;
        }
        if (!isfinite(comp.knee)) {
            comp.knee = reb.knee;
            comp.hs = comp.ls;
        }
        st = ds_damper_knee(&d, &reb, &comp, err);
    }
    if (st != DS_OK) {
        return st;
    }
    *vehicle = v;
    *damper = d;
    return DS_OK;
}

ds_status ds_doe_apply_mounts(const ds_doe_factor f[], size_t k, const double x[], const ds_vehicle *base_vehicle,
                              const ds_damper base_dampers[], size_t n_dampers, ds_vehicle *vehicle,
                              ds_damper dampers[], ds_error *err)
{
    if (f == NULL || x == NULL || base_vehicle == NULL || base_dampers == NULL || vehicle == NULL ||
        dampers == NULL || k > DS_DOE_MAX_FACTORS) {
        return ds_error_set(err, DS_EINVAL, "doe", NAN, "ds_doe_apply_mounts: NULL argument");
    }
    /* The vehicle factors alone give the vehicle (and its model, for the mount names). */
    ds_doe_factor fv[DS_DOE_MAX_FACTORS];
    double xv[DS_DOE_MAX_FACTORS];
    size_t kv = 0;
    for (size_t i = 0; i < k; i++) {
        if (f[i].target == DS_DOE_VEHICLE) {
            fv[kv] = f[i];
            xv[kv++] = x[i];
        }
    }
    ds_vehicle v;
    ds_damper unused;
    ds_status st = ds_doe_apply(fv, kv, xv, base_vehicle, &base_dampers[0], &v, &unused, err);
    if (st != DS_OK) {
        return st;
    }
    ds_model md;
    st = ds_model_build(&md, &v, err);
    if (st != DS_OK) {
        return st;
    }
    if (n_dampers != md.n_mounts) {
        return ds_error_set(err, DS_EBADLEN, "dampers", (double)n_dampers,
                            "%zu base dampers given: the %s model has %zu damper mounts", n_dampers,
                            ds_model_kind_name(md.kind), md.n_mounts);
    }
    ds_damper out[DS_MAX_MOUNTS];
    for (size_t j = 0; j < md.n_mounts; j++) {
        ds_doe_factor fd[DS_DOE_MAX_FACTORS];
        double xd[DS_DOE_MAX_FACTORS];
        size_t kd = 0;
        for (size_t i = 0; i < k; i++) {
            if (f[i].target == DS_DOE_VEHICLE) {
                continue;
            }
            int sel[DS_MAX_MOUNTS] = {0};
            if (f[i].mount[0] != '\0' && ds_model_mount_select(&md, f[i].mount, sel) == 0) {
                return ds_error_set(err, DS_EINVAL, f[i].name, NAN, "factor %s: the %s model has no mount '%s'",
                                    f[i].name, ds_model_kind_name(md.kind), f[i].mount);
            }
            if (f[i].mount[0] == '\0' || sel[j]) {
                fd[kd] = f[i];
                xd[kd++] = x[i];
            }
        }
        ds_vehicle same;
        st = ds_doe_apply(fd, kd, xd, &v, &base_dampers[j], &same, &out[j], err);
        if (st != DS_OK) {
            return st;
        }
    }
    *vehicle = v;
    for (size_t j = 0; j < md.n_mounts; j++) {
        dampers[j] = out[j];
    }
    return DS_OK;
}

/* ---------------------------------------------------------------- design */

size_t ds_doe_n_runs(size_t k)
{
    return k > DS_DOE_MAX_FACTORS ? 0 : ((size_t)1 << k);
}

size_t ds_doe_n_columns(size_t k)
{
    return k > DS_DOE_MAX_FACTORS ? 0 : ((size_t)1 << k) - 1;
}

int ds_doe_coded(size_t run, size_t factor)
{
    return ((run >> factor) & 1u) ? 1 : -1;
}

int ds_doe_sign(size_t run, size_t column)
{
    /* The product of the coded levels of the column's factors is -1 to the number of them at -1. */
    size_t low = (column + 1) & ~run;
    return (__builtin_popcountl((unsigned long)low) & 1) ? -1 : 1;
}

size_t ds_doe_column_name(const ds_doe_factor f[], size_t k, size_t column, char *buf, size_t len)
{
    size_t need = 0;
    size_t mask = column + 1;
    if (buf && len > 0) {
        buf[0] = '\0';
    }
    for (size_t i = 0; i < k; i++) {
        if (!((mask >> i) & 1u)) {
            continue;
        }
        const char *sep = need ? "*" : "";
        size_t room = (buf && need < len) ? len - need : 0;
        int w = snprintf(room ? buf + need : NULL, room, "%s%s", sep, f[i].label);
        need += w > 0 ? (size_t)w : 0;
    }
    return need;
}

typedef struct rank_item {
    int group; /* 0 significant, 1 below rounding, 2 undefined */
    double magnitude;
    size_t column;
} rank_item;

/* Significant columns by decreasing magnitude, then the ones below rounding and the undefined ones, each
 * in column order (their magnitudes are noise or NaN: no order among them means anything). */
static int rank_cmp(const void *a, const void *b)
{
    const rank_item *x = a, *y = b;
    if (x->group != y->group) {
        return x->group - y->group;
    }
    if (x->group == 0 && x->magnitude != y->magnitude) {
        return x->magnitude > y->magnitude ? -1 : 1;
    }
    return x->column < y->column ? -1 : (x->column > y->column ? 1 : 0);
}

/* Pareto ranks and normalised magnitudes for effects already holding effect, magnitude and state. */
static ds_status rank_effects(ds_doe_effect out[], size_t n, ds_error *err)
{
    rank_item *items = malloc(n * sizeof *items);
    if (items == NULL) {
        return ds_error_set(err, DS_ENOMEM, "effects", (double)n, "out of memory ranking %zu effects", n);
    }
    double largest = 0.0;
    for (size_t c = 0; c < n; c++) {
        items[c].group = out[c].state == DS_DOE_EFFECT_SIGNIFICANT ? 0 : (out[c].state == DS_DOE_EFFECT_BELOW_ROUNDING ? 1 : 2);
        items[c].magnitude = out[c].magnitude;
        items[c].column = c;
        if (items[c].group == 0 && out[c].magnitude > largest) {
            largest = out[c].magnitude;
        }
    }
    qsort(items, n, sizeof *items, rank_cmp);
    for (size_t i = 0; i < n; i++) {
        out[items[i].column].rank = i + 1;
    }
    for (size_t c = 0; c < n; c++) {
        switch (out[c].state) {
        case DS_DOE_EFFECT_SIGNIFICANT: out[c].normalised = out[c].magnitude / largest; break;
        case DS_DOE_EFFECT_BELOW_ROUNDING: out[c].normalised = 0.0; break;
        case DS_DOE_EFFECT_UNDEFINED: out[c].normalised = NAN; break;
        }
    }
    free(items);
    return DS_OK;
}

ds_status ds_doe_effects(size_t k, const double y[], size_t n_runs, ds_doe_effect out[], size_t n_columns,
                         ds_error *err)
{
    if (k < 1 || k > DS_DOE_MAX_FACTORS) {
        return ds_error_set(err, DS_EINVAL, "k", (double)k, "k = %zu factors: must be 1 to %d", k,
                            DS_DOE_MAX_FACTORS);
    }
    const size_t n = (size_t)1 << k;
    if (n_runs != n) {
        return ds_error_set(err, DS_EBADLEN, "n_runs", (double)n_runs, "n_runs = %zu: %zu factors need %zu runs",
                            n_runs, k, n);
    }
    if (n_columns != n - 1) {
        return ds_error_set(err, DS_EBADLEN, "n_columns", (double)n_columns,
                            "n_columns = %zu: %zu factors have %zu columns", n_columns, k, n - 1);
    }
    if (y == NULL || out == NULL) {
        return ds_error_set(err, DS_EINVAL, "y", NAN, "responses and output must not be NULL");
    }
    /* Yates' algorithm: k passes of pairwise sums (first half) and differences (second half) over
     * runs in standard order turn y into the contrasts sum_r s_rc y_r, contrast j belonging to the
     * column whose factor set is the bit pattern j (j = 0: the grand total). The effect is the
     * contrast over n/2, the number of runs at each sign. */
    double *work = malloc(2 * n * sizeof *work);
    if (work == NULL) {
        return ds_error_set(err, DS_ENOMEM, "n_runs", (double)n, "out of memory for %zu runs", n);
    }
    double *a = work, *b = work + n;
    memcpy(a, y, n * sizeof *a);
    for (size_t pass = 0; pass < k; pass++) {
        for (size_t i = 0; i < n / 2; i++) {
            b[i] = a[2 * i] + a[2 * i + 1];
            b[n / 2 + i] = a[2 * i + 1] - a[2 * i];
        }
        double *t = a;
        a = b;
        b = t;
    }
    const double half = (double)(n / 2);
    ds_doe_effect *tmp = calloc(n - 1, sizeof *tmp); /* zeroed padding: results compare bytewise */
    if (tmp == NULL) {
        free(work);
        return ds_error_set(err, DS_ENOMEM, "n_runs", (double)n, "out of memory for %zu runs", n);
    }
    /* A response not finite in some run has no effects; an effect within the rounding floor of the
     * response's size is what summing unchanged values leaves, not a physical effect (doe.h). */
    int defined = 1;
    double y_max = 0.0;
    for (size_t r = 0; r < n; r++) {
        if (!isfinite(y[r])) {
            defined = 0;
        } else {
            y_max = fmax(y_max, fabs(y[r]));
        }
    }
    const double floor_abs = DS_DOE_ROUNDING_REL * y_max;
    for (size_t c = 0; c < n - 1; c++) {
        tmp[c].effect = defined ? a[c + 1] / half : NAN;
        tmp[c].magnitude = fabs(tmp[c].effect);
        tmp[c].normalised = 0.0;
        tmp[c].rank = 0;
        tmp[c].state = !defined                        ? DS_DOE_EFFECT_UNDEFINED
                       : tmp[c].magnitude <= floor_abs ? DS_DOE_EFFECT_BELOW_ROUNDING
                                                       : DS_DOE_EFFECT_SIGNIFICANT;
    }
    free(work);
    ds_status st = rank_effects(tmp, n - 1, err);
    if (st == DS_OK) {
        memcpy(out, tmp, (n - 1) * sizeof *tmp);
    }
    free(tmp);
    return st;
}

/* ---------------------------------------------------------------- results */

void ds_doe_result_free(ds_doe_result *r)
{
    if (r == NULL) {
        return;
    }
    free(r->responses);
    free(r->settings);
    free(r->values);
    free(r->effects);
    free(r->center_values);
    free(r->curvature);
    free(r->undefined_run);
    free(r->undefined_reason);
    free(r->durations);
    free(r->ring_out);
    free(r);
}

void ds_doe_options_default(ds_doe_options *opt)
{
    if (opt) {
        opt->center = 0;
        opt->threads = 0;
        opt->progress = NULL;
        opt->progress_user = NULL;
        opt->memory_budget = 0.0;
        opt->cancel = NULL;
        opt->cancel_user = NULL;
    }
}

static ds_doe_result *result_alloc(const ds_doe_factor f[], size_t k, size_t n_responses, int center)
{
    ds_doe_result *r = calloc(1, sizeof *r);
    if (r == NULL) {
        return NULL;
    }
    r->k = k;
    memcpy(r->factors, f, k * sizeof *f);
    r->n_runs = ds_doe_n_runs(k);
    r->n_columns = ds_doe_n_columns(k);
    r->n_responses = n_responses;
    r->has_center = center ? 1 : 0;
    r->settings = malloc(r->n_runs * k * sizeof *r->settings);
    r->values = malloc(r->n_runs * n_responses * sizeof *r->values);
    r->effects = malloc(r->n_columns * n_responses * sizeof *r->effects);
    r->undefined_run = malloc(n_responses * sizeof *r->undefined_run);
    r->undefined_reason = calloc(n_responses, sizeof *r->undefined_reason);
    if (center) {
        r->center_values = malloc(n_responses * sizeof *r->center_values);
        r->curvature = malloc(n_responses * sizeof *r->curvature);
    }
    if (!r->settings || !r->values || !r->effects || !r->undefined_run || !r->undefined_reason ||
        (center && (!r->center_values || !r->curvature))) {
        ds_doe_result_free(r);
        return NULL;
    }
    for (size_t run = 0; run < r->n_runs; run++) {
        for (size_t i = 0; i < k; i++) {
            r->settings[run * k + i] = ds_doe_coded(run, i) > 0 ? f[i].high : f[i].low;
        }
    }
    for (size_t i = 0; i < k; i++) {
        r->center_settings[i] = 0.5 * (f[i].low + f[i].high);
    }
    return r;
}

/* ---------------------------------------------------------------- parallel runs */

typedef struct run_pool {
    ds_doe_result *r;
    ds_doe_response_fn fn;
    void *user;
    size_t total;              /* factorial runs + centre */
} run_pool;

/* One batch job (batch.h): slot n_runs is the centre point. Writes only that slot's outputs. */
static ds_status run_slot(void *user, size_t slot, ds_error *err)
{
    run_pool *p = user;
    ds_doe_result *r = p->r;
    double coded[DS_DOE_MAX_FACTORS];
    const double *x;
    double *y;
    if (slot < r->n_runs) {
        for (size_t i = 0; i < r->k; i++) {
            coded[i] = (double)ds_doe_coded(slot, i);
        }
        x = r->settings + slot * r->k;
        y = r->values + slot * r->n_responses;
    } else {
        for (size_t i = 0; i < r->k; i++) {
            coded[i] = 0.0;
        }
        x = r->center_settings;
        y = r->center_values;
    }
    int rc = p->fn(p->user, slot, x, coded, r->k, y, r->n_responses, err);
    if (rc != 0) {
        if (err->code == DS_OK) {
            return ds_error_set(err, DS_ENUMERIC, "run", (double)slot, "run %zu failed (callback returned %d)", slot,
                                rc);
        }
        return err->code;
    }
    return DS_OK;
}

ds_status ds_doe_run(const ds_doe_factor f[], size_t k, size_t n_responses, ds_doe_response_fn fn, void *user,
                     const ds_doe_options *opt, ds_doe_result **out, ds_error *err)
{
    if (out == NULL) {
        return ds_error_set(err, DS_EINVAL, "out", NAN, "output pointer must not be NULL");
    }
    *out = NULL;
    ds_status st = ds_doe_factors_check(f, k, err);
    if (st != DS_OK) {
        return st;
    }
    if (n_responses == 0 || fn == NULL) {
        return ds_error_set(err, DS_EINVAL, "responses", (double)n_responses,
                            "a design needs at least one response and a response function");
    }
    ds_doe_options o;
    ds_doe_options_default(&o);
    if (opt) {
        o = *opt;
    }
    ds_doe_result *r = result_alloc(f, k, n_responses, o.center);
    if (r == NULL) {
        return ds_error_set(err, DS_ENOMEM, "runs", (double)ds_doe_n_runs(k), "out of memory for %zu runs",
                            ds_doe_n_runs(k));
    }
    run_pool p = {.r = r, .fn = fn, .user = user, .total = r->n_runs + (size_t)r->has_center};
    double *ycol = malloc(r->n_runs * sizeof *ycol);
    if (!ycol) {
        ds_doe_result_free(r);
        return ds_error_set(err, DS_ENOMEM, "runs", (double)p.total, "out of memory for %zu runs", p.total);
    }
    /* The runs on the shared batch runner: handed out in order, each into its own slot, so the result is
     * bit-identical for any thread count and a failure reported is the lowest failing run. */
    ds_batch_options bo;
    ds_batch_options_default(&bo);
    bo.threads = o.threads > DS_BATCH_MAX_THREADS ? DS_BATCH_MAX_THREADS : o.threads;
    bo.progress = o.progress;
    bo.progress_user = o.progress_user;
    bo.cancel = o.cancel;
    bo.cancel_user = o.cancel_user;
    ds_batch_report rep;
    st = ds_batch_run(p.total, run_slot, &p, &bo, &rep, err);
    r->threads_used = rep.threads_used;
    /* Effects of each response, in run order, after every run: independent of scheduling. */
    for (size_t j = 0; st == DS_OK && j < n_responses; j++) {
        double mean = 0.0;
        r->undefined_run[j] = r->n_runs;
        for (size_t run = 0; run < r->n_runs; run++) {
            ycol[run] = r->values[run * n_responses + j];
            mean += ycol[run];
            if (!isfinite(ycol[run]) && r->undefined_run[j] == r->n_runs) {
                r->undefined_run[j] = run;
            }
        }
        mean /= (double)r->n_runs;
        st = ds_doe_effects(k, ycol, r->n_runs, r->effects + j * r->n_columns, r->n_columns, err);
        if (r->has_center) {
            /* Curvature: a response linear in the factors and their products is at the centre exactly
             * the factorial mean; a quadratic term shows up as the difference. */
            r->curvature[j] = r->center_values[j] - mean;
        }
    }
    free(ycol);
    if (st != DS_OK) {
        ds_doe_result_free(r);
        return st;
    }
    *out = r;
    return DS_OK;
}

/* ---------------------------------------------------------------- vehicle DoE */

typedef struct sim_case {
    const ds_doe_factor *f;
    size_t k;
    const ds_vehicle *base_vehicle;
    const ds_damper *base_dampers; /* one per mount */
    size_t n_dampers;
    const ds_road *road;
    const ds_sim_options *sim;
    const ds_metric *responses;
    const double *durations; /* per slot (n_runs + centre) */
} sim_case;

/* The vehicle model and dampers of one run with settings x. */
static ds_status run_car(const sim_case *c, const double x[], ds_model *model, ds_damper dampers[], ds_error *err)
{
    ds_vehicle v;
    ds_status st = ds_doe_apply_mounts(c->f, c->k, x, c->base_vehicle, c->base_dampers, c->n_dampers, &v, dampers,
                                       err);
    if (st != DS_OK) {
        return st;
    }
    return ds_model_build(model, &v, err);
}

static int simulate_run(void *user, size_t run, const double x[], const double coded[], size_t k, double y[],
                        size_t n_responses, ds_error *err)
{
    (void)coded;
    (void)k;
    const sim_case *c = user;
    ds_model model;
    ds_damper dampers[DS_MAX_MOUNTS];
    if (run_car(c, x, &model, dampers, err) != DS_OK) {
        return 1;
    }
    ds_sim_options o = *c->sim;
    o.duration = c->durations[run];
    ds_status st = ds_metrics_evaluate(&model, dampers, model.n_mounts, c->road, &o, c->responses, n_responses, y, err);
    if (st != DS_OK) {
        char prefix[64];
        snprintf(prefix, sizeof prefix, "run %zu", run + 1);
        ds_error_prefix(err, prefix);
        return 1;
    }
    return 0;
}

/* Settings of slot `slot` (n_runs: the centre) into x[]. */
static void slot_settings(const ds_doe_factor f[], size_t k, size_t slot, size_t n_runs, double x[])
{
    for (size_t i = 0; i < k; i++) {
        x[i] = slot < n_runs ? (ds_doe_coded(slot, i) > 0 ? f[i].high : f[i].low) : 0.5 * (f[i].low + f[i].high);
    }
}

/* Recorded channels of a run on this model and road: what one tiny run of the base car records (the list
 * in sim.h), so the count cannot drift from the simulator's. */
static ds_status channel_count(const sim_case *c, size_t *n_ch, ds_error *err)
{
    ds_model model;
    ds_damper dampers[DS_MAX_MOUNTS];
    double x[DS_DOE_MAX_FACTORS];
    slot_settings(c->f, c->k, 0, 1, x);
    ds_status st = run_car(c, x, &model, dampers, err);
    if (st != DS_OK) {
        return st;
    }
    ds_sim_options o = *c->sim;
    o.duration = 1.0 / o.rate; /* two samples */
    ds_channels *ch = NULL;
    st = ds_simulate(&model, dampers, model.n_mounts, c->road, &o, &ch, err);
    if (st != DS_OK) {
        return st;
    }
    *n_ch = ch->n_ch;
    ds_channels_free(ch);
    return DS_OK;
}

ds_status ds_doe_simulate(const ds_doe_factor f[], size_t k, const ds_vehicle *base_vehicle,
                          const ds_damper *base_damper, const ds_road *road, const ds_sim_options *sim,
                          const ds_metric responses[], size_t n_responses, const ds_doe_options *opt,
                          ds_doe_result **out, ds_error *err)
{
    if (out == NULL) {
        return ds_error_set(err, DS_EINVAL, "out", NAN, "output pointer must not be NULL");
    }
    *out = NULL;
    if (base_vehicle == NULL || base_damper == NULL) {
        return ds_error_set(err, DS_EINVAL, "doe", NAN, "ds_doe_simulate: NULL argument");
    }
    ds_model md;
    ds_status st = ds_model_build(&md, base_vehicle, err);
    if (st != DS_OK) {
        return st;
    }
    ds_damper at[DS_MAX_MOUNTS];
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        at[j] = *base_damper;
    }
    return ds_doe_simulate_mounts(f, k, base_vehicle, at, md.n_mounts, road, sim, responses, n_responses, opt, out,
                                  err);
}

ds_status ds_doe_simulate_mounts(const ds_doe_factor f[], size_t k, const ds_vehicle *base_vehicle,
                                 const ds_damper base_dampers[], size_t n_dampers, const ds_road *road,
                                 const ds_sim_options *sim, const ds_metric responses[], size_t n_responses,
                                 const ds_doe_options *opt, ds_doe_result **out, ds_error *err)
{
    if (out == NULL) {
        return ds_error_set(err, DS_EINVAL, "out", NAN, "output pointer must not be NULL");
    }
    *out = NULL;
    if (base_vehicle == NULL || base_dampers == NULL || road == NULL || sim == NULL || responses == NULL ||
        n_dampers > DS_MAX_MOUNTS) {
        return ds_error_set(err, DS_EINVAL, "doe", NAN, "ds_doe_simulate: NULL argument");
    }
    ds_status st = ds_doe_factors_check(f, k, err);
    if (st != DS_OK) {
        return st;
    }
    if (n_responses == 0 || n_responses > DS_METRICS_MAX) {
        return ds_error_set(err, DS_EINVAL, "responses", (double)n_responses, "%zu responses: accepted 1 to %d",
                            n_responses, DS_METRICS_MAX);
    }
    if (!(sim->rate > 0.0) || !isfinite(sim->rate)) {
        return ds_error_set(err, DS_EINVAL, "rate", sim->rate, "rate = %g Hz: must be a finite number > 0",
                            sim->rate);
    }
    /* Validate every level before anything runs: each factor at low and high with the others at low,
     * and the centre. The quantities are independent, so this covers every corner's ranges. */
    double x[DS_DOE_MAX_FACTORS];
    for (size_t i = 0; i <= k; i++) {
        for (size_t j = 0; j < k; j++) {
            x[j] = (i == k) ? 0.5 * (f[j].low + f[j].high) : (j == i ? f[j].high : f[j].low);
        }
        ds_vehicle v;
        ds_damper d[DS_MAX_MOUNTS];
        st = ds_doe_apply_mounts(f, k, x, base_vehicle, base_dampers, n_dampers, &v, d, err);
        if (st != DS_OK) {
            return st;
        }
    }
    ds_doe_options o;
    ds_doe_options_default(&o);
    if (opt) {
        o = *opt;
    }
    const size_t n_runs = ds_doe_n_runs(k);
    const size_t n_slots = n_runs + (o.center ? 1u : 0u);
    double *durations = malloc(2 * n_slots * sizeof *durations);
    if (durations == NULL) {
        return ds_error_set(err, DS_ENOMEM, "runs", (double)n_slots, "out of memory for %zu runs", n_slots);
    }
    double *ring_out = durations + n_slots;
    sim_case c = {f, k, base_vehicle, base_dampers, n_dampers, road, sim, responses, durations};
    /* Each run's duration (a sweep: its own ring-out, DS_METRICS_DURATION_AUTO) and the largest run. */
    const int is_sweep = road->kind == DS_ROAD_SWEEP;
    const int auto_duration = is_sweep && sim->duration == DS_METRICS_DURATION_AUTO;
    size_t largest = 0;
    for (size_t slot = 0; slot < n_slots; slot++) {
        ring_out[slot] = NAN;
        durations[slot] = sim->duration;
        if (is_sweep) {
            ds_model model;
            ds_damper dampers[DS_MAX_MOUNTS];
            slot_settings(f, k, slot, n_runs, x);
            st = run_car(&c, x, &model, dampers, err);
            if (st != DS_OK) {
                free(durations);
                return st;
            }
            st = ds_metrics_sweep_record(&model, dampers, model.n_mounts, road, &ring_out[slot], err);
            if (st != DS_OK) {
                free(durations);
                return st;
            }
            if (auto_duration) {
                durations[slot] = ring_out[slot];
            }
        }
        if (durations[slot] > durations[largest]) {
            largest = slot;
        }
    }
    /* Memory: each run in flight holds its recorded channels, samples x channels doubles (the sample
     * count of sim.c). Fewer threads when they do not all fit the budget; a run that alone does not fit
     * is refused here, before any work, naming its duration. */
    size_t n_ch = 0;
    st = channel_count(&c, &n_ch, err);
    if (st != DS_OK) {
        free(durations);
        return st;
    }
    const double samples = floor(durations[largest] * sim->rate + 1e-9) + 1.0;
    const double run_bytes = samples * (double)n_ch * (double)sizeof(double);
    const double budget = ds_budget_bytes(o.memory_budget > 0.0 ? o.memory_budget : DS_DOE_MEMORY_BUDGET);
    if (!(run_bytes <= budget)) {
        ds_status code = ds_error_set(
            err, DS_ETOOBIG, "duration", durations[largest],
            "run %zu records %g s at %g Hz: %.0f samples of %zu channels = %.3g GB, more than the %.3g GB a DoE may "
            "hold%s; shorten the sweep, lower the rate, give --duration or raise --max-memory",
            largest + 1, durations[largest], sim->rate, samples, n_ch, run_bytes / 1e9, budget / 1e9,
            auto_duration ? " (the sweep plus 30 time constants of that run's slowest mode)" : "");
        free(durations);
        return code;
    }
    unsigned threads = o.threads;
    if (threads == 0) {
        long cores = sysconf(_SC_NPROCESSORS_ONLN);
        threads = cores > 0 ? (unsigned)cores : 1u;
    }
    const double fit = floor(budget / run_bytes);
    if ((double)threads > fit) {
        threads = fit >= 1.0 ? (unsigned)fit : 1u;
    }
    o.threads = threads;
    ds_doe_result *r = NULL;
    st = ds_doe_run(f, k, n_responses, simulate_run, &c, &o, &r, err);
    if (st != DS_OK) {
        free(durations);
        return st;
    }
    r->responses = malloc(n_responses * sizeof *r->responses);
    r->durations = malloc(n_slots * sizeof *r->durations);
    r->ring_out = malloc(n_slots * sizeof *r->ring_out);
    if (r->responses == NULL || r->durations == NULL || r->ring_out == NULL) {
        free(durations);
        ds_doe_result_free(r);
        return ds_error_set(err, DS_ENOMEM, "responses", (double)n_responses, "out of memory");
    }
    memcpy(r->responses, responses, n_responses * sizeof *responses);
    memcpy(r->durations, durations, n_slots * sizeof *durations);
    memcpy(r->ring_out, ring_out, n_slots * sizeof *ring_out);
    r->run_bytes = run_bytes;
    free(durations);
    /* Why a response is undefined, for the readings (the base car decides whether a coordinate settles
     * at 0: the factors change sizes, not which coordinates a load case moves). */
    ds_model base;
    if (ds_model_build_for_road(&base, base_vehicle, road, NULL) == DS_OK) {
        for (size_t j = 0; j < n_responses; j++) {
            if (r->undefined_run[j] < r->n_runs) {
                ds_metric_undefined_reason(&responses[j], &base, road, r->undefined_reason[j],
                                           sizeof r->undefined_reason[j]);
            }
        }
    }
    *out = r;
    return DS_OK;
}

/* ---------------------------------------------------------------- reading out */

size_t ds_doe_sign_text(const ds_doe_result *r, size_t response, size_t column, char *buf, size_t len)
{
    char col[DS_DOE_MAX_FACTORS * 34];
    char what[160];
    if (r == NULL || response >= r->n_responses || column >= r->n_columns) {
        return (size_t)snprintf(buf, len, "%s", "");
    }
    ds_doe_column_name(r->factors, r->k, column, col, sizeof col);
    if (r->responses) {
        ds_metric_describe(&r->responses[response], what, sizeof what);
    } else {
        snprintf(what, sizeof what, "response %zu", response);
    }
    const ds_doe_effect *eff = &r->effects[response * r->n_columns + column];
    double e = eff->effect;
    size_t mask = column + 1;
    int interaction = (mask & (mask - 1)) != 0;
    if (eff->state == DS_DOE_EFFECT_UNDEFINED || isnan(e)) {
        /* NaN stays out of the reading: say where and why the response is missing. */
        size_t run = r->undefined_run ? r->undefined_run[response] : r->n_runs;
        const char *why = (r->undefined_reason && r->undefined_reason[response][0]) ? r->undefined_reason[response]
                                                                                     : "not a finite number";
        if (run < r->n_runs) {
            return (size_t)snprintf(buf, len, "undefined: %s is not defined in run %zu (%s)", what, run + 1, why);
        }
        return (size_t)snprintf(buf, len, "undefined: %s is not defined in every run", what);
    }
    if (eff->state == DS_DOE_EFFECT_BELOW_ROUNDING || !(e != 0.0)) {
        return (size_t)snprintf(buf, len, "%s has no effect on %s%s", col, what, e != 0.0 ? " (below rounding)" : "");
    }
    const char *verb = e > 0 ? "raises" : "lowers";
    if (interaction) {
        return (size_t)snprintf(buf, len, "the %s interaction %s %s", col, verb, what);
    }
    return (size_t)snprintf(buf, len, "raising %s %s %s", col, verb, what);
}

ds_status ds_doe_pareto_order(const ds_doe_result *r, size_t response, size_t order[], size_t n, ds_error *err)
{
    if (r == NULL || order == NULL || response >= r->n_responses) {
        return ds_error_set(err, DS_EINVAL, "response", (double)response, "response %zu: out of range", response);
    }
    if (n != r->n_columns) {
        return ds_error_set(err, DS_EBADLEN, "n", (double)n, "order has %zu entries, the design %zu columns", n,
                            r->n_columns);
    }
    const ds_doe_effect *e = r->effects + response * r->n_columns;
    for (size_t c = 0; c < n; c++) {
        order[e[c].rank - 1] = c;
    }
    return DS_OK;
}
