/* cmd_vary.c: `dampspec vary`: one parameter (a model parameter or the linear damping cs) over a range,
 * every mode's f_n and zeta at each point, optionally with the body pole re-matched (thesis Figs. 4.4,
 * 4.5; issue 5), and the values where a mode turns over-damped (its pole pair becomes real).
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/damper_spec.h>
#include <dampspec/json.h>
#include <dampspec/match.h>
#include <dampspec/vary.h>

#include "args.h"
#include "commands.h"
#include "options.h"

#define MAX_COLUMNS 32 /* distinct mode labels over a study: 8 modes each, a few relabellings */

static void usage(FILE *out)
{
    fprintf(out,
            "usage: dampspec vary [MODEL] [DAMPER] --param NAME=FROM:TO[:POINTS] [--spacing linear|log]\n"
            "                     [--keep-body] [--json | --csv FILE]\n\n"
            "Every mode (f_n, zeta) at each point of a range of one parameter, and where a mode turns\n"
            "over-damped (its pole pair becomes real), located by bisection between points.\n"
            "  --param NAME=FROM:TO[:POINTS]  NAME: cs (linear damping at every mount, N s/m; the curve is\n"
            "                     replaced by a line), ratio (sprung mass / the given car's; half cars scale\n"
            "                     the body inertia too) or any model parameter (ms, mu, ks, kt, ct; m, ix,\n"
            "                     k, kr, ...), in its unit; FROM < TO; POINTS >= 2 (default %d)\n"
            "  --spacing linear|log  point spacing (default linear; log needs FROM > 0)\n"
            "  --keep-body        re-match spring rate and damping at every point so the body pole stays the\n"
            "                     reference car's (2dof match; thesis Fig. 4.4: --param ratio=0.7:1.3)\n"
            "  --json             one JSON object: points[{value, modes[...]}], overdamped[{mode, at}]\n"
            "  --csv FILE         one row per point, columns <label>_f_n, <label>_omega_n, <label>_zeta\n"
            "                     (empty where a mode is absent)\n\n",
            DS_VARY_DEFAULT_POINTS);
    cli_help_common(out, 0);
}

/* Columns: every label seen, in order of first appearance; a label repeated within one point (two real
 * poles) gets "_2", "_3". */
typedef struct columns {
    size_t n;
    char name[MAX_COLUMNS][40];
} columns;

static void column_key(const ds_modes *m, size_t i, char *key, size_t n)
{
    size_t rep = 1;
    for (size_t k = 0; k < i; k++) {
        rep += strcmp(m->mode[k].label, m->mode[i].label) == 0;
    }
    if (rep == 1) {
        snprintf(key, n, "%s", m->mode[i].label);
    } else {
        snprintf(key, n, "%s_%zu", m->mode[i].label, rep);
    }
}

static void collect_columns(const ds_vary_point pts[], size_t n, columns *cols)
{
    cols->n = 0;
    for (size_t p = 0; p < n; p++) {
        for (size_t i = 0; i < pts[p].modes.n; i++) {
            char key[40];
            column_key(&pts[p].modes, i, key, sizeof key);
            size_t k = 0;
            while (k < cols->n && strcmp(cols->name[k], key) != 0) {
                k++;
            }
            if (k == cols->n && cols->n < MAX_COLUMNS) {
                snprintf(cols->name[cols->n++], sizeof cols->name[0], "%s", key);
            }
        }
    }
}

static const ds_mode *mode_at(const ds_modes *m, const char *col)
{
    for (size_t i = 0; i < m->n; i++) {
        char key[40];
        column_key(m, i, key, sizeof key);
        if (strcmp(key, col) == 0) {
            return &m->mode[i];
        }
    }
    return NULL;
}

static const char *spring_name(ds_model_kind kind)
{
    return kind == DS_MODEL_HALF_ROLL ? "k" : kind == DS_MODEL_HALF_PITCH ? "k1" : "ks";
}

static double get_param(const ds_vehicle *v, const char *name)
{
    double x = NAN;
    ds_vehicle_get(v, name, &x, NULL);
    return x;
}

static const char *param_unit(const char *name)
{
    return strcmp(name, "cs") == 0 ? "N s/m" : ds_vehicle_param_unit(name);
}

/* A growing text buffer for the CSV. */
typedef struct text {
    char *s;
    size_t len, cap;
    int bad;
} text;

static void add(text *t, const char *piece)
{
    size_t l = strlen(piece);
    if (t->bad) {
        return;
    }
    if (t->len + l + 1 > t->cap) {
        size_t cap = t->cap ? t->cap : 4096;
        while (cap < t->len + l + 1) {
            cap *= 2;
        }
        char *s = realloc(t->s, cap);
        if (s == NULL) {
            t->bad = 1;
            return;
        }
        t->s = s;
        t->cap = cap;
    }
    memcpy(t->s + t->len, piece, l + 1);
    t->len += l;
}

static void add_number(text *t, double x)
{
    char buf[40];
    cli_format_number(buf, sizeof buf, x, "");
    add(t, ",");
    add(t, buf);
}

static int write_csv(const char *path, const ds_vary_spec *spec, const ds_vehicle *v, const ds_vary_point pts[],
                     const columns *cols)
{
    text t = {NULL, 0, 0, 0};
    int is_ratio = strcmp(spec->param, "ratio") == 0;
    add(&t, spec->param);
    if (is_ratio) {
        add(&t, ",");
        add(&t, ds_match_mass_name(v->kind));
    }
    if (spec->keep_body) {
        add(&t, ",");
        add(&t, spring_name(v->kind));
        if (v->kind == DS_MODEL_HALF_PITCH) {
            add(&t, ",k2");
        }
    }
    add(&t, ",cs_linearised");
    for (size_t k = 0; k < cols->n; k++) {
        const char *suffix[] = {"_f_n", "_omega_n", "_zeta"};
        for (size_t q = 0; q < 3; q++) {
            add(&t, ",");
            add(&t, cols->name[k]);
            add(&t, suffix[q]);
        }
    }
    add(&t, "\n");
    for (size_t p = 0; p < spec->points; p++) {
        char buf[40];
        cli_format_number(buf, sizeof buf, pts[p].value, "");
        add(&t, buf);
        if (is_ratio) {
            add_number(&t, get_param(&pts[p].vehicle, ds_match_mass_name(v->kind)));
        }
        if (spec->keep_body) {
            add_number(&t, get_param(&pts[p].vehicle, spring_name(v->kind)));
            if (v->kind == DS_MODEL_HALF_PITCH) {
                add_number(&t, get_param(&pts[p].vehicle, "k2"));
            }
        }
        add_number(&t, pts[p].c_s);
        for (size_t k = 0; k < cols->n; k++) {
            const ds_mode *m = mode_at(&pts[p].modes, cols->name[k]);
            add_number(&t, m ? m->f_n : NAN);
            add_number(&t, m ? m->omega_n : NAN);
            add_number(&t, m ? m->zeta : NAN);
        }
        add(&t, "\n");
    }
    int rc;
    if (t.bad) {
        fprintf(stderr, "dampspec: error: out of memory writing %s\n", path);
        rc = 1;
    } else {
        rc = cli_write_file(path, t.s);
    }
    free(t.s);
    return rc;
}

static int put(json_t *obj, const char *key, json_t *value)
{
    return value == NULL || json_object_set_new(obj, key, value) != 0;
}

static json_t *result_json(const cli_common *c, const ds_vary_spec *spec, const ds_vary_point pts[],
                           const ds_vary_result *res)
{
    json_t *root = json_object(), *arr = json_array(), *od = json_array();
    int bad = root == NULL || arr == NULL || od == NULL;
    if (bad) {
        json_decref(root);
        json_decref(arr);
        json_decref(od);
        return NULL;
    }
    char spec_text[512];
    ds_damper_spec_format(&c->damper, spec_text, sizeof spec_text);
    bad |= put(root, "model", json_string(ds_model_kind_name(c->vehicle.kind)));
    bad |= put(root, "damper", json_string(spec_text));
    bad |= put(root, "param", json_string(spec->param));
    bad |= put(root, "unit", json_string(param_unit(spec->param)));
    bad |= put(root, "spacing", json_string(spec->spacing == DS_VARY_LOG ? "log" : "linear"));
    bad |= put(root, "keep_body", json_boolean(spec->keep_body));
    for (size_t p = 0; p < spec->points; p++) {
        json_t *o = json_object();
        ds_model model;
        if (o == NULL || ds_model_build(&model, &pts[p].vehicle, NULL) != DS_OK) {
            json_decref(o);
            bad = 1;
            break;
        }
        bad |= put(o, "value", ds_json_number(pts[p].value));
        if (spec->keep_body) {
            const char *sn = spring_name(c->vehicle.kind);
            bad |= put(o, sn, ds_json_number(get_param(&pts[p].vehicle, sn)));
            if (c->vehicle.kind == DS_MODEL_HALF_PITCH) {
                bad |= put(o, "k2", ds_json_number(get_param(&pts[p].vehicle, "k2")));
            }
            bad |= put(o, "iterations", json_integer((json_int_t)pts[p].iterations));
            bad |= put(o, "residual", ds_json_number(pts[p].residual));
        }
        bad |= put(o, "cs", ds_json_number(pts[p].c_s));
        bad |= put(o, "modes", cli_modes_array(&model, &pts[p].modes));
        bad |= json_array_append_new(arr, o) != 0;
    }
    bad |= put(root, "points", arr);
    ds_model model;
    bad |= ds_model_build(&model, &c->vehicle, NULL) != DS_OK;
    for (size_t i = 0; i < res->n_crossings && !bad; i++) {
        const ds_vary_crossing *x = &res->crossing[i];
        json_t *o = json_object();
        if (o == NULL) {
            bad = 1;
            break;
        }
        bad |= put(o, "mode", json_string(x->mode ? x->mode : ""));
        bad |= put(o, "at", ds_json_number(x->at));
        bad |= put(o, "overdamped", json_string(x->overdamped_above ? "above" : "below"));
        bad |= put(o, "modes", cli_modes_array(&model, &x->modes));
        bad |= json_array_append_new(od, o) != 0;
    }
    bad |= put(root, "overdamped", od);
    bad |= put(root, "overdamped_truncated", json_boolean(res->truncated));
    if (bad) {
        json_decref(root);
        return NULL;
    }
    return root;
}

static void print_text(const cli_common *c, const ds_vary_spec *spec, const ds_vary_point pts[],
                       const ds_vary_result *res, const columns *cols)
{
    char spec_text[512];
    ds_damper_spec_format(&c->damper, spec_text, sizeof spec_text);
    const char *unit = param_unit(spec->param);
    printf("vary %s over %g .. %g%s%s (%zu points, %s spacing), model %s, damper %s%s\n", spec->param, spec->from,
           spec->to, unit[0] ? " " : "", unit, spec->points, spec->spacing == DS_VARY_LOG ? "log" : "linear",
           ds_model_kind_name(c->vehicle.kind), strcmp(spec->param, "cs") == 0 ? "linear (varied)" : spec_text,
           spec->keep_body ? ", body pole re-matched at every point" : "");
    int is_ratio = strcmp(spec->param, "ratio") == 0;
    const char *mass = ds_match_mass_name(c->vehicle.kind);
    printf("\n%14s", spec->param);
    if (is_ratio) {
        printf(" %12s", mass);
    }
    if (spec->keep_body) {
        printf(" %12s", spring_name(c->vehicle.kind));
    }
    if (strcmp(spec->param, "cs") != 0) {
        printf(" %12s", "cs");
    }
    for (size_t k = 0; k < cols->n; k++) {
        char h[64];
        snprintf(h, sizeof h, "%s f_n", cols->name[k]);
        printf(" %*s", (int)(strlen(h) > 12 ? strlen(h) : 12), h);
        printf(" %8s", "zeta");
    }
    printf("\n");
    for (size_t p = 0; p < spec->points; p++) {
        printf("%14.6g", pts[p].value);
        if (is_ratio) {
            printf(" %12.6g", get_param(&pts[p].vehicle, mass));
        }
        if (spec->keep_body) {
            printf(" %12.6g", get_param(&pts[p].vehicle, spring_name(c->vehicle.kind)));
        }
        if (strcmp(spec->param, "cs") != 0) {
            printf(" %12.6g", pts[p].c_s);
        }
        for (size_t k = 0; k < cols->n; k++) {
            char h[64];
            snprintf(h, sizeof h, "%s f_n", cols->name[k]);
            int w = (int)(strlen(h) > 12 ? strlen(h) : 12);
            const ds_mode *m = mode_at(&pts[p].modes, cols->name[k]);
            if (m != NULL) {
                printf(" %*.6f %8.5f", w, m->f_n, m->zeta);
            } else {
                printf(" %*s %8s", w, "-", "-");
            }
        }
        printf("\n");
    }
    printf("\n(f_n in Hz; a real pole shows |p| / 2 pi and zeta 1)\n");
    if (res->n_crossings == 0) {
        printf("no mode turns over-damped in this range\n");
    }
    const char *body = ds_match_body_label(c->vehicle.kind);
    for (size_t i = 0; i < res->n_crossings; i++) {
        const ds_vary_crossing *x = &res->crossing[i];
        if (x->overdamped_above) {
            printf("over-damped: %s turns real above %s = %.10g %s", x->mode ? x->mode : "?", spec->param, x->at, unit);
        } else {
            printf("over-damped below: %s is a real pair below %s = %.10g %s and oscillates above it",
                   x->mode ? x->mode : "?", spec->param, x->at, unit);
        }
        const ds_mode *b = ds_modes_find(&x->modes, body);
        if (b != NULL && b->oscillatory && x->mode != NULL && strcmp(x->mode, body) != 0) {
            printf(" (there %s f_n %.6f Hz, zeta %.6f)", body, b->f_n, b->zeta);
        }
        printf("\n");
    }
    if (res->truncated) {
        printf("(more than %d transitions: the rest are not listed)\n", DS_VARY_MAX_CROSSINGS);
    }
}

/* This command's own options (options.h): their names for "did you mean"; the usage text above
 * describes them. */
static const cli_option own_options[] = {
    {.name = "param", .value = "NAME=FROM:TO[:POINTS]", .kind = CLI_TEXT},
    {.name = "spacing", .value = "linear|log", .kind = CLI_TEXT},
    {.name = "keep-body", .value = NULL, .kind = CLI_SWITCH},
};
/* The shared options it refuses ("*": every one): help leaves them out. */
static const char *const refused_options[] = {"@input",
    "mount-damper: the parameter study keeps one curve at every mount", NULL};

int cmd_vary(int argc, char **argv)
{
    cli_command_begin("vary", own_options, sizeof own_options / sizeof own_options[0], refused_options);
    cli_common c;
    cli_common_init(&c);
    ds_vary_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.spacing = DS_VARY_LINEAR;
    const char *param_text = NULL;
    ds_error err;
    ds_error_clear(&err);
    int rc = 0;
    /* Each of these once: a second value would otherwise silently replace the first. */
    static const char *const once[] = {"--param", "--spacing", NULL};
    if (rc == 0) {
        rc = cli_refuse_repeats(argc, argv, once);
    }
    for (int i = 1; i < argc && rc == 0;) {
        const char *arg = argv[i];
        const char *next = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            usage(stdout);
            cli_common_free(&c);
            return 0;
        }
        if (strcmp(arg, "--keep-body") == 0) {
            spec.keep_body = 1;
            i++;
        } else if (strcmp(arg, "--param") == 0 || strcmp(arg, "--spacing") == 0) {
            if (next == NULL) {
                fprintf(stderr, "dampspec: error: %s needs a value\n", arg);
                rc = 2;
            } else if (strcmp(arg, "--param") == 0) {
                param_text = next;
            } else if (strcmp(next, "linear") == 0 || strcmp(next, "log") == 0) {
                spec.spacing = strcmp(next, "log") == 0 ? DS_VARY_LOG : DS_VARY_LINEAR;
            } else {
                fprintf(stderr, "dampspec: error: --spacing %s: accepted linear, log\n", next);
                rc = 2;
            }
            i += 2;
        } else if (cli_flag_in(arg, cli_input_flags)) {
            rc = cli_not_applicable("vary", arg);
        } else {
            rc = cli_take_common_or_fail(&c, "vary", argc, argv, &i);
        }
    }
    if (rc == 0 && param_text == NULL) {
        fprintf(stderr, "dampspec: error: vary needs --param NAME=FROM:TO[:POINTS], e.g. --param cs=500:8000:41\n");
        rc = 2;
    }
    if (rc == 0) {
        rc = cli_json_or_csv(&c);
    }
    if (rc == 0 && ds_vary_parse(param_text, &spec, &err) != DS_OK) {
        ds_error_prefix(&err, "--param");
        rc = cli_error(&err, 2);
    }
    if (rc == 0 && ds_vary_budget(&spec, c.max_memory, &err) != DS_OK) {
        char pre[300];
        snprintf(pre, sizeof pre, "--param %s", param_text);
        ds_error_prefix(&err, pre);
        rc = cli_error(&err, 2);
    }
    if (rc == 0) {
        rc = cli_common_finish(&c);
        if (rc == 0) {
            rc = cli_refuse_mount_dampers(&c, "vary", "the parameter study keeps one curve at every mount");
        }
        if (rc == 0 && c.excitation_given) {
            fprintf(stderr, "dampspec: error: --excitation %s does not apply to 'dampspec vary': the parameter study "
                            "computes modes, which no input changes\n",
                    c.pending.excitation);
            rc = 2;
        }
    }
    if (rc != 0) {
        cli_common_free(&c);
        return rc;
    }

    ds_vary_point *pts = calloc(spec.points, sizeof *pts);
    if (pts == NULL) {
        fprintf(stderr, "dampspec: error: --param: %zu points do not fit in memory\n", spec.points);
        cli_common_free(&c);
        return 1;
    }
    ds_vary_result res;
    ds_status st = ds_vary_run(&c.vehicle, &c.damper, &spec, pts, spec.points, &res, &err);
    if (st != DS_OK) {
        ds_error_prefix(&err, "--param");
        free(pts);
        cli_common_free(&c);
        return cli_error(&err, st == DS_EUNREACHABLE ? 3 : st == DS_EINVAL || st == DS_EBADLEN ? 2 : 1);
    }
    columns cols;
    collect_columns(pts, spec.points, &cols);
    /* The CSV first: if it cannot be written, nothing is printed as if the study had succeeded. */
    if (c.csv_path != NULL) {
        rc = write_csv(c.csv_path, &spec, &c.vehicle, pts, &cols);
    }
    if (rc != 0) {
        /* message printed */
    } else if (c.json) {
        json_t *root = result_json(&c, &spec, pts, &res);
        rc = cli_print_json(root);
        json_decref(root);
    } else {
        print_text(&c, &spec, pts, &res, &cols);
    }
    free(pts);
    cli_common_free(&c);
    return rc;
}
