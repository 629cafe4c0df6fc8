/* study_yaml_nodes.c: the study reader's node helpers: errors placed at FILE:LINE:COLUMN with the key's path,
 * key checks with "did you mean", and typed values (numbers, strings, booleans, lists, paths).
 * SPDX-License-Identifier: MIT */
#include "study_yaml_impl.h"

/* ---- parsing context and error helpers ---------------------------------------------------------- */

ds_status sy_fail(const pctx *c, ds_status code, const yaml_node_t *at, const char *path, double value, const char *fmt,
                  ...)
{
    char what[200];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    size_t line = at != NULL ? at->start_mark.line + 1 : 1;
    size_t col = at != NULL ? at->start_mark.column + 1 : 1;
    if (path != NULL && path[0] != '\0') {
        return ds_error_set(c->err, code, path, value, "%s:%zu:%zu: %s: %s", c->file, line, col, path, what);
    }
    return ds_error_set(c->err, code, path, value, "%s:%zu:%zu: %s", c->file, line, col, what);
}

/* An error from a library call (damper constructors, SPEC parser) placed at a node of the study. */
ds_status sy_relay(const pctx *c, const yaml_node_t *at, const char *path, ds_status st)
{
    if (c->err == NULL) {
        return st;
    }
    char msg[sizeof c->err->msg];
    snprintf(msg, sizeof msg, "%s", c->err->msg);
    double value = c->err->value;
    return sy_fail(c, st, at, path, c->err->has_value ? value : NAN, "%s", msg);
}

void sy_join(char *out, size_t cap, const char *path, const char *key)
{
    if (path == NULL || path[0] == '\0') {
        snprintf(out, cap, "%s", key);
    } else {
        snprintf(out, cap, "%s.%s", path, key);
    }
}

const char *sy_type_name(const yaml_node_t *n)
{
    switch (n->type) {
    case YAML_SCALAR_NODE:
        return "a scalar";
    case YAML_SEQUENCE_NODE:
        return "a list";
    case YAML_MAPPING_NODE:
        return "a mapping";
    default:
        return "empty";
    }
}

const char *sy_scalar(const yaml_node_t *n)
{
    return (const char *)n->data.scalar.value;
}

static void list_options(char *out, size_t cap, const char *const options[], size_t n)
{
    size_t used = 0;
    out[0] = '\0';
    for (size_t i = 0; i < n && used < cap; i++) {
        int w = snprintf(out + used, cap - used, "%s%s", i ? ", " : "", options[i]);
        if (w < 0) {
            break;
        }
        used += (size_t)w;
    }
}

/* The tail of an "unknown name" message: "; did you mean 'X'? (LABEL: a, b, c)" when one option is a
 * plausible typo of word (suggest), else " (LABEL: a, b, c)" without a guess. */
void sy_hint(char *out, size_t cap, const char *word, const char *const options[], size_t n, const char *label)
{
    char accepted[400];
    list_options(accepted, sizeof accepted, options, n);
    const char *s = ds_suggest(word, options, n);
    if (n == 0) {
        snprintf(out, cap, " (%s: none)", label);
    } else if (s != NULL) {
        snprintf(out, cap, "; did you mean '%s'? (%s: %s)", s, label, accepted);
    } else {
        snprintf(out, cap, " (%s: %s)", label, accepted);
    }
}

/* ---- node access ---------------------------------------------------------------------------------- */

yaml_node_t *sy_node_at(const pctx *c, int index)
{
    return yaml_document_get_node(c->doc, index);
}

ds_status sy_need_mapping(const pctx *c, const yaml_node_t *n, const char *path)
{
    if (n->type != YAML_MAPPING_NODE) {
        return sy_fail(c, DS_EINVAL, n, path, NAN, "expected a mapping (key: value lines), got %s", sy_type_name(n));
    }
    return DS_OK;
}

/* Value node of key in a mapping, or NULL. */
yaml_node_t *sy_map_find(const pctx *c, const yaml_node_t *map, const char *key)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = sy_node_at(c, p->key);
        if (k != NULL && k->type == YAML_SCALAR_NODE && strcmp(sy_scalar(k), key) == 0) {
            return sy_node_at(c, p->value);
        }
    }
    return NULL;
}

/* CLI options the study model cannot carry yet (study.h has no field for them): their key gets a
 * "use the command line" message instead of a guess. Returns the flag and sets *cmd, or NULL. */
static const char *not_yet(const char *path, const char *key, const char **cmd)
{
    static const struct {
        const char *path, *key, *cmd;
    } table[] = {
        {"analyses.doe", "factor", "doe"},
        {"analyses.doe", "response", "doe"},
        {"analyses.compare", "load", "compare"},
        {"analyses.match", "verify", "match"},
    };
    for (size_t i = 0; path != NULL && i < sizeof table / sizeof table[0]; i++) {
        if (strcmp(path, table[i].path) == 0 && strcmp(key, table[i].key) == 0) {
            *cmd = table[i].cmd;
            return table[i].key;
        }
    }
    return NULL;
}

/* Every key of map must be a scalar from allowed[], given once; else name it and the closest valid key. */
ds_status sy_check_keys(const pctx *c, const yaml_node_t *map, const char *path, const char *const allowed[], size_t n)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = sy_node_at(c, p->key);
        if (k == NULL || k->type != YAML_SCALAR_NODE) {
            return sy_fail(c, DS_EINVAL, k, path, NAN, "keys must be plain names, got %s",
                           k ? sy_type_name(k) : "none");
        }
        int known = 0;
        for (size_t i = 0; i < n; i++) {
            if (strcmp(sy_scalar(k), allowed[i]) == 0) {
                known = 1;
            }
        }
        char full[128];
        sy_join(full, sizeof full, path, sy_scalar(k));
        if (!known) {
            const char *cmd = NULL, *flag = not_yet(path, sy_scalar(k), &cmd);
            if (flag != NULL) {
                return sy_fail(c, DS_EINVAL, k, full, NAN,
                               "'%s' is not yet supported in study files; use the command line: dampspec %s --%s",
                               sy_scalar(k), cmd, flag);
            }
            char tail[440];
            sy_hint(tail, sizeof tail, sy_scalar(k), allowed, n, "accepted here");
            return sy_fail(c, DS_EINVAL, k, full, NAN, "unknown key '%s'%s", sy_scalar(k), tail);
        }
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; q++) {
            yaml_node_t *kq = sy_node_at(c, q->key);
            if (kq != NULL && kq->type == YAML_SCALAR_NODE && strcmp(sy_scalar(kq), sy_scalar(k)) == 0) {
                return sy_fail(c, DS_EINVAL, k, full, NAN, "key given twice (first at line %zu)",
                               (size_t)kq->start_mark.line + 1);
            }
        }
    }
    return DS_OK;
}

/* A C-locale decimal number that is the whole scalar, finite. */
int sy_parse_double_text(const char *s, double *out)
{
    return ds_number_parse(s, out);
}

ds_status sy_node_number(const pctx *c, const yaml_node_t *n, const char *path, double *out)
{
    if (n->type != YAML_SCALAR_NODE || !sy_parse_double_text(sy_scalar(n), out)) {
        if (n->type == YAML_SCALAR_NODE) {
            return sy_fail(c, DS_EINVAL, n, path, NAN, "'%s' is not a number (expected a finite decimal)",
                           sy_scalar(n));
        }
        return sy_fail(c, DS_EINVAL, n, path, NAN, "expected a number, got %s", sy_type_name(n));
    }
    return DS_OK;
}

/* Number at key of map; *given says whether it was there (required ones fail when absent). */
ds_status sy_get_number(const pctx *c, const yaml_node_t *map, const char *path, const char *key, int required, bound b,
                        const char *unit, double *out, int *given)
{
    char full[128];
    sy_join(full, sizeof full, path, key);
    yaml_node_t *n = sy_map_find(c, map, key);
    if (given != NULL) {
        *given = n != NULL;
    }
    if (n == NULL) {
        if (required) {
            return sy_fail(c, DS_EINVAL, map, full, NAN, "missing required field '%s' (%s)", key, unit);
        }
        return DS_OK;
    }
    double x;
    ds_status st = sy_node_number(c, n, full, &x);
    if (st != DS_OK) {
        return st;
    }
    if ((b == POSITIVE && !(x > 0)) || (b == NONNEG && !(x >= 0))) {
        return sy_fail(c, DS_EINVAL, n, full, x, "= %g %s: must be %s", x, unit, b == POSITIVE ? "> 0" : ">= 0");
    }
    *out = x;
    return DS_OK;
}

ds_status sy_check_range(const pctx *c, const yaml_node_t *at, const char *path, double x, double lo, double hi,
                         const char *unit)
{
    if (x == 0.0 || (fabs(x) >= lo && fabs(x) <= hi)) {
        return DS_OK;
    }
    return sy_fail(c, DS_EINVAL, at, path, x, "= %g %s: outside the accepted range %s[%g, %g] %s", x, unit,
                   x < 0.0 ? "|value| " : "", lo, hi, unit);
}

ds_status sy_get_bounded(const pctx *c, const yaml_node_t *map, const char *path, const char *key, int required,
                         bound b, double lo, double hi, const char *unit, double *out, int *given)
{
    int g = 0;
    ds_status st = sy_get_number(c, map, path, key, required, b, unit, out, &g);
    if (given != NULL) {
        *given = g;
    }
    if (st != DS_OK || !g) {
        return st;
    }
    char full[128];
    sy_join(full, sizeof full, path, key);
    return sy_check_range(c, sy_map_find(c, map, key), full, *out, lo, hi, unit);
}

ds_status sy_get_string(const pctx *c, const yaml_node_t *map, const char *path, const char *key, int required,
                        char *out, size_t cap, const yaml_node_t **where)
{
    char full[128];
    sy_join(full, sizeof full, path, key);
    yaml_node_t *n = sy_map_find(c, map, key);
    if (where != NULL) {
        *where = n;
    }
    if (n == NULL) {
        if (required) {
            return sy_fail(c, DS_EINVAL, map, full, NAN, "missing required field '%s'", key);
        }
        return DS_OK;
    }
    if (n->type != YAML_SCALAR_NODE) {
        return sy_fail(c, DS_EINVAL, n, full, NAN, "expected text, got %s", sy_type_name(n));
    }
    if (strlen(sy_scalar(n)) >= cap) {
        return sy_fail(c, DS_EINVAL, n, full, NAN, "text of %zu characters is too long (at most %zu)",
                       strlen(sy_scalar(n)), cap - 1);
    }
    snprintf(out, cap, "%s", sy_scalar(n));
    return DS_OK;
}

/* A YAML boolean: true/false, yes/no, on/off. */
int sy_parse_bool(const char *s, int *out)
{
    static const char *const yes[] = {"true", "True", "TRUE", "yes", "Yes", "on", "On"};
    static const char *const no[] = {"false", "False", "FALSE", "no", "No", "off", "Off"};
    for (size_t i = 0; i < sizeof yes / sizeof yes[0]; i++) {
        if (strcmp(s, yes[i]) == 0) {
            *out = 1;
            return 1;
        }
        if (strcmp(s, no[i]) == 0) {
            *out = 0;
            return 1;
        }
    }
    return 0;
}

ds_status sy_get_bool(const pctx *c, const yaml_node_t *map, const char *path, const char *key, int *out)
{
    yaml_node_t *n = sy_map_find(c, map, key);
    if (n == NULL) {
        return DS_OK;
    }
    char full[128];
    sy_join(full, sizeof full, path, key);
    if (n->type != YAML_SCALAR_NODE || !sy_parse_bool(sy_scalar(n), out)) {
        return sy_fail(c, DS_EINVAL, n, full, NAN, "expected true or false, got %s",
                       n->type == YAML_SCALAR_NODE ? sy_scalar(n) : sy_type_name(n));
    }
    return DS_OK;
}

/* A list of texts (each a scalar of at most cap - 1 characters); 1..n_max items; what names one item in
 * the error ("name", "metric", "target"). */
ds_status sy_get_names(const pctx *c, const yaml_node_t *n, const char *path, size_t n_max, size_t cap,
                       const char *what, char *out, size_t *count)
{
    if (n->type != YAML_SEQUENCE_NODE) {
        return sy_fail(c, DS_EINVAL, n, path, NAN, "expected a list like [a, b], got %s", sy_type_name(n));
    }
    size_t k = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (k < 1 || k > n_max) {
        return sy_fail(c, DS_EINVAL, n, path, (double)k, "list of %zu items: must have 1 to %zu", k, n_max);
    }
    for (size_t i = 0; i < k; i++) {
        yaml_node_t *x = sy_node_at(c, n->data.sequence.items.start[i]);
        char item[140];
        snprintf(item, sizeof item, "%s[%zu]", path, i);
        if (x->type != YAML_SCALAR_NODE || sy_scalar(x)[0] == '\0' || strlen(sy_scalar(x)) >= cap) {
            return sy_fail(c, DS_EINVAL, x, item, NAN, "expected a %s of 1 to %zu characters", what, cap - 1);
        }
        snprintf(out + i * cap, cap, "%s", sy_scalar(x));
    }
    *count = k;
    return DS_OK;
}

/* A list of numbers; n_min..n_max items. */
ds_status sy_get_list(const pctx *c, const yaml_node_t *n, const char *path, size_t n_min, size_t n_max, double out[],
                      size_t *count)
{
    if (n->type != YAML_SEQUENCE_NODE) {
        return sy_fail(c, DS_EINVAL, n, path, NAN, "expected a list of numbers like [a, b], got %s", sy_type_name(n));
    }
    size_t k = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (k < n_min || k > n_max) {
        if (n_min == n_max) {
            return sy_fail(c, DS_EINVAL, n, path, (double)k, "list of %zu numbers: must have exactly %zu", k, n_min);
        }
        return sy_fail(c, DS_EINVAL, n, path, (double)k, "list of %zu numbers: must have %zu to %zu", k, n_min, n_max);
    }
    for (size_t i = 0; i < k; i++) {
        char item[140];
        snprintf(item, sizeof item, "%s[%zu]", path, i);
        ds_status st = sy_node_number(c, sy_node_at(c, n->data.sequence.items.start[i]), item, &out[i]);
        if (st != DS_OK) {
            return st;
        }
    }
    *count = k;
    return DS_OK;
}

void sy_resolve_path(const pctx *c, const char *rel, char *out, size_t cap)
{
    if (rel[0] == '/' || c->base_dir == NULL || c->base_dir[0] == '\0' || strcmp(c->base_dir, ".") == 0) {
        snprintf(out, cap, "%s", rel);
    } else {
        snprintf(out, cap, "%s/%s", c->base_dir, rel);
    }
}
