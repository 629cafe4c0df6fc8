/* study_yaml_dampers.c: the study file's vehicle and its named dampers (linear, asymmetric, knee,
 * dyno table, SPEC text).
 * SPDX-License-Identifier: MIT */
#include "study_yaml_impl.h"

/* ---- vehicle -------------------------------------------------------------------------------------- */

ds_status sy_parse_vehicle(const pctx *c, const yaml_node_t *n, ds_vehicle *v)
{
    ds_status st = sy_need_mapping(c, n, "vehicle");
    if (st != DS_OK) {
        return st;
    }
    char model[32];
    const yaml_node_t *where = NULL;
    st = sy_get_string(c, n, "vehicle", "model", 1, model, sizeof model, &where);
    if (st != DS_OK) {
        return st;
    }
    ds_model_kind kind;
    ds_error tmp;
    if (ds_model_kind_parse(model, &kind, &tmp) != DS_OK) {
        static const char *const kinds[] = {"quarter1", "quarter2", "half-roll", "half-pitch", "full"};
        char tail[200];
        sy_hint(tail, sizeof tail, model, kinds, 5, "accepted");
        return sy_fail(c, DS_EINVAL, where, "vehicle.model", NAN, "unknown model '%s'%s", model, tail);
    }
    ds_vehicle_default(v, kind);
    const char *names[48];
    size_t np = ds_vehicle_param_names(kind, names + 1, sizeof names / sizeof names[0] - 1);
    if (np > sizeof names / sizeof names[0] - 1) {
        np = sizeof names / sizeof names[0] - 1; /* never: the full car reads 25 */
    }
    names[0] = "model";
    st = sy_check_keys(c, n, "vehicle", names, np + 1);
    if (st != DS_OK) {
        return st;
    }
    for (size_t i = 1; i <= np; i++) {
        /* the parameter's own range: zero allowed (damping, bars, per-corner overrides), any sign (y-cg) */
        const int range = ds_vehicle_param_range(names[i]);
        const int nonneg = range == 1;
        double x;
        int given = 0;
        char unit[24];
        snprintf(unit, sizeof unit, "%s", ds_vehicle_param_unit(names[i]));
        st = sy_get_number(c, n, "vehicle", names[i], 0,
                           range == 2 ? ANY
                           : nonneg   ? NONNEG
                                      : POSITIVE,
                           unit, &x, &given);
        if (st != DS_OK) {
            return st;
        }
        if (given) {
            /* The parameter's physical range, as the CLI's --NAME: named at its own line. */
            double lo = 0.0, hi = 0.0;
            if (ds_vehicle_param_bounds(names[i], &lo, &hi) == DS_OK) {
                char full[128];
                sy_join(full, sizeof full, "vehicle", names[i]);
                st = sy_check_range(c, sy_map_find(c, n, names[i]), full, x, lo, hi, unit);
                if (st != DS_OK) {
                    return st;
                }
            }
            ds_vehicle_set(v, names[i], x, NULL);
        }
    }
    ds_error e;
    if (ds_vehicle_check(v, &e) != DS_OK) {
        return sy_fail(c, DS_EINVAL, n, "vehicle", e.has_value ? e.value : NAN, "%s", e.msg);
    }
    return DS_OK;
}

/* ---- dampers -------------------------------------------------------------------------------------- */

typedef struct side_in {
    int given;    /* the side key is present */
    int has_knee; /* hs and knee given */
    ds_damper_side s;
    const yaml_node_t *node;
} side_in;

/* The node holding one side's value: the mapping's key value, the list's item, or the scalar itself. */
static const yaml_node_t *value_node(const pctx *c, const yaml_node_t *n, const char *key, size_t item)
{
    if (n->type == YAML_MAPPING_NODE) {
        const yaml_node_t *v = sy_map_find(c, n, key);
        return v != NULL ? v : n;
    }
    if (n->type == YAML_SEQUENCE_NODE && (size_t)(n->data.sequence.items.top - n->data.sequence.items.start) > item) {
        return sy_node_at(c, n->data.sequence.items.start[item]);
    }
    return n;
}

/* The CLI's text form of a side, "LS" or "LS,HS,KNEE" (as --rebound 3000,1200,0.1): 1 or 3 numbers. */
static size_t side_text(const char *text, double v[3])
{
    char buf[128];
    if (strlen(text) >= sizeof buf) {
        return 0;
    }
    snprintf(buf, sizeof buf, "%s", text);
    size_t k = 0;
    for (char *p = buf;; k++) {
        char *comma = strchr(p, ',');
        if (comma != NULL) {
            *comma = '\0';
        }
        if (k >= 3 || !sy_parse_double_text(p, &v[k])) {
            return 0;
        }
        if (comma == NULL) {
            return k + 1 == 2 ? 0 : k + 1;
        }
        p = comma + 1;
    }
}

/* One side: a number (LS), the CLI text "LS,HS,KNEE", [LS] or [LS, HS, KNEE], or {ls, hs, knee}. */
static ds_status parse_side(const pctx *c, const yaml_node_t *n, const char *path, side_in *out)
{
    out->given = 1;
    out->node = n;
    out->has_knee = 0;
    if (n->type == YAML_SCALAR_NODE) {
        double v[3];
        size_t k = side_text(sy_scalar(n), v);
        if (k == 0) {
            return sy_fail(
                c, DS_EINVAL, n, path, NAN,
                "'%s' is not LS or LS,HS,KNEE (slopes N s/m, knee m/s; or [LS, HS, KNEE] or {ls:, hs:, knee:})",
                sy_scalar(n));
        }
        out->s.ls = v[0];
        if (k == 3) {
            out->s.hs = v[1];
            out->s.knee = v[2];
            out->has_knee = 1;
        }
    } else if (n->type == YAML_SEQUENCE_NODE) {
        double v[3];
        size_t k = 0;
        ds_status st = sy_get_list(c, n, path, 1, 3, v, &k);
        if (st != DS_OK) {
            return st;
        }
        if (k == 2) {
            return sy_fail(c, DS_EINVAL, n, path, 2, "list of 2 numbers: give [LS] or [LS, HS, KNEE]");
        }
        out->s.ls = v[0];
        if (k == 3) {
            out->s.hs = v[1];
            out->s.knee = v[2];
            out->has_knee = 1;
        }
    } else {
        static const char *const keys[] = {"ls", "hs", "knee"};
        ds_status st = sy_check_keys(c, n, path, keys, 3);
        int g_hs = 0, g_knee = 0;
        if (st == DS_OK) {
            st = sy_get_number(c, n, path, "ls", 1, ANY, "N s/m", &out->s.ls, NULL);
        }
        if (st == DS_OK) {
            st = sy_get_number(c, n, path, "hs", 0, ANY, "N s/m", &out->s.hs, &g_hs);
        }
        if (st == DS_OK) {
            st = sy_get_number(c, n, path, "knee", 0, ANY, "m/s", &out->s.knee, &g_knee);
        }
        if (st != DS_OK) {
            return st;
        }
        if (g_hs != g_knee) {
            char full[128];
            sy_join(full, sizeof full, path, g_hs ? "knee" : "hs");
            return sy_fail(c, DS_EINVAL, n, full, NAN,
                           "missing required field '%s': a knee curve needs both hs and knee", g_hs ? "knee" : "hs");
        }
        out->has_knee = g_hs;
    }
    /* Range checks here, so the message carries the exact path and points at the value. */
    char full[128];
    sy_join(full, sizeof full, path, "ls");
    if (!(out->s.ls >= 0)) {
        return sy_fail(c, DS_EINVAL, value_node(c, n, "ls", 0), full, out->s.ls, "= %g N s/m: must be >= 0", out->s.ls);
    }
    ds_status rs = sy_check_range(c, value_node(c, n, "ls", 0), full, out->s.ls, 0.0, DS_RANGE_SLOPE_MAX, "N s/m");
    if (rs != DS_OK) {
        return rs;
    }
    if (out->has_knee) {
        sy_join(full, sizeof full, path, "hs");
        if (!(out->s.hs >= 0)) {
            return sy_fail(c, DS_EINVAL, value_node(c, n, "hs", 1), full, out->s.hs, "= %g N s/m: must be >= 0",
                           out->s.hs);
        }
        rs = sy_check_range(c, value_node(c, n, "hs", 1), full, out->s.hs, 0.0, DS_RANGE_SLOPE_MAX, "N s/m");
        if (rs != DS_OK) {
            return rs;
        }
        sy_join(full, sizeof full, path, "knee");
        if (!(out->s.knee > 0)) {
            return sy_fail(c, DS_EINVAL, value_node(c, n, "knee", 2), full, out->s.knee, "= %g m/s: must be > 0",
                           out->s.knee);
        }
        rs = sy_check_range(c, value_node(c, n, "knee", 2), full, out->s.knee, DS_RANGE_KNEE_MIN, DS_RANGE_KNEE_MAX,
                            "m/s");
        if (rs != DS_OK) {
            return rs;
        }
    }
    return DS_OK;
}

static ds_status parse_damper(const pctx *c, const yaml_node_t *n, const char *path, ds_study_damper *out)
{
    static const char *const keys[] = {"cs", "rebound", "compression", "table", "damper-table", "spec"};
    ds_status st = sy_need_mapping(c, n, path);
    if (st == DS_OK) {
        st = sy_check_keys(c, n, path, keys, 6);
    }
    if (st != DS_OK) {
        return st;
    }
    yaml_node_t *cs = sy_map_find(c, n, "cs");
    yaml_node_t *rb = sy_map_find(c, n, "rebound");
    yaml_node_t *cp = sy_map_find(c, n, "compression");
    yaml_node_t *tb = sy_map_find(c, n, "table"), *tb2 = sy_map_find(c, n, "damper-table");
    yaml_node_t *sp = sy_map_find(c, n, "spec");
    int forms = (cs != NULL) + (rb != NULL || cp != NULL) + (tb != NULL) + (tb2 != NULL) + (sp != NULL);
    const char *table_key = tb != NULL ? "table" : "damper-table";
    if (tb == NULL) {
        tb = tb2;
    }
    if (forms != 1) {
        return sy_fail(c, DS_EINVAL, n, path, NAN,
                       forms == 0 ? "missing required field: give one of cs, rebound/compression, table, spec"
                                  : "give only one of cs, rebound/compression, table (or damper-table), spec");
    }
    ds_error e;
    ds_error_clear(&e);
    pctx cc = *c;
    cc.err = &e;
    char full[160];
    if (cs != NULL) {
        sy_join(full, sizeof full, path, "cs");
        double x;
        st = sy_get_bounded(c, n, path, "cs", 1, NONNEG, 0.0, DS_RANGE_SLOPE_MAX, "N s/m", &x, NULL);
        if (st == DS_OK && ds_damper_linear(&out->damper, x, &e) != DS_OK) {
            st = sy_relay(&cc, cs, full, e.code);
        }
    } else if (tb != NULL || sp != NULL) {
        char text[DS_STUDY_TEXT_MAX + 8];
        sy_join(full, sizeof full, path, tb ? table_key : "spec");
        yaml_node_t *v = tb ? tb : sp;
        if (v->type != YAML_SCALAR_NODE || sy_scalar(v)[0] == '\0') {
            return sy_fail(c, DS_EINVAL, v, full, NAN, "expected %s, got %s", tb ? "a CSV file path" : "a damper SPEC",
                           sy_type_name(v));
        }
        if (tb != NULL) {
            sy_resolve_path(c, sy_scalar(v), out->table_path, sizeof out->table_path);
            snprintf(text, sizeof text, "table:%s", out->table_path);
        } else {
            snprintf(text, sizeof text, "%s", sy_scalar(v));
        }
        ds_status s2 = ds_damper_spec_parse(text, &out->damper, &e);
        if (s2 != DS_OK) {
            st = sy_relay(&cc, v, full, s2);
        }
    } else {
        side_in r = {0}, k = {0};
        char pr[128], pc[128];
        sy_join(pr, sizeof pr, path, "rebound");
        sy_join(pc, sizeof pc, path, "compression");
        if (rb != NULL) {
            st = parse_side(c, rb, pr, &r);
        }
        if (st == DS_OK && cp != NULL) {
            st = parse_side(c, cp, pc, &k);
        }
        if (st != DS_OK) {
            return st;
        }
        /* One side alone: the same curve both ways (as the CLI SPEC grammar). */
        if (!r.given) {
            r = k;
        }
        if (!k.given) {
            k = r;
        }
        ds_status s2;
        if (!r.has_knee && !k.has_knee) {
            s2 = ds_damper_asymmetric(&out->damper, r.s.ls, k.s.ls, &e);
            if (s2 == DS_OK && r.s.ls == k.s.ls) {
                s2 = ds_damper_linear(&out->damper, r.s.ls, &e);
            }
        } else {
            /* A side given as LS alone is a straight line: HS = LS, and the other side's knee. */
            if (!r.has_knee) {
                r.s.hs = r.s.ls;
                r.s.knee = k.s.knee;
            }
            if (!k.has_knee) {
                k.s.hs = k.s.ls;
                k.s.knee = r.s.knee;
            }
            s2 = ds_damper_knee(&out->damper, &r.s, &k.s, &e);
        }
        if (s2 != DS_OK) {
            /* The constructor names "rebound.ls" etc.; put the study path in front. */
            char p2[160];
            sy_join(p2, sizeof p2, path, e.param[0] ? e.param : "rebound");
            st = sy_relay(&cc, rb ? rb : cp, p2, s2);
        }
    }
    if (st != DS_OK && c->err != NULL && e.code != DS_OK) {
        *c->err = e;
    }
    return st;
}

int sy_good_name(const char *s)
{
    if (s[0] == '\0' || strlen(s) >= DS_STUDY_NAME_MAX) {
        return 0;
    }
    for (const char *p = s; *p; p++) {
        if (!isalnum((unsigned char)*p) && *p != '_' && *p != '-' && *p != '.') {
            return 0;
        }
    }
    return 1;
}

ds_status sy_parse_dampers(const pctx *c, const yaml_node_t *n, ds_study *s)
{
    ds_status st = sy_need_mapping(c, n, "dampers");
    if (st != DS_OK) {
        return st;
    }
    size_t count = (size_t)(n->data.mapping.pairs.top - n->data.mapping.pairs.start);
    if (count == 0) {
        return sy_fail(c, DS_EINVAL, n, "dampers", NAN, "at least one damper is required");
    }
    if (count > DS_STUDY_MAX_DAMPERS) {
        return sy_fail(c, DS_EINVAL, n, "dampers", (double)count, "%zu dampers: at most %d are accepted", count,
                       DS_STUDY_MAX_DAMPERS);
    }
    for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
        yaml_node_t *k = sy_node_at(c, p->key);
        if (k->type != YAML_SCALAR_NODE || !sy_good_name(sy_scalar(k))) {
            return sy_fail(c, DS_EINVAL, k, "dampers", NAN, "damper names are 1 to %d letters, digits, '_', '-' or '.'",
                           DS_STUDY_NAME_MAX - 1);
        }
        for (size_t i = 0; i < s->n_dampers; i++) {
            if (strcmp(s->dampers[i].name, sy_scalar(k)) == 0) {
                return sy_fail(c, DS_EINVAL, k, "dampers", NAN, "damper '%s' given twice", sy_scalar(k));
            }
        }
        ds_study_damper *d = &s->dampers[s->n_dampers];
        memset(d, 0, sizeof *d);
        snprintf(d->name, sizeof d->name, "%s", sy_scalar(k));
        char path[128];
        sy_join(path, sizeof path, "dampers", d->name);
        st = parse_damper(c, sy_node_at(c, p->value), path, d);
        if (st != DS_OK) {
            return st;
        }
        s->n_dampers++;
    }
    return DS_OK;
}
