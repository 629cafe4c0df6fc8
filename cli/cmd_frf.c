/* cmd_frf.c: `dampspec frf`: frequency response of the linear(ised) car per unit road height
 * (issue 2): transmissibility |x_s/y|, body acceleration, tyre-force variation, suspension travel and
 * every other coordinate, magnitude and phase, over a frequency list or a log grid.
 * The table and the CSV are both derived from the one JSON tree (ds_json_frf), so they cannot disagree.
 * --quasi-linear (issue 15) replaces each damper by its harmonic equivalent at the damper velocity
 * amplitude the car itself produces under a sweep's road law, solved per frequency (ds_frf_quasilinear).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/csv.h>
#include <dampspec/damper_spec.h>
#include <dampspec/equiv.h>
#include <dampspec/equiv_doc.h>
#include <dampspec/json.h>
#include <dampspec/json_doc.h>

#include "args.h"
#include "commands.h"
#include "options.h"

#define MAX_POINTS 100000 /* more frequencies are refused: the JSON tree of 1e5 points is ~150 MB */
#define MAX_COLS 64       /* columns of the flattened response */

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec frf [MODEL] [DAMPER] (--freq F1,F2,... | --fmin HZ --fmax HZ --points N)\n"
                 "                    [--phase in|anti] [--quasi-linear (--amplitude A | --velocity V)]\n"
                 "                    [--json | --csv FILE]\n\n"
                 "Steady-state response per unit road height (docs/models.md): transmissibility x_s/y (m/m), body\n"
                 "acceleration (m/s^2 per m), tyre force variation (N/m), suspension travel (m/m) and every\n"
                 "other coordinate, magnitude and phase (deg). Non-linear curves are linearised at v = 0.\n\n"
                 "FREQUENCIES (Hz, > 0):\n"
                 "  --freq LIST      comma-separated frequencies, e.g. 0.5,1,10\n"
                 "  --fmin HZ --fmax HZ --points N\n"
                 "                   N log-spaced frequencies from fmin to fmax (default 0.1, 20, 400)\n"
                 "  --phase in|anti  half cars: second wheel in phase (default) or anti-phase (roll); full car:\n"
                 "                   the right side\n"
                 "  --excitation NAME  the input pattern: road (default), bounce, pitch, roll, warp, or one wheel\n"
                 "                   (fl fr rl rr; left right; front rear) alone\n"
                 "  --point X,Y      (repeatable, up to 8) also the body at X m forward of and Y m left of the\n"
                 "                   CoG (a driver's seat): columns point_N_displacement, point_N_acceleration\n\n"
                 "QUASI-LINEAR (non-linear curves at the amplitude the road drives them to):\n"
                 "  --quasi-linear   at each frequency the road is a sine of height A (--amplitude A, m) or\n"
                 "                   V / (2 pi f) (--velocity V, m/s: constant velocity), as a sweep load case\n"
                 "                   defines it; each damper is replaced by its harmonic equivalent c_eq(Vd) at\n"
                 "                   the damper velocity amplitude Vd the car then produces, solved per frequency.\n"
                 "                   The response is still per unit road height; the output adds Vd (m/s) and\n"
                 "                   c_eq (N s/m) per frequency (JSON damper_velocity_amplitude, c_eq)\n\n");
    cli_help_common(out, 0);
    fprintf(out, "OUTPUT:\n  --json       one JSON object on stdout\n"
                 "  --csv FILE   one row per frequency: frequency_hz, <quantity>_mag, <quantity>_phase_deg\n");
}

/* Comma-separated list of positive frequencies into a malloc'd array. */
static int parse_freq_list(const char *text, double **out, size_t *n)
{
    size_t cap = 1;
    for (const char *p = text; *p; p++) {
        cap += *p == ',';
    }
    if (cap > MAX_POINTS) {
        fprintf(stderr, "dampspec: error: --freq: %zu frequencies: at most %d accepted\n", cap, MAX_POINTS);
        return 2;
    }
    double *f = malloc(cap * sizeof *f);
    char *buf = malloc(strlen(text) + 1);
    if (f == NULL || buf == NULL) {
        free(f);
        free(buf);
        fprintf(stderr, "dampspec: error: --freq: out of memory\n");
        return 1;
    }
    strcpy(buf, text);
    size_t k = 0;
    char *p = buf;
    for (;;) {
        char *comma = strchr(p, ',');
        if (comma != NULL) {
            *comma = '\0';
        }
        char *end = NULL;
        double x = strtod(p, &end);
        if (end == p || *end != '\0' || !isfinite(x) || !(x > 0.0)) {
            fprintf(stderr,
                    "dampspec: error: --freq = %s: '%s' must be a number > 0 (Hz); "
                    "accepted: a comma-separated list such as 0.5,1,10\n",
                    text, p);
            free(f);
            free(buf);
            return 2;
        }
        f[k++] = x;
        if (comma == NULL) {
            break;
        }
        p = comma + 1;
    }
    free(buf);
    *out = f;
    *n = k;
    return 0;
}

/* One flattened column of the JSON response. */
typedef struct column {
    char name[96];
    const json_t *values; /* array, borrowed from the tree */
} column;

/* {"mag": [...], "phase_deg": [...]} objects become two columns "<prefix>_mag", "<prefix>_phase_deg";
 * objects keyed by wheel or mount name recurse with "<prefix>_<name>". */
static void flatten(const char *prefix, const json_t *obj, column cols[], size_t *n)
{
    const json_t *mag = json_object_get(obj, "mag");
    const json_t *ph = json_object_get(obj, "phase_deg");
    if (json_is_array(mag) && json_is_array(ph)) {
        if (*n + 2 <= MAX_COLS) {
            snprintf(cols[*n].name, sizeof cols[*n].name, "%s_mag", prefix);
            cols[(*n)++].values = mag;
            snprintf(cols[*n].name, sizeof cols[*n].name, "%s_phase_deg", prefix);
            cols[(*n)++].values = ph;
        }
        return;
    }
    const char *key;
    json_t *item;
    json_object_foreach((json_t *)obj, key, item)
    {
        if (json_is_object(item)) {
            char sub[96];
            snprintf(sub, sizeof sub, "%s%s%s", prefix, prefix[0] ? "_" : "", key);
            flatten(sub, item, cols, n);
        }
    }
}

static double value_at(const json_t *arr, size_t i)
{
    const json_t *v = json_array_get(arr, i);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

/* Unit of a flattened magnitude column, per unit road height. */
static const char *mag_unit(const ds_model *model, const char *name)
{
    if (strncmp(name, "tyre_force", 10) == 0) {
        return "N/m";
    }
    int angle = 0;
    for (size_t k = 0; k < model->dof; k++) {
        size_t n = strlen(model->coord[k]);
        if (model->angular[k] && strncmp(name, model->coord[k], n) == 0) {
            angle = 1;
        }
    }
    if (strstr(name, "acceleration") != NULL) {
        return angle ? "rad/s^2/m" : "m/s^2/m";
    }
    return angle ? "rad/m" : "m/m";
}

#define MAX_BODY_POINTS 8

/* The body at each --point (x forward, y left of the CoG) per unit road height: z = r . q with r from
 * ds_model_point, and its acceleration -w^2 z, as "point_1": {"x", "y", "displacement": {mag,
 * phase_deg}, "acceleration": {...}} (columns point_1_displacement_mag, ...). */
static void add_body_points(const ds_model *model, const ds_frf_point pts[], size_t n, const double xy[][2],
                            size_t n_points, json_t *root)
{
    for (size_t p = 0; p < n_points && root != NULL; p++) {
        double r[DS_MAX_DOF];
        ds_model_point(model, xy[p][0], xy[p][1], r);
        json_t *obj = json_object(), *disp = json_object(), *acc = json_object();
        json_t *dm = json_array(), *dp = json_array(), *am = json_array(), *ap = json_array();
        for (size_t i = 0; i < n; i++) {
            double re = 0.0, im = 0.0;
            for (size_t k = 0; k < model->dof; k++) {
                re += r[k] * pts[i].q_re[k];
                im += r[k] * pts[i].q_im[k];
            }
            const double w = 2.0 * 3.14159265358979323846 * pts[i].f_hz, w2 = w * w;
            json_array_append_new(dm, ds_json_number(ds_frf_mag(re, im)));
            json_array_append_new(dp, ds_json_number(ds_frf_phase_deg(re, im)));
            json_array_append_new(am, ds_json_number(ds_frf_mag(-w2 * re, -w2 * im)));
            json_array_append_new(ap, ds_json_number(ds_frf_phase_deg(-w2 * re, -w2 * im)));
        }
        json_object_set_new(disp, "mag", dm);
        json_object_set_new(disp, "phase_deg", dp);
        json_object_set_new(acc, "mag", am);
        json_object_set_new(acc, "phase_deg", ap);
        json_object_set_new(obj, "x", ds_json_number(xy[p][0]));
        json_object_set_new(obj, "y", ds_json_number(xy[p][1]));
        json_object_set_new(obj, "displacement", disp);
        json_object_set_new(obj, "acceleration", acc);
        char key[32]; /* "point_" and a size_t's 20 digits */
        snprintf(key, sizeof key, "point_%zu", p + 1);
        json_object_set_new(root, key, obj);
    }
}

/* The quasi-linear extras: per frequency and mount, the damper velocity amplitude and c_eq. */
typedef struct ql_extra {
    int on;
    ds_road_law law;
    const double *v_amp; /* n * n_mounts */
    const double *c_eq;  /* n * n_mounts */
} ql_extra;

static void print_table(const cli_common *c, const json_t *root, const column cols[], size_t ncols, int linearised,
                        int anti_phase, const ql_extra *ql)
{
    const size_t nm = c->model.n_mounts;
    char text[1200];
    cli_dampers_text(c, text, sizeof text);
    printf("model %s, %s%s\n", ds_model_kind_name(c->model.kind), text, anti_phase ? ", wheels in anti-phase" : "");
    if (linearised) {
        printf("damper curve linearised at v = 0: c = %.6g N s/m\n", ds_damper_linearised(&c->damper));
    }
    if (ql->on) {
        printf("quasi-linear: each damper replaced by its harmonic equivalent at the damper velocity amplitude the car\n"
               "produces under a road of %s %g %s at each frequency\n",
               ql->law.law == DS_AMPLITUDE_VELOCITY ? "constant velocity" : "constant amplitude", ql->law.amplitude,
               ql->law.law == DS_AMPLITUDE_VELOCITY ? "m/s" : "m");
    }
    printf("response per unit road height; magnitudes, and the transmissibility phase\n\n");
    const json_t *f = json_object_get(root, "frequency_hz");
    /* Header: the name without "_mag", then its unit. */
    printf("%10s", "f");
    for (size_t k = 0; k < ncols; k++) {
        char head[96];
        size_t len = strlen(cols[k].name);
        if (len > 4 && strcmp(cols[k].name + len - 4, "_mag") == 0) {
            snprintf(head, sizeof head, "%.*s", (int)(len - 4), cols[k].name);
        } else if (strcmp(cols[k].name, "transmissibility_phase_deg") == 0) {
            snprintf(head, sizeof head, "phase");
        } else {
            continue;
        }
        printf(" %*s", (int)(strlen(head) > 13 ? strlen(head) : 13), head);
    }
    for (size_t j = 0; ql->on && j < nm; j++) {
        char h1[64], h2[64];
        snprintf(h1, sizeof h1, "%s%sdamper_v_amp", c->model.mount[j], c->model.mount[j][0] ? "_" : "");
        snprintf(h2, sizeof h2, "%s%sc_eq", c->model.mount[j], c->model.mount[j][0] ? "_" : "");
        printf(" %13s %13s", h1, h2);
    }
    printf("\n%10s", "[Hz]");
    for (size_t k = 0; k < ncols; k++) {
        size_t len = strlen(cols[k].name);
        const char *unit;
        size_t width = 13;
        if (len > 4 && strcmp(cols[k].name + len - 4, "_mag") == 0) {
            unit = mag_unit(&c->model, cols[k].name);
            width = len - 4 > 13 ? len - 4 : 13;
        } else if (strcmp(cols[k].name, "transmissibility_phase_deg") == 0) {
            unit = "deg";
        } else {
            continue;
        }
        char u[32];
        snprintf(u, sizeof u, "[%s]", unit);
        printf(" %*s", (int)width, u);
    }
    for (size_t j = 0; ql->on && j < nm; j++) {
        printf(" %13s %13s", "[m/s]", "[N s/m]");
    }
    printf("\n");
    size_t n = json_array_size(f);
    for (size_t i = 0; i < n; i++) {
        printf("%10.5g", value_at(f, i));
        for (size_t k = 0; k < ncols; k++) {
            size_t len = strlen(cols[k].name);
            size_t width = 13;
            if (len > 4 && strcmp(cols[k].name + len - 4, "_mag") == 0) {
                width = len - 4 > 13 ? len - 4 : 13;
            } else if (strcmp(cols[k].name, "transmissibility_phase_deg") != 0) {
                continue;
            }
            double x = value_at(cols[k].values, i);
            if (isfinite(x)) {
                printf(" %*.6g", (int)width, x);
            } else {
                printf(" %*s", (int)width, "-");
            }
        }
        for (size_t j = 0; ql->on && j < nm; j++) {
            printf(" %13.6g %13.6g", ql->v_amp[i * nm + j], ql->c_eq[i * nm + j]);
        }
        printf("\n");
    }
}

static int write_csv(const char *path, const ds_model *model, const json_t *root, const column cols[], size_t ncols,
                     const ql_extra *ql)
{
    const json_t *f = json_object_get(root, "frequency_hz");
    size_t n = json_array_size(f);
    const size_t nm = model->n_mounts, n_extra = ql->on ? 2 * nm : 0;
    double *data = malloc((ncols + 1 + n_extra) * (n ? n : 1) * sizeof *data);
    if (data == NULL) {
        fprintf(stderr, "dampspec: error: --csv %s: out of memory\n", path);
        return 1;
    }
    const char *header[MAX_COLS + 1 + 2 * DS_MAX_MOUNTS];
    const double *colp[MAX_COLS + 1 + 2 * DS_MAX_MOUNTS];
    char names[2 * DS_MAX_MOUNTS][64];
    header[0] = "frequency_hz";
    for (size_t k = 0; k <= ncols; k++) {
        const json_t *arr = k == 0 ? f : cols[k - 1].values;
        for (size_t i = 0; i < n; i++) {
            data[k * n + i] = value_at(arr, i);
        }
        colp[k] = data + k * n;
        if (k > 0) {
            header[k] = cols[k - 1].name;
        }
    }
    for (size_t j = 0; j < n_extra / 2; j++) {
        const char *mount = model->mount[j], *sep = mount[0] ? "_" : "";
        for (size_t q = 0; q < 2; q++) {
            const size_t k = ncols + 1 + 2 * j + q;
            snprintf(names[2 * j + q], sizeof names[0], "%s%s%s", mount, sep,
                     q == 0 ? "damper_velocity_amplitude" : "c_eq");
            header[k] = names[2 * j + q];
            for (size_t i = 0; i < n; i++) {
                data[k * n + i] = (q == 0 ? ql->v_amp : ql->c_eq)[i * nm + j];
            }
            colp[k] = data + k * n;
        }
    }
    ds_error err;
    ds_error_clear(&err);
    ds_status st = ds_csv_write_table(path, header, ncols + 1 + n_extra, colp, n, &err);
    free(data);
    if (st != DS_OK) {
        ds_error_prefix(&err, "--csv");
        return cli_error(&err, 1);
    }
    return 0;
}

/* This command's own options (options.h): their names for "did you mean"; the usage text above
 * describes them. */
static const cli_option own_options[] = {
    {.name = "freq", .value = "F1,F2,...", .kind = CLI_TEXT},
    {.name = "fmin", .value = "HZ", .kind = CLI_TEXT},
    {.name = "fmax", .value = "HZ", .kind = CLI_TEXT},
    {.name = "points", .value = "N", .kind = CLI_TEXT},
    {.name = "phase", .value = "in|anti", .kind = CLI_TEXT},
    {.name = "quasi-linear", .value = NULL, .kind = CLI_SWITCH},
    {.name = "amplitude", .value = "A", .kind = CLI_TEXT},
    {.name = "velocity", .value = "V", .kind = CLI_TEXT},
    {.name = "point", .value = "X,Y", .kind = CLI_TEXT},
};
/* The shared options it refuses ("*": every one): help leaves them out. */
static const char *const refused_options[] = {"step",     "ramp", "sweep",    "sweep-law",   "profile",
                                              "duration", "rate", "substeps", "input-order", NULL};

int cmd_frf(int argc, char **argv)
{
    cli_command_begin("frf", own_options, sizeof own_options / sizeof own_options[0], refused_options);
    static const char *const input_only[] = {"step",    "ramp",     "sweep", "sweep-law", "amplitude",   "velocity",
                                             "profile", "duration", "rate",  "substeps",  "input-order", NULL};
    cli_common c;
    cli_common_init(&c);
    int rc = 0;
    double *freq = NULL;
    size_t n_freq = 0;
    double fmin = 0.1, fmax = 20.0;
    double body_point[MAX_BODY_POINTS][2];
    size_t n_body_points = 0;
    size_t points = 400;
    int grid_given = 0, anti_phase = 0, phase_given = 0;
    int quasi = 0, amp_given = 0, vel_given = 0;
    double road_amp = NAN;
    /* Each of these once: a second value would otherwise silently replace the first. */
    static const char *const once[] = {"--fmin", "--fmax", "--points", "--phase", "--amplitude", "--velocity", NULL};
    if (rc == 0) {
        rc = cli_refuse_repeats(argc, argv, once);
    }
    for (int i = 1; i < argc && rc == 0;) {
        const char *arg = argv[i];
        const char *next = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            usage(stdout);
            free(freq);
            cli_common_free(&c);
            return 0;
        }
        if (strcmp(arg, "--quasi-linear") == 0) {
            quasi = 1;
            i += 1;
            continue;
        }
        if (strcmp(arg, "--amplitude") == 0 || strcmp(arg, "--velocity") == 0) {
            const int vel = arg[2] == 'v';
            const char *unit = vel ? "m/s" : "m";
            double x = NAN;
            if (next == NULL) {
                fprintf(stderr, "dampspec: error: %s needs a value (%s, > 0)\n", arg, unit);
                rc = 2;
                break;
            }
            rc = cli_parse_double(arg, next, &x);
            if (rc == 0 && !(x > 0.0)) {
                fprintf(stderr, "dampspec: error: %s = %s: must be a number > 0 (%s)\n", arg, next, unit);
                rc = 2;
            }
            road_amp = x;
            *(vel ? &vel_given : &amp_given) = 1;
            i += 2;
            continue;
        }
        if (strcmp(arg, "--point") == 0) {
            /* --point X,Y: the body at X m forward of the CoG and Y m left of it (a driver's seat) */
            char *end = NULL;
            double px = next ? strtod(next, &end) : NAN, py = NAN;
            if (next != NULL && end != next && *end == ',') {
                char *end2 = NULL;
                py = strtod(end + 1, &end2);
                if (end2 == end + 1 || *end2 != '\0') {
                    py = NAN;
                }
            }
            if (!isfinite(px) || !isfinite(py) || n_body_points >= MAX_BODY_POINTS) {
                fprintf(stderr,
                        "dampspec: error: --point = %s: must be X,Y (m forward of and left of the CoG), at most %d "
                        "points\n",
                        next ? next : "(missing)", MAX_BODY_POINTS);
                rc = 2;
                break;
            }
            body_point[n_body_points][0] = px;
            body_point[n_body_points++][1] = py;
            i += 2;
            continue;
        }
        if (strcmp(arg, "--freq") == 0 || strcmp(arg, "--fmin") == 0 || strcmp(arg, "--fmax") == 0 ||
            strcmp(arg, "--points") == 0 || strcmp(arg, "--phase") == 0) {
            if (next == NULL) {
                fprintf(stderr, "dampspec: error: %s needs a value (see --help)\n", arg);
                rc = 2;
                break;
            }
            if (strcmp(arg, "--freq") == 0) {
                if (freq != NULL) {
                    fprintf(stderr, "dampspec: error: --freq is given twice\n");
                    rc = 2;
                } else {
                    rc = parse_freq_list(next, &freq, &n_freq);
                }
            } else if (strcmp(arg, "--points") == 0) {
                rc = cli_parse_size(arg, next, &points);
                if (rc == 0 && (points < 2 || points > MAX_POINTS)) {
                    fprintf(stderr, "dampspec: error: --points = %s: must be a whole number from 2 to %d\n", next,
                            MAX_POINTS);
                    rc = 2;
                }
                grid_given = 1;
            } else if (strcmp(arg, "--phase") == 0) {
                if (strcmp(next, "in") == 0 || strcmp(next, "anti") == 0) {
                    anti_phase = next[0] == 'a';
                    phase_given = 1;
                } else {
                    fprintf(stderr, "dampspec: error: --phase = %s: must be in or anti\n", next);
                    rc = 2;
                }
            } else {
                double x;
                rc = cli_parse_double(arg, next, &x);
                if (rc == 0 && !(x > 0.0)) {
                    fprintf(stderr, "dampspec: error: %s = %s: must be a number > 0 (Hz)\n", arg, next);
                    rc = 2;
                }
                if (rc == 0) {
                    *(strcmp(arg, "--fmin") == 0 ? &fmin : &fmax) = x;
                }
                grid_given = 1;
            }
            i += 2;
            continue;
        }
        if (cli_flag_in(arg, input_only)) {
            rc = cli_not_applicable("frf", arg);
            break;
        }
        int took = cli_take_common(&c, argc, argv, &i);
        if (took < 0) {
            rc = 2;
        } else if (took == 0) {
            rc = cli_unknown_flag("frf", arg);
        }
    }
    if (rc == 0 && freq != NULL && grid_given) {
        fprintf(stderr, "dampspec: error: --freq and --fmin/--fmax/--points are alternatives: give one\n");
        rc = 2;
    }
    if (rc == 0 && freq == NULL && !(fmin < fmax)) {
        fprintf(stderr, "dampspec: error: --fmin = %g Hz must be below --fmax = %g Hz\n", fmin, fmax);
        rc = 2;
    }
    if (rc == 0 && (amp_given || vel_given) && !quasi) {
        fprintf(stderr, "dampspec: error: --%s applies with --quasi-linear (the road of the quasi-linear response)\n",
                vel_given ? "velocity" : "amplitude");
        rc = 2;
    }
    if (rc == 0 && quasi && amp_given == vel_given) {
        fprintf(stderr, "dampspec: error: --quasi-linear needs the road: give one of --amplitude A (m) or --velocity V "
                        "(m/s)%s\n",
                amp_given ? ", not both" : "");
        rc = 2;
    }
    if (rc == 0) {
        rc = cli_json_or_csv(&c);
    }
    if (rc == 0) {
        rc = cli_common_finish(&c);
    }
    if (rc == 0 && phase_given && c.model.n_wheels < 2) {
        fprintf(stderr, "dampspec: error: --phase applies to the half cars, not to --model %s\n",
                ds_model_kind_name(c.model.kind));
        rc = 2;
    }
    ds_error err;
    ds_error_clear(&err);
    if (rc == 0 && freq == NULL) {
        freq = malloc(points * sizeof *freq);
        if (freq == NULL) {
            fprintf(stderr, "dampspec: error: --points %zu: out of memory\n", points);
            rc = 1;
        } else if (ds_frf_log_grid(fmin, fmax, points, freq, &err) != DS_OK) {
            rc = cli_error(&err, 2);
        }
        n_freq = points;
    }
    ds_frf_point *pts = NULL;
    if (rc == 0) {
        pts = malloc(n_freq * sizeof *pts);
        if (pts == NULL) {
            fprintf(stderr, "dampspec: error: %zu frequencies: out of memory\n", n_freq);
            rc = 1;
        }
    }
    int linearised = 0;
    ql_extra ql = {.on = quasi};
    double *qbuf = NULL;
    if (rc == 0 && quasi) {
        qbuf = malloc(2 * n_freq * c.model.n_mounts * sizeof *qbuf);
        if (qbuf == NULL) {
            fprintf(stderr, "dampspec: error: %zu frequencies: out of memory\n", n_freq);
            rc = 1;
        }
        ql.law.law = vel_given ? DS_AMPLITUDE_VELOCITY : DS_AMPLITUDE_DISPLACEMENT;
        ql.law.amplitude = road_amp;
        ql.law.anti_phase = anti_phase;
        ql.v_amp = qbuf;
        ql.c_eq = qbuf + n_freq * c.model.n_mounts;
    }
    if (rc == 0) {
        ds_damper dampers[DS_MAX_MOUNTS];
        for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
            dampers[j] = c.dampers[j];
        }
        ds_status st = quasi ? ds_frf_quasilinear(&c.model, dampers, c.model.n_mounts, &ql.law, freq, n_freq, pts, qbuf,
                                                  qbuf + n_freq * c.model.n_mounts, &err)
                             : ds_frf_compute(&c.model, dampers, c.model.n_mounts, anti_phase, freq, n_freq, pts,
                                              &linearised, &err);
        if (st != DS_OK) {
            rc = cli_error(&err, err.code == DS_EINVAL ? 2 : 1);
        }
    }
    json_t *root = NULL;
    if (rc == 0) {
        root = ds_json_frf_doc(&c.model, &c.damper, pts, n_freq, linearised, anti_phase);
        if (root == NULL) {
            fprintf(stderr, "dampspec: error: out of memory building the response\n");
            rc = 1;
        }
    }
    if (rc == 0) {
        if (quasi && ds_json_frf_quasilinear(root, &c.model, &ql.law, ql.v_amp, ql.c_eq, n_freq) != 0) {
            fprintf(stderr, "dampspec: error: out of memory building the response\n");
            rc = 1;
        }
    }
    if (rc == 0) {
        cli_add_mount_dampers_json(&c, root);
        add_body_points(&c.model, pts, n_freq, body_point, n_body_points, root);
        column cols[MAX_COLS];
        size_t ncols = 0;
        flatten("", root, cols, &ncols);
        if (c.json) {
            char *text = ds_json_dumps(root, 2);
            if (text == NULL) {
                fprintf(stderr, "dampspec: error: out of memory writing JSON\n");
                rc = 1;
            } else {
                printf("%s\n", text);
                free(text);
            }
        } else if (c.csv_path != NULL) {
            rc = write_csv(c.csv_path, &c.model, root, cols, ncols, &ql);
        } else {
            print_table(&c, root, cols, ncols, linearised, anti_phase, &ql);
        }
    }
    json_decref(root);
    free(qbuf);
    free(pts);
    free(freq);
    cli_common_free(&c);
    return rc;
}
