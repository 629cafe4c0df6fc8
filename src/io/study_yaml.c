/* study_yaml.c: reads a study file (YAML via libyaml's document API) into a ds_study, checking every key,
 * type and range, and reporting FILE:LINE:COLUMN plus the key's path ("dampers.soft.rebound.knee");
 * also holds the built-in default study (the thesis workflow on its reference quarter car).
 * SPDX-License-Identifier: MIT */
#include <dampspec/study.h>
#include <dampspec/design.h>
#include <dampspec/metric.h>
#include <dampspec/design_io.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include <dampspec/csv.h>
#include <dampspec/text_input.h>
#include <dampspec/damper_spec.h>
#include <dampspec/metrics.h>
#include <dampspec/vary.h>

/* ---- the default study -------------------------------------------------------------------------- */

/* The one text of the default study: `dampspec run` with no file parses it, `dampspec init` writes it.
 * Slopes: thesis Fig. 3.13 gives linear 0.5, asymmetric 0.6/0.4 and a knee curve with high-speed slope
 * 0.3 in an unstated unit; here 0.5 is the reference car's c_s = 2113.62 N s/m, so one thesis unit is
 * 4227.24 N s/m, and the DoE levels of Table 3.4 (0.3/0.8, 0.1/0.5) are converted with the same scale. */
static const char default_text[] =
    "# dampspec study file. Every key has the name of the matching CLI flag; units are SI throughout:\n"
    "# kg, kg m^2, N/m, N s/m, m, m/s, s, Hz. Run it with `dampspec run FILE [-o DIR]`.\n"
    "title: Thesis reference quarter car - linear vs asymmetric vs asymmetric knee damper\n"
    "description: >-\n"
    "  The thesis workflow on its reference quarter car (Table 3.2). Dampers use the slope ratios of\n"
    "  thesis Fig. 3.13 (linear 0.5, asymmetric 0.6/0.4, knee high-speed slope 0.3) applied to\n"
    "  c_s = 2113.62 N s/m, i.e. one thesis slope unit = 4227.24 N s/m; the DoE levels of Table 3.4\n"
    "  (LS 0.3/0.8, HS 0.1/0.5, knee 0.05/0.15 m/s) are converted with the same scale.\n"
    "\n"
    "vehicle:\n"
    "  model: quarter2       # quarter1 | quarter2 | half-roll | half-pitch\n"
    "  ms: 439.38            # sprung mass [kg]\n"
    "  mu: 42.27             # unsprung mass [kg]\n"
    "  ks: 22589.2           # suspension spring rate [N/m]\n"
    "  kt: 200000            # tyre stiffness [N/m]\n"
    "  ct: 352.27            # tyre damping [N s/m]\n"
    "\n"
    "# Named dampers (the same curve at every mount). Forms: `cs: C` (linear);\n"
    "# `rebound: LS` + `compression: LS` (asymmetric linear); per side `{ls: , hs: , knee: }` or\n"
    "# [LS, HS, KNEE] (knee curve, slopes N s/m, knee m/s, compression as magnitudes);\n"
    "# `table: FILE.csv` (dyno points velocity,force); `spec: TEXT` (the CLI's --damper SPEC).\n"
    "dampers:\n"
    "  linear:\n"
    "    cs: 2113.62         # thesis 0.5\n"
    "  asymmetric:\n"
    "    rebound: 2536.344   # thesis 0.6 = 1.2 c_s\n"
    "    compression: 1690.896 # thesis 0.4 = 0.8 c_s\n"
    "  asymmetric_knee:      # same low speed; high speed 0.6 c_s (thesis 0.3) beyond 0.1 m/s\n"
    "    rebound: {ls: 2536.344, hs: 1268.172, knee: 0.1}\n"
    "    compression: {ls: 1690.896, hs: 1268.172, knee: 0.1}\n"
    "\n"
    "# Named load cases: `step: A` [m] (+ `ramp: T` [s]); `sweep: F0:F1:T` [Hz:Hz:s] with\n"
    "# `sweep-law: log|linear` and `amplitude: A` [m] or `velocity: V` [m/s] (A = V / (2 pi f));\n"
    "# `profile: FILE.csv` (time,height). `duration` [s] and `rate` [Hz] set the recording,\n"
    "# `substeps` and `input-order` (1|3|5) the road inside a step, as the CLI's flags;\n"
    "# `phase: anti` drives the second wheel of a half car with -y.\n"
    "load_cases:\n"
    "  step_5cm:\n"
    "    step: 0.05          # thesis section 3.5: 0.05 m step\n"
    "    duration: 5\n"
    "    rate: 1000\n"
    "  sweep:\n"
    "    sweep: 0.1:20:200   # thesis section 2.5.2: 0.1 to 20 Hz over 200 s\n"
    "    sweep-law: log\n"
    "    velocity: 0.1       # constant road velocity amplitude [m/s]: decaying displacement\n"
    "    duration: 203       # 3 s to ring out after the sweep\n"
    "    rate: 300           # 20 samples per cycle at 15 Hz: estimate within 0.15 % of analytic\n"
    "\n"
    "analyses:\n"
    "  modes: true           # poles, natural frequencies, damping ratios (dampers linearised at v = 0)\n"
    "  frf:                  # analytic frequency response of the linearised car\n"
    "    fmin: 0.1\n"
    "    fmax: 20\n"
    "    points: 300\n"
    "  step:                 # every damper on the step, overlaid, with stepinfo metrics\n"
    "    load_case: step_5cm\n"
    "  compare:              # every metric of the step, damper by damper, best marked\n"
    "    load_case: step_5cm\n"
    "  sweep:                # every damper on the sweep: band RMS per frequency sector\n"
    "    load_case: sweep\n"
    "    bands: [0, 1, 3, 8, 15]\n"
    "  doe:                  # 2^3 full factorial of knee curves (thesis Table 3.4 in N s/m)\n"
    "    load_case: sweep\n"
    "    ls: [1268.172, 3381.792]  # low-speed slope, thesis 0.3 / 0.8 [N s/m]\n"
    "    hs: [422.724, 2113.62]    # high-speed slope, thesis 0.1 / 0.5 [N s/m]\n"
    "    knee: [0.05, 0.15]        # knee velocity [m/s]\n"
    "  match:                # keep the body response for 0.7 to 1.3 x the sprung mass\n"
    "    damper: linear\n"
    "    mass-ratio: [0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3]\n"
    "  vary:                 # every mode while the sprung mass varies\n"
    "    param: ms\n"
    "    from: 307.566\n"
    "    to: 571.194\n"
    "    points: 25\n"
    "    damper: linear\n"
    "\n"
    "output:\n"
    "  folder: dampspec-out\n"
    "  formats: [png, csv]       # add svg for vector plots; results.json and report.html are always written\n"
    "  histories: false          # true: every run's full-rate channels as CSV too (large)\n";

const char *ds_study_default_text(void)
{
    return default_text;
}

/* ---- parsing context and error helpers ---------------------------------------------------------- */

typedef struct pctx {
    yaml_document_t *doc;
    const char *file;
    const char *base_dir;
    ds_error *err;
} pctx;

/* Every study error goes out here: "FILE:LINE:COL: PATH: what", param = PATH. */
static ds_status fail(const pctx *c, ds_status code, const yaml_node_t *at, const char *path, double value,
                      const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 6, 7)))
#endif
    ;

static ds_status fail(const pctx *c, ds_status code, const yaml_node_t *at, const char *path, double value,
                      const char *fmt, ...)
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
static ds_status relay(const pctx *c, const yaml_node_t *at, const char *path, ds_status st)
{
    if (c->err == NULL) {
        return st;
    }
    char msg[sizeof c->err->msg];
    snprintf(msg, sizeof msg, "%s", c->err->msg);
    double value = c->err->value;
    return fail(c, st, at, path, c->err->has_value ? value : NAN, "%s", msg);
}

static void join(char *out, size_t cap, const char *path, const char *key)
{
    if (path == NULL || path[0] == '\0') {
        snprintf(out, cap, "%s", key);
    } else {
        snprintf(out, cap, "%s.%s", path, key);
    }
}

static const char *type_name(const yaml_node_t *n)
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

static const char *scalar(const yaml_node_t *n)
{
    return (const char *)n->data.scalar.value;
}

/* Edit distance (insert, delete, substitute, swap of two neighbours) for "did you mean" hints; names
 * are short. */
static size_t edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63) {
        return la > lb ? la : lb;
    }
    size_t pp[64], prev[64], cur[64];
    for (size_t j = 0; j <= lb; j++) {
        prev[j] = j;
        pp[j] = j;
    }
    for (size_t i = 1; i <= la; i++) {
        cur[0] = i;
        for (size_t j = 1; j <= lb; j++) {
            int ca = tolower((unsigned char)a[i - 1]), cb = tolower((unsigned char)b[j - 1]);
            size_t sub = prev[j - 1] + (ca != cb);
            size_t del = prev[j] + 1, ins = cur[j - 1] + 1;
            size_t best = sub < del ? sub : del;
            best = best < ins ? best : ins;
            if (i > 1 && j > 1 && ca == tolower((unsigned char)b[j - 2]) && tolower((unsigned char)a[i - 2]) == cb &&
                pp[j - 2] + 1 < best) {
                best = pp[j - 2] + 1;
            }
            cur[j] = best;
        }
        memcpy(pp, prev, (lb + 1) * sizeof prev[0]);
        memcpy(prev, cur, (lb + 1) * sizeof prev[0]);
    }
    return prev[lb];
}

static const char *closest(const char *word, const char *const options[], size_t n)
{
    const char *best = NULL;
    size_t best_d = (size_t)-1;
    for (size_t i = 0; i < n; i++) {
        size_t d = edit_distance(word, options[i]);
        if (d < best_d) {
            best_d = d;
            best = options[i];
        }
    }
    return best;
}

/* The closest option only when it is a plausible typo of word: at most a third of the word's letters
 * edited (at least 1 edit allowed, at most 3), and not the whole word; else NULL, so that `response`
 * suggests nothing instead of 'knee'. */
static const char *suggest(const char *word, const char *const options[], size_t n)
{
    const char *best = closest(word, options, n);
    if (best == NULL) {
        return NULL;
    }
    size_t len = strlen(word), d = edit_distance(word, best);
    size_t limit = len / 3;
    limit = limit < 1 ? 1 : limit > 3 ? 3 : limit;
    return d <= limit && d < len ? best : NULL;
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
static void hint(char *out, size_t cap, const char *word, const char *const options[], size_t n, const char *label)
{
    char accepted[400];
    list_options(accepted, sizeof accepted, options, n);
    const char *s = suggest(word, options, n);
    if (n == 0) {
        snprintf(out, cap, " (%s: none)", label);
    } else if (s != NULL) {
        snprintf(out, cap, "; did you mean '%s'? (%s: %s)", s, label, accepted);
    } else {
        snprintf(out, cap, " (%s: %s)", label, accepted);
    }
}

/* ---- node access ---------------------------------------------------------------------------------- */

static yaml_node_t *node_at(const pctx *c, int index)
{
    return yaml_document_get_node(c->doc, index);
}

static ds_status need_mapping(const pctx *c, const yaml_node_t *n, const char *path)
{
    if (n->type != YAML_MAPPING_NODE) {
        return fail(c, DS_EINVAL, n, path, NAN, "expected a mapping (key: value lines), got %s", type_name(n));
    }
    return DS_OK;
}

/* Value node of key in a mapping, or NULL. */
static yaml_node_t *map_find(const pctx *c, const yaml_node_t *map, const char *key)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = node_at(c, p->key);
        if (k != NULL && k->type == YAML_SCALAR_NODE && strcmp(scalar(k), key) == 0) {
            return node_at(c, p->value);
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
        {"analyses.frf", "freq", "frf"},         {"analyses.sweep", "overlap", "sweep"},
        {"analyses.sweep", "window", "sweep"},   {"analyses.sweep", "detrend", "sweep"},
        {"analyses.doe", "factor", "doe"},       {"analyses.doe", "response", "doe"},
        {"analyses.compare", "load", "compare"}, {"analyses.match", "new-ms", "match"},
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
static ds_status check_keys(const pctx *c, const yaml_node_t *map, const char *path, const char *const allowed[],
                            size_t n)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = node_at(c, p->key);
        if (k == NULL || k->type != YAML_SCALAR_NODE) {
            return fail(c, DS_EINVAL, k, path, NAN, "keys must be plain names, got %s", k ? type_name(k) : "none");
        }
        int known = 0;
        for (size_t i = 0; i < n; i++) {
            if (strcmp(scalar(k), allowed[i]) == 0) {
                known = 1;
            }
        }
        char full[128];
        join(full, sizeof full, path, scalar(k));
        if (!known) {
            const char *cmd = NULL, *flag = not_yet(path, scalar(k), &cmd);
            if (flag != NULL) {
                return fail(c, DS_EINVAL, k, full, NAN,
                            "'%s' is not yet supported in study files; use the command line: dampspec %s --%s",
                            scalar(k), cmd, flag);
            }
            char tail[440];
            hint(tail, sizeof tail, scalar(k), allowed, n, "accepted here");
            return fail(c, DS_EINVAL, k, full, NAN, "unknown key '%s'%s", scalar(k), tail);
        }
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; q++) {
            yaml_node_t *kq = node_at(c, q->key);
            if (kq != NULL && kq->type == YAML_SCALAR_NODE && strcmp(scalar(kq), scalar(k)) == 0) {
                return fail(c, DS_EINVAL, k, full, NAN, "key given twice (first at line %zu)",
                            (size_t)kq->start_mark.line + 1);
            }
        }
    }
    return DS_OK;
}

/* A C-locale decimal number that is the whole scalar, finite. */
static int parse_double_text(const char *s, double *out)
{
    if (s == NULL || *s == '\0') {
        return 0;
    }
    errno = 0;
    char *end = NULL;
    double x = strtod(s, &end);
    while (end != NULL && isspace((unsigned char)*end)) {
        end++;
    }
    if (end == s || end == NULL || *end != '\0' || errno == ERANGE || !isfinite(x)) {
        return 0;
    }
    *out = x;
    return 1;
}

static ds_status node_number(const pctx *c, const yaml_node_t *n, const char *path, double *out)
{
    if (n->type != YAML_SCALAR_NODE || !parse_double_text(scalar(n), out)) {
        if (n->type == YAML_SCALAR_NODE) {
            return fail(c, DS_EINVAL, n, path, NAN, "'%s' is not a number (expected a finite decimal)", scalar(n));
        }
        return fail(c, DS_EINVAL, n, path, NAN, "expected a number, got %s", type_name(n));
    }
    return DS_OK;
}

typedef enum bound { ANY, POSITIVE, NONNEG } bound;

/* Number at key of map; *given says whether it was there (required ones fail when absent). */
static ds_status get_number(const pctx *c, const yaml_node_t *map, const char *path, const char *key, int required,
                            bound b, const char *unit, double *out, int *given)
{
    char full[128];
    join(full, sizeof full, path, key);
    yaml_node_t *n = map_find(c, map, key);
    if (given != NULL) {
        *given = n != NULL;
    }
    if (n == NULL) {
        if (required) {
            return fail(c, DS_EINVAL, map, full, NAN, "missing required field '%s' (%s)", key, unit);
        }
        return DS_OK;
    }
    double x;
    ds_status st = node_number(c, n, full, &x);
    if (st != DS_OK) {
        return st;
    }
    if ((b == POSITIVE && !(x > 0)) || (b == NONNEG && !(x >= 0))) {
        return fail(c, DS_EINVAL, n, full, x, "= %g %s: must be %s", x, unit, b == POSITIVE ? "> 0" : ">= 0");
    }
    *out = x;
    return DS_OK;
}

static ds_status get_string(const pctx *c, const yaml_node_t *map, const char *path, const char *key, int required,
                            char *out, size_t cap, const yaml_node_t **where)
{
    char full[128];
    join(full, sizeof full, path, key);
    yaml_node_t *n = map_find(c, map, key);
    if (where != NULL) {
        *where = n;
    }
    if (n == NULL) {
        if (required) {
            return fail(c, DS_EINVAL, map, full, NAN, "missing required field '%s'", key);
        }
        return DS_OK;
    }
    if (n->type != YAML_SCALAR_NODE) {
        return fail(c, DS_EINVAL, n, full, NAN, "expected text, got %s", type_name(n));
    }
    if (strlen(scalar(n)) >= cap) {
        return fail(c, DS_EINVAL, n, full, NAN, "text of %zu characters is too long (at most %zu)", strlen(scalar(n)),
                    cap - 1);
    }
    snprintf(out, cap, "%s", scalar(n));
    return DS_OK;
}

/* A YAML boolean: true/false, yes/no, on/off. */
static int parse_bool(const char *s, int *out)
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

static ds_status get_bool(const pctx *c, const yaml_node_t *map, const char *path, const char *key, int *out)
{
    yaml_node_t *n = map_find(c, map, key);
    if (n == NULL) {
        return DS_OK;
    }
    char full[128];
    join(full, sizeof full, path, key);
    if (n->type != YAML_SCALAR_NODE || !parse_bool(scalar(n), out)) {
        return fail(c, DS_EINVAL, n, full, NAN, "expected true or false, got %s",
                    n->type == YAML_SCALAR_NODE ? scalar(n) : type_name(n));
    }
    return DS_OK;
}

/* A list of names (each a scalar of at most cap - 1 characters); 1..n_max items. */
static ds_status get_names(const pctx *c, const yaml_node_t *n, const char *path, size_t n_max, size_t cap, char *out,
                           size_t *count)
{
    if (n->type != YAML_SEQUENCE_NODE) {
        return fail(c, DS_EINVAL, n, path, NAN, "expected a list like [a, b], got %s", type_name(n));
    }
    size_t k = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (k < 1 || k > n_max) {
        return fail(c, DS_EINVAL, n, path, (double)k, "list of %zu names: must have 1 to %zu", k, n_max);
    }
    for (size_t i = 0; i < k; i++) {
        yaml_node_t *x = node_at(c, n->data.sequence.items.start[i]);
        char item[140];
        snprintf(item, sizeof item, "%s[%zu]", path, i);
        if (x->type != YAML_SCALAR_NODE || scalar(x)[0] == '\0' || strlen(scalar(x)) >= cap) {
            return fail(c, DS_EINVAL, x, item, NAN, "expected a name of 1 to %zu characters", cap - 1);
        }
        snprintf(out + i * cap, cap, "%s", scalar(x));
    }
    *count = k;
    return DS_OK;
}

/* A list of numbers; n_min..n_max items. */
static ds_status get_list(const pctx *c, const yaml_node_t *n, const char *path, size_t n_min, size_t n_max,
                          double out[], size_t *count)
{
    if (n->type != YAML_SEQUENCE_NODE) {
        return fail(c, DS_EINVAL, n, path, NAN, "expected a list of numbers like [a, b], got %s", type_name(n));
    }
    size_t k = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (k < n_min || k > n_max) {
        if (n_min == n_max) {
            return fail(c, DS_EINVAL, n, path, (double)k, "list of %zu numbers: must have exactly %zu", k, n_min);
        }
        return fail(c, DS_EINVAL, n, path, (double)k, "list of %zu numbers: must have %zu to %zu", k, n_min, n_max);
    }
    for (size_t i = 0; i < k; i++) {
        char item[140];
        snprintf(item, sizeof item, "%s[%zu]", path, i);
        ds_status st = node_number(c, node_at(c, n->data.sequence.items.start[i]), item, &out[i]);
        if (st != DS_OK) {
            return st;
        }
    }
    *count = k;
    return DS_OK;
}

static void resolve_path(const pctx *c, const char *rel, char *out, size_t cap)
{
    if (rel[0] == '/' || c->base_dir == NULL || c->base_dir[0] == '\0' || strcmp(c->base_dir, ".") == 0) {
        snprintf(out, cap, "%s", rel);
    } else {
        snprintf(out, cap, "%s/%s", c->base_dir, rel);
    }
}

/* ---- vehicle -------------------------------------------------------------------------------------- */

static ds_status parse_vehicle(const pctx *c, const yaml_node_t *n, ds_vehicle *v)
{
    ds_status st = need_mapping(c, n, "vehicle");
    if (st != DS_OK) {
        return st;
    }
    char model[32];
    const yaml_node_t *where = NULL;
    st = get_string(c, n, "vehicle", "model", 1, model, sizeof model, &where);
    if (st != DS_OK) {
        return st;
    }
    ds_model_kind kind;
    ds_error tmp;
    if (ds_model_kind_parse(model, &kind, &tmp) != DS_OK) {
        static const char *const kinds[] = {"quarter1", "quarter2", "half-roll", "half-pitch", "full"};
        char tail[200];
        hint(tail, sizeof tail, model, kinds, 5, "accepted");
        return fail(c, DS_EINVAL, where, "vehicle.model", NAN, "unknown model '%s'%s", model, tail);
    }
    ds_vehicle_default(v, kind);
    const char *names[48];
    size_t np = ds_vehicle_param_names(kind, names + 1, sizeof names / sizeof names[0] - 1);
    if (np > sizeof names / sizeof names[0] - 1) {
        np = sizeof names / sizeof names[0] - 1; /* never: the full car reads 25 */
    }
    names[0] = "model";
    st = check_keys(c, n, "vehicle", names, np + 1);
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
        st = get_number(c, n, "vehicle", names[i], 0, range == 2 ? ANY : nonneg ? NONNEG : POSITIVE, unit, &x,
                        &given);
        if (st != DS_OK) {
            return st;
        }
        if (given) {
            ds_vehicle_set(v, names[i], x, NULL);
        }
    }
    ds_error e;
    if (ds_vehicle_check(v, &e) != DS_OK) {
        return fail(c, DS_EINVAL, n, "vehicle", e.has_value ? e.value : NAN, "%s", e.msg);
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
        const yaml_node_t *v = map_find(c, n, key);
        return v != NULL ? v : n;
    }
    if (n->type == YAML_SEQUENCE_NODE && (size_t)(n->data.sequence.items.top - n->data.sequence.items.start) > item) {
        return node_at(c, n->data.sequence.items.start[item]);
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
        if (k >= 3 || !parse_double_text(p, &v[k])) {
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
        size_t k = side_text(scalar(n), v);
        if (k == 0) {
            return fail(c, DS_EINVAL, n, path, NAN,
                        "'%s' is not LS or LS,HS,KNEE (slopes N s/m, knee m/s; or [LS, HS, KNEE] or {ls:, hs:, knee:})",
                        scalar(n));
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
        ds_status st = get_list(c, n, path, 1, 3, v, &k);
        if (st != DS_OK) {
            return st;
        }
        if (k == 2) {
            return fail(c, DS_EINVAL, n, path, 2, "list of 2 numbers: give [LS] or [LS, HS, KNEE]");
        }
        out->s.ls = v[0];
        if (k == 3) {
            out->s.hs = v[1];
            out->s.knee = v[2];
            out->has_knee = 1;
        }
    } else {
        static const char *const keys[] = {"ls", "hs", "knee"};
        ds_status st = check_keys(c, n, path, keys, 3);
        int g_hs = 0, g_knee = 0;
        if (st == DS_OK) {
            st = get_number(c, n, path, "ls", 1, ANY, "N s/m", &out->s.ls, NULL);
        }
        if (st == DS_OK) {
            st = get_number(c, n, path, "hs", 0, ANY, "N s/m", &out->s.hs, &g_hs);
        }
        if (st == DS_OK) {
            st = get_number(c, n, path, "knee", 0, ANY, "m/s", &out->s.knee, &g_knee);
        }
        if (st != DS_OK) {
            return st;
        }
        if (g_hs != g_knee) {
            char full[128];
            join(full, sizeof full, path, g_hs ? "knee" : "hs");
            return fail(c, DS_EINVAL, n, full, NAN, "missing required field '%s': a knee curve needs both hs and knee",
                        g_hs ? "knee" : "hs");
        }
        out->has_knee = g_hs;
    }
    /* Range checks here, so the message carries the exact path and points at the value. */
    char full[128];
    join(full, sizeof full, path, "ls");
    if (!(out->s.ls >= 0)) {
        return fail(c, DS_EINVAL, value_node(c, n, "ls", 0), full, out->s.ls, "= %g N s/m: must be >= 0", out->s.ls);
    }
    if (out->has_knee) {
        join(full, sizeof full, path, "hs");
        if (!(out->s.hs >= 0)) {
            return fail(c, DS_EINVAL, value_node(c, n, "hs", 1), full, out->s.hs, "= %g N s/m: must be >= 0",
                        out->s.hs);
        }
        join(full, sizeof full, path, "knee");
        if (!(out->s.knee > 0)) {
            return fail(c, DS_EINVAL, value_node(c, n, "knee", 2), full, out->s.knee, "= %g m/s: must be > 0",
                        out->s.knee);
        }
    }
    return DS_OK;
}

static ds_status parse_damper(const pctx *c, const yaml_node_t *n, const char *path, ds_study_damper *out)
{
    static const char *const keys[] = {"cs", "rebound", "compression", "table", "damper-table", "spec"};
    ds_status st = need_mapping(c, n, path);
    if (st == DS_OK) {
        st = check_keys(c, n, path, keys, 6);
    }
    if (st != DS_OK) {
        return st;
    }
    yaml_node_t *cs = map_find(c, n, "cs");
    yaml_node_t *rb = map_find(c, n, "rebound");
    yaml_node_t *cp = map_find(c, n, "compression");
    yaml_node_t *tb = map_find(c, n, "table"), *tb2 = map_find(c, n, "damper-table");
    yaml_node_t *sp = map_find(c, n, "spec");
    int forms = (cs != NULL) + (rb != NULL || cp != NULL) + (tb != NULL) + (tb2 != NULL) + (sp != NULL);
    const char *table_key = tb != NULL ? "table" : "damper-table";
    if (tb == NULL) {
        tb = tb2;
    }
    if (forms != 1) {
        return fail(c, DS_EINVAL, n, path, NAN,
                    forms == 0 ? "missing required field: give one of cs, rebound/compression, table, spec"
                               : "give only one of cs, rebound/compression, table (or damper-table), spec");
    }
    ds_error e;
    ds_error_clear(&e);
    pctx cc = *c;
    cc.err = &e;
    char full[160];
    if (cs != NULL) {
        join(full, sizeof full, path, "cs");
        double x;
        st = get_number(c, n, path, "cs", 1, NONNEG, "N s/m", &x, NULL);
        if (st == DS_OK && ds_damper_linear(&out->damper, x, &e) != DS_OK) {
            st = relay(&cc, cs, full, e.code);
        }
    } else if (tb != NULL || sp != NULL) {
        char text[DS_STUDY_TEXT_MAX + 8];
        join(full, sizeof full, path, tb ? table_key : "spec");
        yaml_node_t *v = tb ? tb : sp;
        if (v->type != YAML_SCALAR_NODE || scalar(v)[0] == '\0') {
            return fail(c, DS_EINVAL, v, full, NAN, "expected %s, got %s", tb ? "a CSV file path" : "a damper SPEC",
                        type_name(v));
        }
        if (tb != NULL) {
            resolve_path(c, scalar(v), out->table_path, sizeof out->table_path);
            snprintf(text, sizeof text, "table:%s", out->table_path);
        } else {
            snprintf(text, sizeof text, "%s", scalar(v));
        }
        ds_status s2 = ds_damper_spec_parse(text, &out->damper, &e);
        if (s2 != DS_OK) {
            st = relay(&cc, v, full, s2);
        }
    } else {
        side_in r = {0}, k = {0};
        char pr[128], pc[128];
        join(pr, sizeof pr, path, "rebound");
        join(pc, sizeof pc, path, "compression");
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
            join(p2, sizeof p2, path, e.param[0] ? e.param : "rebound");
            st = relay(&cc, rb ? rb : cp, p2, s2);
        }
    }
    if (st != DS_OK && c->err != NULL && e.code != DS_OK) {
        *c->err = e;
    }
    return st;
}

static int good_name(const char *s)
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

static ds_status parse_dampers(const pctx *c, const yaml_node_t *n, ds_study *s)
{
    ds_status st = need_mapping(c, n, "dampers");
    if (st != DS_OK) {
        return st;
    }
    size_t count = (size_t)(n->data.mapping.pairs.top - n->data.mapping.pairs.start);
    if (count == 0) {
        return fail(c, DS_EINVAL, n, "dampers", NAN, "at least one damper is required");
    }
    if (count > DS_STUDY_MAX_DAMPERS) {
        return fail(c, DS_EINVAL, n, "dampers", (double)count, "%zu dampers: at most %d are accepted", count,
                    DS_STUDY_MAX_DAMPERS);
    }
    for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
        yaml_node_t *k = node_at(c, p->key);
        if (k->type != YAML_SCALAR_NODE || !good_name(scalar(k))) {
            return fail(c, DS_EINVAL, k, "dampers", NAN, "damper names are 1 to %d letters, digits, '_', '-' or '.'",
                        DS_STUDY_NAME_MAX - 1);
        }
        for (size_t i = 0; i < s->n_dampers; i++) {
            if (strcmp(s->dampers[i].name, scalar(k)) == 0) {
                return fail(c, DS_EINVAL, k, "dampers", NAN, "damper '%s' given twice", scalar(k));
            }
        }
        ds_study_damper *d = &s->dampers[s->n_dampers];
        memset(d, 0, sizeof *d);
        snprintf(d->name, sizeof d->name, "%s", scalar(k));
        char path[128];
        join(path, sizeof path, "dampers", d->name);
        st = parse_damper(c, node_at(c, p->value), path, d);
        if (st != DS_OK) {
            return st;
        }
        s->n_dampers++;
    }
    return DS_OK;
}

static ds_status get_count(const pctx *c, const yaml_node_t *m, const char *path, const char *key, size_t lo, size_t hi,
                           size_t *out);

/* ---- load cases ----------------------------------------------------------------------------------- */

/* A profile CSV (csv.h: header time,height in s and m), borrowed by the case's road. */
static ds_status read_profile(const pctx *c, const yaml_node_t *at, const char *path, const char *file,
                              ds_study_case *out)
{
    ds_error e;
    ds_error_clear(&e);
    double *t = NULL, *y = NULL;
    size_t n = 0;
    ds_status st = ds_csv_read_profile(file, &t, &y, &n, &e);
    if (st != DS_OK) {
        return fail(c, st, at, path, NAN, "profile file: %s", e.msg);
    }
    if (ds_road_profile(&out->road, t, y, n, &e) != DS_OK) {
        free(t);
        free(y);
        return fail(c, DS_EPARSE, at, path, NAN, "profile file '%s': %s", file, e.msg);
    }
    out->profile_t = t;
    out->profile_y = y;
    return DS_OK;
}

static ds_status parse_sweep_spec(const pctx *c, const yaml_node_t *v, const char *path, double f[3])
{
    if (v->type == YAML_SEQUENCE_NODE) {
        size_t k;
        return get_list(c, v, path, 3, 3, f, &k);
    }
    if (v->type == YAML_SCALAR_NODE) {
        char buf[128];
        snprintf(buf, sizeof buf, "%s", scalar(v));
        char *a = buf, *b = strchr(a, ':'), *d = b ? strchr(b + 1, ':') : NULL;
        if (b != NULL && d != NULL) {
            *b = '\0';
            *d = '\0';
            if (parse_double_text(a, &f[0]) && parse_double_text(b + 1, &f[1]) && parse_double_text(d + 1, &f[2])) {
                return DS_OK;
            }
        }
    }
    return fail(c, DS_EINVAL, v, path, NAN, "expected F0:F1:T (start Hz, end Hz, duration s), e.g. 0.1:20:200");
}

static ds_status parse_case(const pctx *c, const yaml_node_t *n, const char *path, ds_study_case *out)
{
    static const char *const keys[] = {"step",  "ramp",    "sweep",    "sweep-law", "amplitude", "velocity",
                                       "phase", "profile", "duration", "rate",      "substeps",  "input-order"};
    ds_status st = need_mapping(c, n, path);
    if (st == DS_OK) {
        st = check_keys(c, n, path, keys, sizeof keys / sizeof keys[0]);
    }
    if (st != DS_OK) {
        return st;
    }
    yaml_node_t *step = map_find(c, n, "step"), *sweep = map_find(c, n, "sweep"), *prof = map_find(c, n, "profile");
    int forms = (step != NULL) + (sweep != NULL) + (prof != NULL);
    if (forms != 1) {
        return fail(c, DS_EINVAL, n, path, NAN,
                    forms == 0 ? "missing required field: give one of step, sweep, profile"
                               : "give only one of step, sweep, profile");
    }
    ds_error e;
    char full[160];
    ds_sim_options_default(&out->sim);
    double default_duration = 5;
    if (step != NULL) {
        double a, ramp = 0;
        join(full, sizeof full, path, "step");
        st = get_number(c, n, path, "step", 1, ANY, "m", &a, NULL);
        if (st == DS_OK && a == 0) {
            st = fail(c, DS_EINVAL, step, full, a, "= 0 m: a step height must be non-zero");
        }
        if (st == DS_OK) {
            st = get_number(c, n, path, "ramp", 0, NONNEG, "s", &ramp, NULL);
        }
        if (st == DS_OK && ds_road_step(&out->road, a, ramp, &e) != DS_OK) {
            st = fail(c, DS_EINVAL, step, full, a, "%s", e.msg);
        }
    } else if (sweep != NULL) {
        double f[3];
        join(full, sizeof full, path, "sweep");
        st = parse_sweep_spec(c, sweep, full, f);
        if (st == DS_OK && !(f[0] > 0 && f[1] > f[0])) {
            st = fail(c, DS_EINVAL, sweep, full, f[0], "F0 = %g Hz, F1 = %g Hz: must be 0 < F0 < F1", f[0], f[1]);
        }
        if (st == DS_OK && !(f[2] > 0)) {
            st = fail(c, DS_EINVAL, sweep, full, f[2], "T = %g s: must be > 0", f[2]);
        }
        ds_sweep_law law = DS_SWEEP_LOG;
        char text[32] = "log";
        const yaml_node_t *where = NULL;
        if (st == DS_OK) {
            st = get_string(c, n, path, "sweep-law", 0, text, sizeof text, &where);
        }
        if (st == DS_OK) {
            if (strcmp(text, "log") == 0) {
                law = DS_SWEEP_LOG;
            } else if (strcmp(text, "linear") == 0) {
                law = DS_SWEEP_LINEAR;
            } else {
                join(full, sizeof full, path, "sweep-law");
                st = fail(c, DS_EINVAL, where, full, NAN, "'%s' is not a sweep law (accepted: log, linear)", text);
            }
        }
        double amp = 0, vel = 0;
        int g_amp = 0, g_vel = 0;
        if (st == DS_OK) {
            st = get_number(c, n, path, "amplitude", 0, POSITIVE, "m", &amp, &g_amp);
        }
        if (st == DS_OK) {
            st = get_number(c, n, path, "velocity", 0, POSITIVE, "m/s", &vel, &g_vel);
        }
        if (st == DS_OK && g_amp + g_vel != 1) {
            join(full, sizeof full, path, g_amp ? "velocity" : "amplitude");
            st = fail(c, DS_EINVAL, n, full, NAN,
                      g_amp ? "give amplitude [m] or velocity [m/s], not both"
                            : "missing required field: a sweep needs amplitude [m] or velocity [m/s]");
        }
        if (st == DS_OK &&
            ds_road_sweep(&out->road, f[0], f[1], f[2], law, g_vel ? DS_AMPLITUDE_VELOCITY : DS_AMPLITUDE_DISPLACEMENT,
                          g_vel ? vel : amp, &e) != DS_OK) {
            join(full, sizeof full, path, "sweep");
            st = fail(c, DS_EINVAL, sweep, full, NAN, "%s", e.msg);
        }
        default_duration = f[2] + 3;
    } else {
        join(full, sizeof full, path, "profile");
        if (prof->type != YAML_SCALAR_NODE || scalar(prof)[0] == '\0') {
            return fail(c, DS_EINVAL, prof, full, NAN, "expected a CSV file path, got %s", type_name(prof));
        }
        resolve_path(c, scalar(prof), out->profile_path, sizeof out->profile_path);
        st = read_profile(c, prof, full, out->profile_path, out);
        if (st == DS_OK) {
            default_duration = out->profile_t[out->road.n - 1];
        }
    }
    if (st != DS_OK) {
        return st;
    }
    char phase[16] = "in";
    const yaml_node_t *where = NULL;
    st = get_string(c, n, path, "phase", 0, phase, sizeof phase, &where);
    if (st == DS_OK) {
        if (strcmp(phase, "anti") == 0) {
            out->road.anti_phase = 1;
        } else if (strcmp(phase, "in") != 0) {
            join(full, sizeof full, path, "phase");
            st = fail(c, DS_EINVAL, where, full, NAN, "'%s' is not a phase (accepted: in, anti)", phase);
        }
    }
    out->sim.duration = default_duration > 0 ? default_duration : 5;
    if (st == DS_OK) {
        st = get_number(c, n, path, "duration", 0, POSITIVE, "s", &out->sim.duration, NULL);
    }
    if (st == DS_OK) {
        st = get_number(c, n, path, "rate", 0, POSITIVE, "Hz", &out->sim.rate, NULL);
    }
    /* The CLI's --substeps N (1 to 1e6) and --input-order 1|3|5 (sim.h), same ranges as there. */
    size_t k = out->sim.substeps;
    if (st == DS_OK) {
        st = get_count(c, n, path, "substeps", 1, 1000000, &k);
        out->sim.substeps = (unsigned)k;
    }
    k = out->sim.input_order;
    if (st == DS_OK) {
        st = get_count(c, n, path, "input-order", 1, 5, &k);
    }
    if (st == DS_OK && k != 1 && k != 3 && k != 5) {
        join(full, sizeof full, path, "input-order");
        st = fail(c, DS_EINVAL, map_find(c, n, "input-order"), full, (double)k,
                  "= %zu: must be 1, 3 or 5 (road polynomial degree inside a step)", k);
    }
    out->sim.input_order = (unsigned)k;
    return st;
}

static ds_status parse_cases(const pctx *c, const yaml_node_t *n, ds_study *s)
{
    ds_status st = need_mapping(c, n, "load_cases");
    if (st != DS_OK) {
        return st;
    }
    size_t count = (size_t)(n->data.mapping.pairs.top - n->data.mapping.pairs.start);
    if (count > DS_STUDY_MAX_CASES) {
        return fail(c, DS_EINVAL, n, "load_cases", (double)count, "%zu load cases: at most %d are accepted", count,
                    DS_STUDY_MAX_CASES);
    }
    for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
        yaml_node_t *k = node_at(c, p->key);
        if (k->type != YAML_SCALAR_NODE || !good_name(scalar(k))) {
            return fail(c, DS_EINVAL, k, "load_cases", NAN,
                        "load case names are 1 to %d letters, digits, '_', '-' or '.'", DS_STUDY_NAME_MAX - 1);
        }
        if (ds_study_find_case(s, scalar(k)) != NULL) {
            return fail(c, DS_EINVAL, k, "load_cases", NAN, "load case '%s' given twice", scalar(k));
        }
        ds_study_case *lc = &s->cases[s->n_cases];
        memset(lc, 0, sizeof *lc);
        snprintf(lc->name, sizeof lc->name, "%s", scalar(k));
        char path[128];
        join(path, sizeof path, "load_cases", lc->name);
        st = parse_case(c, node_at(c, p->value), path, lc);
        s->n_cases++; /* counted even on failure so ds_study_free releases its profile */
        if (st != DS_OK) {
            return st;
        }
    }
    return DS_OK;
}

/* ---- analyses ------------------------------------------------------------------------------------- */

/* An empty value: `step:` with nothing after it, `~` or `null` (YAML's null, unquoted). */
static int is_null(const yaml_node_t *n)
{
    if (n->type != YAML_SCALAR_NODE || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) {
        return 0;
    }
    const char *v = scalar(n);
    return v[0] == '\0' || strcmp(v, "~") == 0 || strcmp(v, "null") == 0 || strcmp(v, "Null") == 0 ||
           strcmp(v, "NULL") == 0;
}

/* `key: true|false` or `key: {options}`; *on set; *opts the mapping or NULL. required names the field an
 * analysis cannot run without (NULL: true/false is enough); an empty value then reports that field as
 * missing, with an example, rather than a type mismatch. */
static ds_status analysis_switch(const pctx *c, const yaml_node_t *n, const char *path, int *on,
                                 const yaml_node_t **opts, const char *required, const char *example)
{
    int mapping_required = required != NULL;
    *opts = NULL;
    if (mapping_required && is_null(n)) {
        char full[128];
        join(full, sizeof full, path, required);
        return fail(c, DS_EINVAL, n, full, NAN, "missing required field '%s' (the value is empty), e.g. %s", required,
                    example);
    }
    if (!mapping_required && is_null(n)) {
        return fail(c, DS_EINVAL, n, path, NAN, "the value is empty: give true, false or a mapping of options");
    }
    if (n->type == YAML_SCALAR_NODE && !mapping_required) {
        if (!parse_bool(scalar(n), on)) {
            return fail(c, DS_EINVAL, n, path, NAN, "'%s' is not true/false nor a mapping of options", scalar(n));
        }
        return DS_OK;
    }
    if (n->type != YAML_MAPPING_NODE) {
        return fail(c, DS_EINVAL, n, path, NAN, "expected a mapping of options%s, got %s",
                    mapping_required ? " (load_case: NAME, ...)" : " or true/false", type_name(n));
    }
    *on = 1;
    *opts = n;
    return DS_OK;
}

/* load_case key naming an existing case of the wanted kind. */
static ds_status get_case_ref(const pctx *c, const yaml_node_t *m, const char *path, const ds_study *s, int kind,
                              char out[DS_STUDY_NAME_MAX])
{
    const yaml_node_t *where = NULL;
    ds_status st = get_string(c, m, path, "load_case", 1, out, DS_STUDY_NAME_MAX, &where);
    if (st != DS_OK) {
        return st;
    }
    char full[128];
    join(full, sizeof full, path, "load_case");
    const ds_study_case *lc = ds_study_find_case(s, out);
    if (lc == NULL) {
        const char *names[DS_STUDY_MAX_CASES];
        for (size_t i = 0; i < s->n_cases; i++) {
            names[i] = s->cases[i].name;
        }
        if (s->n_cases == 0) {
            return fail(c, DS_EINVAL, where, full, NAN, "no load case '%s': the study has no load_cases", out);
        }
        char tail[440];
        hint(tail, sizeof tail, out, names, s->n_cases, "load cases here");
        return fail(c, DS_EINVAL, where, full, NAN, "no load case '%s'%s", out, tail);
    }
    if (kind >= 0 && (int)lc->road.kind != kind) {
        return fail(c, DS_EINVAL, where, full, NAN, "load case '%s' is not a %s", out,
                    kind == DS_ROAD_STEP ? "step" : "sweep");
    }
    return DS_OK;
}

static ds_status get_damper_ref(const pctx *c, const yaml_node_t *m, const char *path, const ds_study *s,
                                char out[DS_STUDY_NAME_MAX])
{
    const yaml_node_t *where = NULL;
    snprintf(out, DS_STUDY_NAME_MAX, "%s", s->dampers[0].name);
    ds_status st = get_string(c, m, path, "damper", 0, out, DS_STUDY_NAME_MAX, &where);
    if (st == DS_OK && ds_study_find_damper(s, out) == NULL) {
        const char *names[DS_STUDY_MAX_DAMPERS];
        for (size_t i = 0; i < s->n_dampers; i++) {
            names[i] = s->dampers[i].name;
        }
        char full[128];
        join(full, sizeof full, path, "damper");
        char tail[440];
        hint(tail, sizeof tail, out, names, s->n_dampers, "dampers here");
        return fail(c, DS_EINVAL, where, full, NAN, "no damper '%s'%s", out, tail);
    }
    return st;
}

static ds_status get_levels(const pctx *c, const yaml_node_t *m, const char *path, const char *key, bound b,
                            const char *unit, double out[2])
{
    char full[128];
    join(full, sizeof full, path, key);
    yaml_node_t *v = map_find(c, m, key);
    if (v == NULL) {
        return fail(c, DS_EINVAL, m, full, NAN, "missing required field '%s': [low, high] levels in %s", key, unit);
    }
    size_t k;
    ds_status st = get_list(c, v, full, 2, 2, out, &k);
    if (st != DS_OK) {
        return st;
    }
    for (size_t i = 0; i < 2; i++) {
        if ((b == POSITIVE && !(out[i] > 0)) || (b == NONNEG && !(out[i] >= 0))) {
            char item[140];
            snprintf(item, sizeof item, "%s[%zu]", full, i);
            return fail(c, DS_EINVAL, v, item, out[i], "= %g %s: must be %s", out[i], unit,
                        b == POSITIVE ? "> 0" : ">= 0");
        }
    }
    if (!(out[0] < out[1])) {
        return fail(c, DS_EINVAL, v, full, out[0], "levels [%g, %g] %s: low must be below high", out[0], out[1], unit);
    }
    return DS_OK;
}

static ds_status get_count(const pctx *c, const yaml_node_t *m, const char *path, const char *key, size_t lo, size_t hi,
                           size_t *out)
{
    double x;
    int given = 0;
    ds_status st = get_number(c, m, path, key, 0, ANY, "points", &x, &given);
    if (st != DS_OK || !given) {
        return st;
    }
    if (!(x == floor(x) && x >= (double)lo && x <= (double)hi)) {
        char full[128];
        join(full, sizeof full, path, key);
        return fail(c, DS_EINVAL, map_find(c, m, key), full, x, "= %g: must be a whole number from %zu to %zu", x, lo,
                    hi);
    }
    *out = (size_t)x;
    return DS_OK;
}

static const char *param_unit(const char *name)
{
    return strcmp(name, "cs") == 0 ? "N s/m" : ds_vehicle_param_unit(name);
}

/* `compare: {load_case: NAME, dampers: [a, b], response: [metric, ...]}`: the metric names are checked
 * against the model and the load case here (metrics.h), so a bad one is reported with its path. */
static ds_status parse_compare(const pctx *c, const yaml_node_t *v, ds_study *s)
{
    static const char *const ck[] = {"load_case", "dampers", "response"};
    ds_study_analyses *a = &s->analyses;
    const yaml_node_t *o = NULL;
    ds_status st =
        analysis_switch(c, v, "analyses.compare", &a->compare, &o, "load_case", "`compare: {load_case: NAME}`");
    if (st == DS_OK) {
        st = check_keys(c, o, "analyses.compare", ck, 3);
    }
    if (st == DS_OK) {
        st = get_case_ref(c, o, "analyses.compare", s, -1, a->compare_case);
    }
    yaml_node_t *d = st == DS_OK ? map_find(c, o, "dampers") : NULL;
    if (d != NULL) {
        st = get_names(c, d, "analyses.compare.dampers", DS_STUDY_MAX_DAMPERS, DS_STUDY_NAME_MAX,
                       &a->compare_dampers[0][0], &a->n_compare);
        for (size_t i = 0; st == DS_OK && i < a->n_compare; i++) {
            if (ds_study_find_damper(s, a->compare_dampers[i]) == NULL) {
                char item[64];
                snprintf(item, sizeof item, "analyses.compare.dampers[%zu]", i);
                const char *names[DS_STUDY_MAX_DAMPERS];
                for (size_t k = 0; k < s->n_dampers; k++) {
                    names[k] = s->dampers[k].name;
                }
                char tail[440];
                hint(tail, sizeof tail, a->compare_dampers[i], names, s->n_dampers, "dampers here");
                st = fail(c, DS_EINVAL, d, item, NAN, "no damper '%s'%s", a->compare_dampers[i], tail);
            }
        }
    }
    size_t n_compared = a->n_compare ? a->n_compare : s->n_dampers;
    if (st == DS_OK && n_compared < 2) {
        st = fail(c, DS_EINVAL, o, "analyses.compare.dampers", (double)n_compared,
                  "a comparison needs at least 2 dampers, the study gives %zu", n_compared);
    }
    yaml_node_t *r = st == DS_OK ? map_find(c, o, "response") : NULL;
    if (r != NULL) {
        st = get_names(c, r, "analyses.compare.response", DS_STUDY_MAX_RESPONSES, DS_STUDY_METRIC_MAX,
                       &a->responses[0][0], &a->n_responses);
        ds_model model;
        ds_error e;
        if (st == DS_OK && ds_model_build(&model, &s->vehicle, &e) != DS_OK) {
            st = fail(c, DS_EINVAL, r, "vehicle", NAN, "%s", e.msg);
        }
        const ds_study_case *lc = ds_study_find_case(s, a->compare_case);
        for (size_t i = 0; st == DS_OK && i < a->n_responses; i++) {
            ds_metric m;
            if (ds_metric_parse(a->responses[i], &model, &lc->road, &m, &e) != DS_OK) {
                char item[64];
                snprintf(item, sizeof item, "analyses.compare.response[%zu]", i);
                st = fail(c, DS_EINVAL, node_at(c, r->data.sequence.items.start[i]), item, NAN, "%s", e.msg);
            }
        }
    }
    return st;
}

/* ---- design (the words of `dampspec design`; design.h, metric.h) --------------------------------- */

/* A list of strings (1..n_max, each shorter than cap) into out (n_max x cap). */
static ds_status get_texts(const pctx *c, const yaml_node_t *n, const char *path, size_t n_max, size_t cap, char *out,
                           size_t *count)
{
    if (n->type != YAML_SEQUENCE_NODE) {
        return fail(c, DS_EINVAL, n, path, NAN, "expected a list like ['a', 'b'], got %s", type_name(n));
    }
    size_t k = (size_t)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (k < 1 || k > n_max) {
        return fail(c, DS_EINVAL, n, path, (double)k, "list of %zu items: must have 1 to %zu", k, n_max);
    }
    for (size_t i = 0; i < k; i++) {
        yaml_node_t *x = node_at(c, n->data.sequence.items.start[i]);
        char item[140];
        snprintf(item, sizeof item, "%s[%zu]", path, i);
        if (x->type != YAML_SCALAR_NODE || scalar(x)[0] == '\0' || strlen(scalar(x)) >= cap) {
            return fail(c, DS_EINVAL, x, item, NAN, "expected a text of 1 to %zu characters", cap - 1);
        }
        snprintf(out + i * cap, cap, "%s", scalar(x));
    }
    *count = k;
    return DS_OK;
}

/* The design's problem context for checking its words: the study car, the base damper, the load cases. */
static ds_status design_context(const ds_study *s, const ds_study_analyses *a, ds_model *model, const char *names[],
                                ds_road roads[], ds_metric_context *ctx, ds_error *err)
{
    ds_status st = ds_model_build(model, &s->vehicle, err);
    if (st != DS_OK) {
        return st;
    }
    size_t n = 0;
    for (size_t i = 0; i < s->n_cases; i++) {
        int used = a->n_design_loads == 0;
        for (size_t j = 0; j < a->n_design_loads; j++) {
            used |= strcmp(a->design_loads[j], s->cases[i].name) == 0;
        }
        if (used && n < 8) {
            names[n] = s->cases[i].name;
            roads[n++] = s->cases[i].road;
        }
    }
    const ds_study_damper *b = ds_study_find_damper(s, a->design_base);
    ds_metric_context cx = {model, b ? &b->damper : NULL, names, roads, n, 1, 1};
    *ctx = cx;
    return DS_OK;
}

static ds_status parse_design(const pctx *c, const yaml_node_t *v, ds_study *s)
{
    static const char *const dk[] = {"base", "free", "targets", "minimize", "maximize", "pareto", "points",
                                     "load_cases", "spec_velocities", "seed", "budget"};
    ds_study_analyses *a = &s->analyses;
    ds_status st = need_mapping(c, v, "analyses.design");
    if (st == DS_OK) {
        st = check_keys(c, v, "analyses.design", dk, sizeof dk / sizeof dk[0]);
    }
    if (st != DS_OK) {
        return st;
    }
    a->design = 1;
    a->design_points = 10;
    a->design_seed = 1;
    a->design_budget = 600;
    /* base */
    snprintf(a->design_base, sizeof a->design_base, "%s", s->dampers[0].name);
    const yaml_node_t *where = NULL;
    st = get_string(c, v, "analyses.design", "base", 0, a->design_base, sizeof a->design_base, &where);
    if (st == DS_OK && ds_study_find_damper(s, a->design_base) == NULL) {
        return fail(c, DS_EINVAL, where, "analyses.design.base", NAN, "no damper '%s' in dampers", a->design_base);
    }
    yaml_node_t *x;
    if (st == DS_OK && (x = map_find(c, v, "load_cases")) != NULL) {
        st = get_names(c, x, "analyses.design.load_cases", 8, DS_STUDY_NAME_MAX, &a->design_loads[0][0],
                       &a->n_design_loads);
        for (size_t i = 0; st == DS_OK && i < a->n_design_loads; i++) {
            if (ds_study_find_case(s, a->design_loads[i]) == NULL) {
                st = fail(c, DS_EINVAL, x, "analyses.design.load_cases", NAN, "no load case '%s'", a->design_loads[i]);
            }
        }
    }
    if (st != DS_OK) {
        return st;
    }
    ds_model model;
    const char *names[8];
    ds_road roads[8];
    ds_metric_context ctx;
    ds_error inner;
    ds_error_clear(&inner);
    if (design_context(s, a, &model, names, roads, &ctx, &inner) != DS_OK) {
        return relay(c, v, "analyses.design", inner.code);
    }
    x = map_find(c, v, "free");
    if (x == NULL) {
        return fail(c, DS_EINVAL, v, "analyses.design.free", NAN,
                    "missing required field 'free': a list of NAME=LO:HI (e.g. [cs=500:8000])");
    }
    st = get_texts(c, x, "analyses.design.free", 10, 64, &a->design_free[0][0], &a->n_design_free);
    for (size_t i = 0; st == DS_OK && i < a->n_design_free; i++) {
        ds_doe_factor f;
        ds_error e;
        ds_error_clear(&e);
        if (ds_design_free_parse(a->design_free[i], s->vehicle.kind, &f, &e) != DS_OK) {
            char item[140];
            snprintf(item, sizeof item, "analyses.design.free[%zu]", i);
            st = fail(c, DS_EINVAL, node_at(c, x->data.sequence.items.start[i]), item, NAN, "%s", e.msg);
        }
    }
    if (st == DS_OK && (x = map_find(c, v, "targets")) != NULL) {
        st = get_texts(c, x, "analyses.design.targets", 32, 160, &a->design_targets[0][0], &a->n_design_targets);
        for (size_t i = 0; st == DS_OK && i < a->n_design_targets; i++) {
            ds_design_target t;
            ds_error e;
            ds_error_clear(&e);
            if (ds_design_target_parse("target", a->design_targets[i], &ctx, &t, &e) != DS_OK) {
                char item[140];
                snprintf(item, sizeof item, "analyses.design.targets[%zu]", i);
                st = fail(c, DS_EINVAL, node_at(c, x->data.sequence.items.start[i]), item, NAN, "%s", e.msg);
            }
        }
    }
    static const char *const goals[3] = {"minimize", "maximize", "pareto"};
    for (int g = 0; st == DS_OK && g < 3; g++) {
        if ((x = map_find(c, v, goals[g])) == NULL) {
            continue;
        }
        char path[64];
        snprintf(path, sizeof path, "analyses.design.%s", goals[g]);
        if (a->design_goal != 0) {
            return fail(c, DS_EINVAL, x, path, NAN, "give one objective: minimize, maximize or pareto");
        }
        a->design_goal = g + 1;
        size_t k = 1;
        if (g == 2) {
            st = get_texts(c, x, path, 2, sizeof a->design_objective[0], &a->design_objective[0][0], &k);
            if (st == DS_OK && k != 2) {
                st = fail(c, DS_EINVAL, x, path, NAN, "expected two metrics [M1, M2]");
            }
        } else if (x->type != YAML_SCALAR_NODE || strlen(scalar(x)) >= sizeof a->design_objective[0]) {
            st = fail(c, DS_EINVAL, x, path, NAN, "expected a metric name");
        } else {
            snprintf(a->design_objective[0], sizeof a->design_objective[0], "%s", scalar(x));
        }
        for (size_t i = 0; st == DS_OK && i < k; i++) {
            ds_design_metric m;
            ds_error e;
            ds_error_clear(&e);
            if (ds_metric_grammar_parse(a->design_objective[i], &ctx, &m, &e) != DS_OK) {
                st = fail(c, DS_EINVAL, x, path, NAN, "%s", e.msg);
            }
        }
    }
    if (st == DS_OK && a->n_design_targets == 0 && a->design_goal == 0) {
        st = fail(c, DS_EINVAL, v, "analyses.design.targets", NAN,
                  "a design needs targets ['METRIC OP VALUE', ...] or an objective");
    }
    if (st == DS_OK) {
        st = get_count(c, v, "analyses.design", "points", 2, 64, &a->design_points);
    }
    if (st == DS_OK) {
        st = get_count(c, v, "analyses.design", "budget", 10, 100000000, &a->design_budget);
    }
    if (st == DS_OK) {
        size_t seed = 1;
        st = get_count(c, v, "analyses.design", "seed", 0, 4000000000u, &seed);
        a->design_seed = (unsigned long)seed;
    }
    if (st == DS_OK && (x = map_find(c, v, "spec_velocities")) != NULL) {
        st = get_list(c, x, "analyses.design.spec_velocities", 1, 32, a->design_spec, &a->n_design_spec);
        for (size_t i = 0; st == DS_OK && i < a->n_design_spec; i++) {
            if (!(a->design_spec[i] > 0.0) || (i > 0 && !(a->design_spec[i] > a->design_spec[i - 1]))) {
                st = fail(c, DS_EINVAL, x, "analyses.design.spec_velocities", a->design_spec[i],
                          "= %g m/s: the list must be > 0 and increasing", a->design_spec[i]);
            }
        }
    }
    return st;
}

static ds_status parse_analyses(const pctx *c, const yaml_node_t *n, ds_study *s)
{
    static const char *const keys[] = {"modes", "frf", "step", "sweep", "compare", "doe", "match", "vary", "design"};
    ds_status st = need_mapping(c, n, "analyses");
    if (st == DS_OK) {
        st = check_keys(c, n, "analyses", keys, sizeof keys / sizeof keys[0]);
    }
    if (st != DS_OK) {
        return st;
    }
    ds_study_analyses *a = &s->analyses;
    const yaml_node_t *o = NULL;
    yaml_node_t *v;
    if ((v = map_find(c, n, "modes")) != NULL) {
        st = analysis_switch(c, v, "analyses.modes", &a->modes, &o, NULL, NULL);
        if (st == DS_OK && o != NULL) {
            st = check_keys(c, o, "analyses.modes", keys, 0);
        }
        if (st != DS_OK) {
            return st;
        }
    }
    if ((v = map_find(c, n, "frf")) != NULL) {
        static const char *const fk[] = {"fmin", "fmax", "points", "phase"};
        st = analysis_switch(c, v, "analyses.frf", &a->frf, &o, NULL, NULL);
        if (st == DS_OK && o != NULL) {
            st = check_keys(c, o, "analyses.frf", fk, 4);
            char phase[16] = "in";
            const yaml_node_t *where = NULL;
            if (st == DS_OK) {
                st = get_string(c, o, "analyses.frf", "phase", 0, phase, sizeof phase, &where);
            }
            if (st == DS_OK) {
                if (strcmp(phase, "in") == 0 || strcmp(phase, "anti") == 0) {
                    a->frf_anti = strcmp(phase, "anti") == 0;
                } else {
                    st = fail(c, DS_EINVAL, where, "analyses.frf.phase", NAN,
                              "'%s' is not a phase (accepted: in, anti)", phase);
                }
            }
            if (st == DS_OK) {
                st = get_number(c, o, "analyses.frf", "fmin", 0, POSITIVE, "Hz", &a->frf_fmin_hz, NULL);
            }
            if (st == DS_OK) {
                st = get_number(c, o, "analyses.frf", "fmax", 0, POSITIVE, "Hz", &a->frf_fmax_hz, NULL);
            }
            if (st == DS_OK) {
                st = get_count(c, o, "analyses.frf", "points", 2, 100000, &a->frf_points);
            }
            if (st == DS_OK && !(a->frf_fmin_hz < a->frf_fmax_hz)) {
                st = fail(c, DS_EINVAL, o, "analyses.frf.fmax", a->frf_fmax_hz, "= %g Hz: must be above fmin = %g Hz",
                          a->frf_fmax_hz, a->frf_fmin_hz);
            }
        }
        if (st != DS_OK) {
            return st;
        }
    }
    if ((v = map_find(c, n, "step")) != NULL) {
        static const char *const sk[] = {"load_case"};
        st = analysis_switch(c, v, "analyses.step", &a->step, &o, "load_case",
                             "`step: {load_case: NAME}` naming a step load case");
        if (st == DS_OK) {
            st = check_keys(c, o, "analyses.step", sk, 1);
        }
        if (st == DS_OK) {
            st = get_case_ref(c, o, "analyses.step", s, DS_ROAD_STEP, a->step_case);
        }
        if (st != DS_OK) {
            return st;
        }
    }
    if ((v = map_find(c, n, "sweep")) != NULL) {
        static const char *const wk[] = {"load_case", "bands", "estimator", "nfft"};
        st = analysis_switch(c, v, "analyses.sweep", &a->sweep, &o, "load_case",
                             "`sweep: {load_case: NAME}` naming a sweep load case");
        if (st == DS_OK) {
            st = check_keys(c, o, "analyses.sweep", wk, 4);
        }
        char est[16] = "sweep";
        const yaml_node_t *where = NULL;
        if (st == DS_OK) {
            st = get_string(c, o, "analyses.sweep", "estimator", 0, est, sizeof est, &where);
        }
        if (st == DS_OK) {
            if (strcmp(est, "sweep") == 0 || strcmp(est, "welch") == 0) {
                a->sweep_welch = strcmp(est, "welch") == 0;
            } else {
                st = fail(c, DS_EINVAL, where, "analyses.sweep.estimator", NAN,
                          "'%s' is not an estimator (accepted: sweep, welch)", est);
            }
        }
        if (st == DS_OK) {
            st = get_count(c, o, "analyses.sweep", "nfft", 2, (size_t)1 << 26, &a->sweep_nfft);
        }
        if (st == DS_OK && a->sweep_nfft != 0 && (a->sweep_nfft & (a->sweep_nfft - 1)) != 0) {
            st = fail(c, DS_EINVAL, map_find(c, o, "nfft"), "analyses.sweep.nfft", (double)a->sweep_nfft,
                      "= %zu: must be a power of two", a->sweep_nfft);
        }
        if (st == DS_OK) {
            st = get_case_ref(c, o, "analyses.sweep", s, DS_ROAD_SWEEP, a->sweep_case);
        }
        yaml_node_t *b = o != NULL ? map_find(c, o, "bands") : NULL;
        if (st == DS_OK && b != NULL) {
            size_t k = 0;
            st = get_list(c, b, "analyses.sweep.bands", 2, DS_STUDY_MAX_BANDS + 1, a->bands, &k);
            for (size_t i = 0; st == DS_OK && i < k; i++) {
                if (!(a->bands[i] >= 0) || (i > 0 && !(a->bands[i] > a->bands[i - 1]))) {
                    char item[64];
                    snprintf(item, sizeof item, "analyses.sweep.bands[%zu]", i);
                    st = fail(c, DS_EINVAL, b, item, a->bands[i],
                              "= %g Hz: band edges must be >= 0 and strictly increasing", a->bands[i]);
                }
            }
            a->n_bands = k - 1;
        }
        if (st != DS_OK) {
            return st;
        }
    }
    if ((v = map_find(c, n, "compare")) != NULL) {
        st = parse_compare(c, v, s);
        if (st != DS_OK) {
            return st;
        }
    }
    if ((v = map_find(c, n, "doe")) != NULL) {
        static const char *const dk[] = {"load_case", "ls", "hs", "knee", "center"};
        st = analysis_switch(c, v, "analyses.doe", &a->doe, &o, "load_case",
                             "`doe: {load_case: NAME, ls: [LO, HI], hs: [LO, HI], knee: [LO, HI]}`");
        if (st == DS_OK) {
            st = check_keys(c, o, "analyses.doe", dk, 5);
        }
        if (st == DS_OK) {
            st = get_bool(c, o, "analyses.doe", "center", &a->doe_center);
        }
        if (st == DS_OK) {
            st = get_case_ref(c, o, "analyses.doe", s, -1, a->doe_case);
        }
        if (st == DS_OK) {
            st = get_levels(c, o, "analyses.doe", "ls", NONNEG, "N s/m", a->doe_ls);
        }
        if (st == DS_OK) {
            st = get_levels(c, o, "analyses.doe", "hs", NONNEG, "N s/m", a->doe_hs);
        }
        if (st == DS_OK) {
            st = get_levels(c, o, "analyses.doe", "knee", POSITIVE, "m/s", a->doe_knee);
        }
        if (st != DS_OK) {
            return st;
        }
    }
    if ((v = map_find(c, n, "match")) != NULL) {
        static const char *const mk[] = {"damper", "mass-ratio", "method"};
        st = analysis_switch(c, v, "analyses.match", &a->match, &o, NULL, NULL);
        if (st == DS_OK && o != NULL) {
            st = check_keys(c, o, "analyses.match", mk, 3);
        }
        if (st == DS_OK && a->match) {
            st = o ? get_damper_ref(c, o, "analyses.match", s, a->match_damper) : DS_OK;
            if (o == NULL) {
                snprintf(a->match_damper, sizeof a->match_damper, "%s", s->dampers[0].name);
            }
        }
        char method[16] = "2dof";
        const yaml_node_t *where = NULL;
        if (st == DS_OK && o != NULL) {
            st = get_string(c, o, "analyses.match", "method", 0, method, sizeof method, &where);
        }
        if (st == DS_OK) {
            if (strcmp(method, "1dof") == 0 || strcmp(method, "2dof") == 0) {
                a->match_1dof = strcmp(method, "1dof") == 0;
            } else {
                st = fail(c, DS_EINVAL, where, "analyses.match.method", NAN,
                          "'%s' is not a matching method (accepted: 1dof, 2dof)", method);
            }
        }
        /* `mass-ratio: R` or a list of ratios, as the CLI's --mass-ratio. */
        yaml_node_t *r = o != NULL ? map_find(c, o, "mass-ratio") : NULL;
        if (st == DS_OK && r != NULL) {
            if (r->type == YAML_SCALAR_NODE) {
                a->n_ratios = 1;
                st = node_number(c, r, "analyses.match.mass-ratio", &a->ratios[0]);
            } else {
                st = get_list(c, r, "analyses.match.mass-ratio", 1, DS_STUDY_MAX_RATIOS, a->ratios, &a->n_ratios);
            }
            for (size_t i = 0; st == DS_OK && i < a->n_ratios; i++) {
                if (!(a->ratios[i] > 0)) {
                    char item[64];
                    snprintf(item, sizeof item, "analyses.match.mass-ratio[%zu]", i);
                    st = fail(c, DS_EINVAL, r, item, a->ratios[i], "= %g: a mass ratio must be > 0", a->ratios[i]);
                }
            }
        }
        if (st != DS_OK) {
            return st;
        }
    }
    if ((v = map_find(c, n, "vary")) != NULL) {
        static const char *const vk[] = {"param", "from", "to", "points", "damper", "spacing", "keep-body"};
        st = analysis_switch(c, v, "analyses.vary", &a->vary, &o, "param", "`vary: {param: ms, from: 300, to: 600}`");
        if (st == DS_OK) {
            st = check_keys(c, o, "analyses.vary", vk, 7);
        }
        const yaml_node_t *where = NULL;
        char ptext[96] = "";
        if (st == DS_OK) {
            st = get_string(c, o, "analyses.vary", "param", 1, ptext, sizeof ptext, &where);
        }
        /* `param: ms=300:600:13` is the CLI's --param; then from/to/points must not be given too. */
        int inline_range = strchr(ptext, '=') != NULL;
        if (st == DS_OK && inline_range) {
            ds_vary_spec vs;
            ds_error e;
            memset(&vs, 0, sizeof vs);
            if (map_find(c, o, "from") || map_find(c, o, "to") || map_find(c, o, "points")) {
                st = fail(c, DS_EINVAL, where, "analyses.vary.param", NAN,
                          "give the range either in param (NAME=FROM:TO[:POINTS]) or as from/to/points, not both");
            } else if (ds_vary_parse(ptext, &vs, &e) != DS_OK) {
                st = fail(c, DS_EINVAL, where, "analyses.vary.param", NAN, "%s", e.msg);
            } else {
                snprintf(a->vary_param, sizeof a->vary_param, "%s", vs.param);
                a->vary_from = vs.from;
                a->vary_to = vs.to;
                a->vary_points = vs.points;
            }
        } else if (st == DS_OK) {
            snprintf(a->vary_param, sizeof a->vary_param, "%s", ptext);
        }
        if (st == DS_OK) {
            st = get_bool(c, o, "analyses.vary", "keep-body", &a->vary_keep_body);
        }
        char spacing[16] = "linear";
        const yaml_node_t *sw = NULL;
        if (st == DS_OK) {
            st = get_string(c, o, "analyses.vary", "spacing", 0, spacing, sizeof spacing, &sw);
        }
        if (st == DS_OK) {
            if (strcmp(spacing, "linear") == 0 || strcmp(spacing, "log") == 0) {
                a->vary_log = strcmp(spacing, "log") == 0;
            } else {
                st = fail(c, DS_EINVAL, sw, "analyses.vary.spacing", NAN,
                          "'%s' is not a spacing (accepted: linear, log)", spacing);
            }
        }
        if (st == DS_OK) {
            const char *names[66];
            size_t np = ds_vehicle_param_names(s->vehicle.kind, names, 64);
            np = np < 64 ? np : 64; /* the model's count, not what fits */
            names[np++] = "cs";    /* the linear damping at every mount (vary.h) */
            names[np++] = "ratio"; /* sprung mass / the study car's, as the CLI's --param ratio=... */
            int known = 0;
            for (size_t i = 0; i < np; i++) {
                known |= strcmp(names[i], a->vary_param) == 0;
            }
            if (!known) {
                char tail[440];
                hint(tail, sizeof tail, a->vary_param, names, np, "accepted");
                st = fail(c, DS_EINVAL, where, "analyses.vary.param", NAN, "'%s' is not a parameter of %s%s",
                          a->vary_param, ds_model_kind_name(s->vehicle.kind), tail);
            }
        }
        if (st == DS_OK && !inline_range) {
            st = get_number(c, o, "analyses.vary", "from", 1, POSITIVE, param_unit(a->vary_param), &a->vary_from, NULL);
        }
        if (st == DS_OK && !inline_range) {
            st = get_number(c, o, "analyses.vary", "to", 1, POSITIVE, param_unit(a->vary_param), &a->vary_to, NULL);
        }
        if (st == DS_OK && !(a->vary_from < a->vary_to)) {
            st = fail(c, DS_EINVAL, map_find(c, o, "to"), "analyses.vary.to", a->vary_to,
                      "= %g: must be above from = %g", a->vary_to, a->vary_from);
        }
        if (st == DS_OK && !inline_range) {
            st = get_count(c, o, "analyses.vary", "points", 2, 10000, &a->vary_points);
        }
        if (st == DS_OK) {
            st = get_damper_ref(c, o, "analyses.vary", s, a->vary_damper);
        }
        if (st != DS_OK) {
            return st;
        }
    }
    if ((v = map_find(c, n, "design")) != NULL) {
        st = parse_design(c, v, s);
        if (st != DS_OK) {
            return st;
        }
    }
    return DS_OK;
}

/* ---- output --------------------------------------------------------------------------------------- */

static ds_status parse_output(const pctx *c, const yaml_node_t *n, ds_study *s)
{
    static const char *const keys[] = {"folder", "formats", "histories"};
    static const char *const formats[] = {"png", "svg", "csv"};
    ds_status st = need_mapping(c, n, "output");
    if (st == DS_OK) {
        st = check_keys(c, n, "output", keys, 3);
    }
    if (st == DS_OK) {
        st = get_bool(c, n, "output", "histories", &s->output_histories);
    }
    if (st == DS_OK) {
        st = get_string(c, n, "output", "folder", 0, s->output_folder, sizeof s->output_folder, NULL);
    }
    if (st == DS_OK && s->output_folder[0] == '\0') {
        st = fail(c, DS_EINVAL, map_find(c, n, "folder"), "output.folder", NAN, "must not be empty");
    }
    yaml_node_t *f = map_find(c, n, "formats");
    if (st != DS_OK || f == NULL) {
        return st;
    }
    if (f->type != YAML_SEQUENCE_NODE) {
        return fail(c, DS_EINVAL, f, "output.formats", NAN, "expected a list like [png, svg, csv], got %s",
                    type_name(f));
    }
    s->output_formats = 0;
    for (yaml_node_item_t *it = f->data.sequence.items.start; it < f->data.sequence.items.top; it++) {
        yaml_node_t *x = node_at(c, *it);
        char item[64];
        snprintf(item, sizeof item, "output.formats[%zu]", (size_t)(it - f->data.sequence.items.start));
        size_t i = 0;
        while (x->type == YAML_SCALAR_NODE && i < 3 && strcmp(scalar(x), formats[i]) != 0) {
            i++;
        }
        if (x->type != YAML_SCALAR_NODE || i == 3) {
            const char *word = x->type == YAML_SCALAR_NODE ? scalar(x) : "?";
            char tail[200];
            hint(tail, sizeof tail, word, formats, 3, "accepted");
            return fail(c, DS_EINVAL, x, item, NAN,
                        "'%s' is not an output format%s; results.json and report.html are always written", word, tail);
        }
        s->output_formats |= 1u << i;
    }
    return DS_OK;
}

/* ---- top level ------------------------------------------------------------------------------------ */

static void defaults(ds_study *s)
{
    snprintf(s->title, sizeof s->title, "dampspec study");
    ds_vehicle_default(&s->vehicle, DS_MODEL_QUARTER2);
    s->analyses.frf_fmin_hz = 0.1;
    s->analyses.frf_fmax_hz = 20;
    s->analyses.frf_points = 300;
    static const double bands[] = {0, 1, 3, 8, 15};
    memcpy(s->analyses.bands, bands, sizeof bands);
    s->analyses.n_bands = 4;
    static const double ratios[] = {0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3};
    memcpy(s->analyses.ratios, ratios, sizeof ratios);
    s->analyses.n_ratios = 7;
    s->analyses.vary_points = 21;
    snprintf(s->output_folder, sizeof s->output_folder, "dampspec-out");
    s->output_formats = DS_STUDY_OUT_PNG | DS_STUDY_OUT_CSV; /* SVG when asked: 8 MB on the default study */
}

static ds_status parse_root(const pctx *c, const yaml_node_t *root, ds_study *s)
{
    static const char *const keys[] = {"title",      "description", "vehicle", "dampers",
                                       "load_cases", "analyses",    "output",  "max-memory"};
    if (root == NULL) {
        return fail(c, DS_EINVAL, NULL, "", NAN, "the study is empty: it needs at least vehicle, dampers, analyses");
    }
    ds_status st = need_mapping(c, root, "");
    if (st == DS_OK) {
        st = check_keys(c, root, "", keys, sizeof keys / sizeof keys[0]);
    }
    if (st == DS_OK) {
        st = get_string(c, root, "", "title", 0, s->title, sizeof s->title, NULL);
    }
    if (st == DS_OK) {
        st = get_string(c, root, "", "description", 0, s->description, sizeof s->description, NULL);
    }
    if (st == DS_OK) {
        st = get_number(c, root, "", "max-memory", 0, POSITIVE, "bytes", &s->max_memory, NULL);
    }
    static const char *const required[] = {"vehicle", "dampers", "analyses"};
    for (size_t i = 0; st == DS_OK && i < 3; i++) {
        if (map_find(c, root, required[i]) == NULL) {
            st = fail(c, DS_EINVAL, root, required[i], NAN, "missing required field '%s'", required[i]);
        }
    }
    if (st == DS_OK) {
        st = parse_vehicle(c, map_find(c, root, "vehicle"), &s->vehicle);
    }
    if (st == DS_OK) {
        st = parse_dampers(c, map_find(c, root, "dampers"), s);
    }
    yaml_node_t *lc = map_find(c, root, "load_cases");
    if (st == DS_OK && lc != NULL) {
        st = parse_cases(c, lc, s);
    }
    if (st == DS_OK) {
        st = parse_analyses(c, map_find(c, root, "analyses"), s);
    }
    yaml_node_t *out = map_find(c, root, "output");
    if (st == DS_OK && out != NULL) {
        st = parse_output(c, out, s);
    }
    for (size_t i = 0; st == DS_OK && i < s->n_cases; i++) {
        s->cases[i].sim.max_bytes = s->max_memory; /* one budget for every run of the study */
    }
    return st;
}

ds_study *ds_study_parse(const char *text, size_t len, const char *file, const char *base_dir, ds_error *err)
{
    if (file == NULL) {
        file = "study";
    }
    if (text == NULL) {
        ds_error_set(err, DS_EINVAL, "study", NAN, "%s: no study text given", file);
        return NULL;
    }
    if (ds_text_check(text, len, file, err) != DS_OK) {
        return NULL; /* the limits every text input shares (text_input.h) */
    }
    ds_study *s = calloc(1, sizeof *s);
    if (s == NULL) {
        ds_error_set(err, DS_ENOMEM, "study", NAN, "%s: out of memory for the study", file);
        return NULL;
    }
    defaults(s);
    snprintf(s->source, sizeof s->source, "%s", file);
    yaml_parser_t parser;
    yaml_document_t doc;
    if (!yaml_parser_initialize(&parser)) {
        free(s);
        ds_error_set(err, DS_ENOMEM, "study", NAN, "%s: out of memory for the YAML parser", file);
        return NULL;
    }
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
    if (!yaml_parser_load(&parser, &doc)) {
        /* The machine's memory, not the file's syntax: libyaml 0.2.5 marks some failed allocations of its
         * composer with no error at all, while every syntax error names its kind and problem. */
        if (parser.error == YAML_MEMORY_ERROR || parser.error == YAML_NO_ERROR) {
            yaml_parser_delete(&parser);
            free(s);
            ds_error_set(err, DS_ENOMEM, NULL, NAN, "%s: out of memory parsing the study", file);
            return NULL;
        }
        /* libyaml marks are 0-based; editors count from 1. */
        ds_error_set(err, DS_EPARSE, "study", NAN, "%s:%zu:%zu: YAML syntax error: %s%s%s", file,
                     (size_t)parser.problem_mark.line + 1, (size_t)parser.problem_mark.column + 1,
                     parser.problem ? parser.problem : "malformed YAML", parser.context ? " " : "",
                     parser.context ? parser.context : "");
        yaml_parser_delete(&parser);
        free(s);
        return NULL;
    }
    pctx c = {&doc, file, base_dir, err};
    ds_status st = parse_root(&c, yaml_document_get_root_node(&doc), s);
    yaml_document_delete(&doc);
    yaml_parser_delete(&parser);
    if (st != DS_OK) {
        ds_study_free(s);
        return NULL;
    }
    return s;
}

ds_study *ds_study_load(const char *path, ds_error *err)
{
    /* Read whole under the shared text-input limits (text_input.h), so a huge or endless file is refused
     * by its size or first long line, before libyaml sees it. */
    char *buf = NULL;
    size_t len = 0;
    ds_status rs = ds_text_read_file(path, &buf, &len, err);
    if (rs != DS_OK) {
        if (err != NULL && strncmp(err->msg, "cannot open '", 13) == 0) {
            char rest[sizeof err->msg];
            snprintf(rest, sizeof rest, "%s", err->msg + 12);
            ds_error_set(err, rs, "study", NAN, "cannot open study file %s", rest);
        } else {
            ds_error_prefix(err, "study file");
        }
        return NULL;
    }
    char dir[DS_STUDY_TEXT_MAX];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash != NULL) {
        *slash = '\0';
        if (dir[0] == '\0') {
            snprintf(dir, sizeof dir, "/");
        }
    } else {
        snprintf(dir, sizeof dir, ".");
    }
    ds_study *s = ds_study_parse(buf, len, path, dir, err);
    free(buf);
    return s;
}

ds_study *ds_study_default(ds_error *err)
{
    ds_study *s = ds_study_parse(default_text, strlen(default_text), "built-in default study", ".", err);
    if (s != NULL) {
        snprintf(s->source, sizeof s->source, "built-in default study");
    }
    return s;
}

void ds_study_free(ds_study *study)
{
    if (study == NULL) {
        return;
    }
    for (size_t i = 0; i < study->n_cases; i++) {
        free(study->cases[i].profile_t);
        free(study->cases[i].profile_y);
    }
    free(study);
}

const ds_study_case *ds_study_find_case(const ds_study *study, const char *name)
{
    for (size_t i = 0; study != NULL && name != NULL && i < study->n_cases; i++) {
        if (strcmp(study->cases[i].name, name) == 0) {
            return &study->cases[i];
        }
    }
    return NULL;
}

const ds_study_damper *ds_study_find_damper(const ds_study *study, const char *name)
{
    for (size_t i = 0; study != NULL && name != NULL && i < study->n_dampers; i++) {
        if (strcmp(study->dampers[i].name, name) == 0) {
            return &study->dampers[i];
        }
    }
    return NULL;
}
