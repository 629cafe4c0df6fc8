/* study_yaml_cases.c: the study file's named load cases (step, sweep, profile; recording and phase).
 * SPDX-License-Identifier: MIT */
#include "study_yaml_impl.h"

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
        return sy_fail(c, st, at, path, NAN, "profile file: %s", e.msg);
    }
    if (ds_road_profile(&out->road, t, y, n, &e) != DS_OK) {
        free(t);
        free(y);
        return sy_fail(c, DS_EPARSE, at, path, NAN, "profile file '%s': %s", file, e.msg);
    }
    out->profile_t = t;
    out->profile_y = y;
    return DS_OK;
}

static ds_status parse_sweep_spec(const pctx *c, const yaml_node_t *v, const char *path, double f[3])
{
    if (v->type == YAML_SEQUENCE_NODE) {
        size_t k;
        return sy_get_list(c, v, path, 3, 3, f, &k);
    }
    if (v->type == YAML_SCALAR_NODE) {
        char buf[128];
        snprintf(buf, sizeof buf, "%s", sy_scalar(v));
        char *a = buf, *b = strchr(a, ':'), *d = b ? strchr(b + 1, ':') : NULL;
        if (b != NULL && d != NULL) {
            *b = '\0';
            *d = '\0';
            if (sy_parse_double_text(a, &f[0]) && sy_parse_double_text(b + 1, &f[1]) &&
                sy_parse_double_text(d + 1, &f[2])) {
                return DS_OK;
            }
        }
    }
    return sy_fail(c, DS_EINVAL, v, path, NAN, "expected F0:F1:T (start Hz, end Hz, duration s), e.g. 0.1:20:200");
}

/* `road: iso8608:CLASS` or `road: psd:GD0[,W]` with `speed` [m/s] (default 20) and `seed` (default 1): the
 * CLI's --road on one track (the band 0.011-2.83 cycles/m, 64 lines per octave, a 2 s fade-in). */
static ds_status parse_random_road(const pctx *c, const yaml_node_t *n, const char *path, const yaml_node_t *road,
                                   ds_study_case *out)
{
    char full[160];
    sy_join(full, sizeof full, path, "road");
    const char *text = road->type == YAML_SCALAR_NODE ? sy_scalar(road) : "";
    double gd0 = NAN, w = 2.0;
    ds_error e;
    if (strncmp(text, "iso8608:", 8) == 0) {
        if (ds_iso8608_class_gd0(text + 8, &gd0, &e) != DS_OK) {
            return sy_fail(c, DS_EINVAL, road, full, NAN, "'%s': ISO 8608 classes are A to H", text);
        }
    } else if (strncmp(text, "psd:", 4) == 0) {
        char *end = NULL;
        gd0 = strtod(text + 4, &end);
        if (end != NULL && *end == ',') {
            w = strtod(end + 1, &end);
        }
        if (end == NULL || *end != '\0' || !(gd0 > 0.0) || !(w > 0.0) || !isfinite(gd0) || !isfinite(w)) {
            return sy_fail(c, DS_EINVAL, road, full, NAN, "'%s': expected psd:GD0[,W] with Gd(n0) > 0 m^3, W > 0",
                           text);
        }
    } else {
        return sy_fail(c, DS_EINVAL, road, full, NAN,
                       "'%s' is not a road (accepted: iso8608:A..H, psd:GD0[,W])", text);
    }
    double speed = 20.0, seed = 1.0;
    ds_status st = sy_get_number(c, n, path, "speed", 0, POSITIVE, "m/s", &speed, NULL);
    if (st == DS_OK) {
        st = sy_get_number(c, n, path, "seed", 0, NONNEG, "", &seed, NULL);
    }
    if (st == DS_OK && (seed != floor(seed) || seed > 4294967295.0)) {
        sy_join(full, sizeof full, path, "seed");
        st = sy_fail(c, DS_EINVAL, sy_map_find(c, n, "seed"), full, seed, "= %g: must be an integer 0 to 4294967295",
                     seed);
    }
    if (st != DS_OK) {
        return st;
    }
    if (ds_road_lines_alloc(gd0, w, 0.011, 2.83, speed, 2.0, 64, (unsigned long)seed, DS_TRACKS_IDENTICAL, 1.0,
                            &out->lines, &e) != DS_OK ||
        ds_road_random(&out->road, out->lines, &e) != DS_OK) {
        return sy_fail(c, e.code == DS_ENOMEM ? DS_ENOMEM : DS_EINVAL, road, full, NAN, "%s", e.msg);
    }
    return DS_OK;
}

/* `excitation: NAME` (the CLI's --excitation): which wheels the case drives, checked against the car. */
static ds_status parse_excitation(const pctx *c, const yaml_node_t *n, const char *path, const ds_vehicle *vehicle,
                                  ds_study_case *out)
{
    char text[32] = "";
    const yaml_node_t *where = NULL;
    ds_status st = sy_get_string(c, n, path, "excitation", 0, text, sizeof text, &where);
    if (st != DS_OK || where == NULL) {
        return st;
    }
    char full[160];
    sy_join(full, sizeof full, path, "excitation");
    ds_model model;
    ds_error e;
    ds_error_clear(&e);
    ds_excitation x = DS_EXCITE_ROAD;
    size_t wheel = 0;
    if (ds_model_build(&model, vehicle, &e) != DS_OK ||
        ds_model_excitation_parse(&model, text, &x, &wheel, &e) != DS_OK) {
        return sy_fail(c, DS_EINVAL, where, full, NAN, "%s", e.msg);
    }
    out->road.excitation = (int)x;
    out->road.excite_wheel = wheel;
    return DS_OK;
}

static ds_status parse_case(const pctx *c, const yaml_node_t *n, const char *path, const ds_vehicle *vehicle,
                            ds_study_case *out)
{
    static const char *const keys[] = {"step",  "ramp",    "sweep",    "sweep-law", "amplitude",   "velocity",
                                       "phase", "profile", "duration", "rate",      "substeps",    "input-order",
                                       "road",  "speed",   "seed",     "excitation"};
    ds_status st = sy_need_mapping(c, n, path);
    if (st == DS_OK) {
        st = sy_check_keys(c, n, path, keys, sizeof keys / sizeof keys[0]);
    }
    if (st != DS_OK) {
        return st;
    }
    yaml_node_t *step = sy_map_find(c, n, "step"), *sweep = sy_map_find(c, n, "sweep"),
                *prof = sy_map_find(c, n, "profile"), *road = sy_map_find(c, n, "road");
    int forms = (step != NULL) + (sweep != NULL) + (prof != NULL) + (road != NULL);
    if (forms != 1) {
        return sy_fail(c, DS_EINVAL, n, path, NAN,
                       forms == 0 ? "missing required field: give one of step, sweep, profile, road"
                                  : "give only one of step, sweep, profile, road");
    }
    if (road != NULL) {
        st = parse_random_road(c, n, path, road, out);
        if (st != DS_OK) {
            return st;
        }
    }
    ds_error e;
    char full[160];
    ds_sim_options_default(&out->sim);
    double default_duration = 5;
    if (step != NULL) {
        double a, ramp = 0;
        sy_join(full, sizeof full, path, "step");
        st = sy_get_bounded(c, n, path, "step", 1, ANY, DS_RANGE_HEIGHT_MIN, DS_RANGE_HEIGHT_MAX, "m", &a, NULL);
        if (st == DS_OK && a == 0) {
            st = sy_fail(c, DS_EINVAL, step, full, a, "= 0 m: a step height must be non-zero");
        }
        if (st == DS_OK) {
            st = sy_get_bounded(c, n, path, "ramp", 0, NONNEG, 0.0, DS_RANGE_TIME_MAX, "s", &ramp, NULL);
        }
        if (st == DS_OK && ds_road_step(&out->road, a, ramp, &e) != DS_OK) {
            st = sy_fail(c, DS_EINVAL, step, full, a, "%s", e.msg);
        }
    } else if (road != NULL) {
        default_duration = out->lines->fade + 30.0; /* 30 s of the road after its fade-in */
    } else if (sweep != NULL) {
        double f[3];
        sy_join(full, sizeof full, path, "sweep");
        st = parse_sweep_spec(c, sweep, full, f);
        if (st == DS_OK && !(f[0] > 0 && f[1] > f[0])) {
            st = sy_fail(c, DS_EINVAL, sweep, full, f[0], "F0 = %g Hz, F1 = %g Hz: must be 0 < F0 < F1", f[0], f[1]);
        }
        if (st == DS_OK && !(f[2] > 0)) {
            st = sy_fail(c, DS_EINVAL, sweep, full, f[2], "T = %g s: must be > 0", f[2]);
        }
        if (st == DS_OK && (f[0] < DS_RANGE_FREQ_MIN || f[1] > DS_RANGE_FREQ_MAX || f[2] > DS_RANGE_TIME_MAX)) {
            /* the CLI's --sweep ranges */
            st = sy_fail(c, DS_EINVAL, sweep, full, f[1],
                         "F0 = %g Hz, F1 = %g Hz, T = %g s: outside the accepted ranges (F0 >= %g Hz, F1 <= %g Hz, "
                         "T <= %g s)",
                         f[0], f[1], f[2], DS_RANGE_FREQ_MIN, DS_RANGE_FREQ_MAX, DS_RANGE_TIME_MAX);
        }
        ds_sweep_law law = DS_SWEEP_LOG;
        char text[32] = "log";
        const yaml_node_t *where = NULL;
        if (st == DS_OK) {
            st = sy_get_string(c, n, path, "sweep-law", 0, text, sizeof text, &where);
        }
        if (st == DS_OK) {
            if (strcmp(text, "log") == 0) {
                law = DS_SWEEP_LOG;
            } else if (strcmp(text, "linear") == 0) {
                law = DS_SWEEP_LINEAR;
            } else {
                sy_join(full, sizeof full, path, "sweep-law");
                st = sy_fail(c, DS_EINVAL, where, full, NAN, "'%s' is not a sweep law (accepted: log, linear)", text);
            }
        }
        double amp = 0, vel = 0;
        int g_amp = 0, g_vel = 0;
        if (st == DS_OK) {
            st = sy_get_bounded(c, n, path, "amplitude", 0, POSITIVE, DS_RANGE_HEIGHT_MIN, DS_RANGE_HEIGHT_MAX, "m", &amp,
                                &g_amp);
        }
        if (st == DS_OK) {
            st = sy_get_bounded(c, n, path, "velocity", 0, POSITIVE, DS_RANGE_VEL_MIN, DS_RANGE_VEL_MAX, "m/s", &vel,
                                &g_vel);
        }
        if (st == DS_OK && g_amp + g_vel != 1) {
            sy_join(full, sizeof full, path, g_amp ? "velocity" : "amplitude");
            st = sy_fail(c, DS_EINVAL, n, full, NAN,
                         g_amp ? "give amplitude [m] or velocity [m/s], not both"
                               : "missing required field: a sweep needs amplitude [m] or velocity [m/s]");
        }
        if (st == DS_OK &&
            ds_road_sweep(&out->road, f[0], f[1], f[2], law, g_vel ? DS_AMPLITUDE_VELOCITY : DS_AMPLITUDE_DISPLACEMENT,
                          g_vel ? vel : amp, &e) != DS_OK) {
            sy_join(full, sizeof full, path, "sweep");
            st = sy_fail(c, DS_EINVAL, sweep, full, NAN, "%s", e.msg);
        }
        default_duration = f[2] + 3;
    } else {
        sy_join(full, sizeof full, path, "profile");
        if (prof->type != YAML_SCALAR_NODE || sy_scalar(prof)[0] == '\0') {
            return sy_fail(c, DS_EINVAL, prof, full, NAN, "expected a CSV file path, got %s", sy_type_name(prof));
        }
        sy_resolve_path(c, sy_scalar(prof), out->profile_path, sizeof out->profile_path);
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
    st = sy_get_string(c, n, path, "phase", 0, phase, sizeof phase, &where);
    if (st == DS_OK) {
        if (strcmp(phase, "anti") == 0) {
            out->road.anti_phase = 1;
        } else if (strcmp(phase, "in") != 0) {
            sy_join(full, sizeof full, path, "phase");
            st = sy_fail(c, DS_EINVAL, where, full, NAN, "'%s' is not a phase (accepted: in, anti)", phase);
        }
    }
    if (st == DS_OK) {
        st = parse_excitation(c, n, path, vehicle, out);
    }
    out->sim.duration = default_duration > 0 ? default_duration : 5;
    if (st == DS_OK) {
        st = sy_get_bounded(c, n, path, "duration", 0, POSITIVE, 0.0, DS_RANGE_TIME_MAX, "s", &out->sim.duration, NULL);
    }
    if (st == DS_OK) {
        st = sy_get_bounded(c, n, path, "rate", 0, POSITIVE, DS_RANGE_RATE_MIN, DS_RANGE_RATE_MAX, "Hz", &out->sim.rate,
                            NULL);
    }
    /* The CLI's --substeps N (1 to 1e6) and --input-order 1|3|5 (sim.h), same ranges as there. */
    size_t k = out->sim.substeps;
    if (st == DS_OK) {
        st = sy_get_count(c, n, path, "substeps", 1, 1000000, &k);
        out->sim.substeps = (unsigned)k;
    }
    k = out->sim.input_order;
    if (st == DS_OK) {
        st = sy_get_count(c, n, path, "input-order", 1, 5, &k);
    }
    if (st == DS_OK && k != 1 && k != 3 && k != 5) {
        sy_join(full, sizeof full, path, "input-order");
        st = sy_fail(c, DS_EINVAL, sy_map_find(c, n, "input-order"), full, (double)k,
                     "= %zu: must be 1, 3 or 5 (road polynomial degree inside a step)", k);
    }
    out->sim.input_order = (unsigned)k;
    return st;
}

ds_status sy_parse_cases(const pctx *c, const yaml_node_t *n, ds_study *s)
{
    ds_status st = sy_need_mapping(c, n, "load_cases");
    if (st != DS_OK) {
        return st;
    }
    size_t count = (size_t)(n->data.mapping.pairs.top - n->data.mapping.pairs.start);
    if (count > DS_STUDY_MAX_CASES) {
        return sy_fail(c, DS_EINVAL, n, "load_cases", (double)count, "%zu load cases: at most %d are accepted", count,
                       DS_STUDY_MAX_CASES);
    }
    for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
        yaml_node_t *k = sy_node_at(c, p->key);
        if (k->type != YAML_SCALAR_NODE || !sy_good_name(sy_scalar(k))) {
            return sy_fail(c, DS_EINVAL, k, "load_cases", NAN,
                           "load case names are 1 to %d letters, digits, '_', '-' or '.'", DS_STUDY_NAME_MAX - 1);
        }
        if (ds_study_find_case(s, sy_scalar(k)) != NULL) {
            return sy_fail(c, DS_EINVAL, k, "load_cases", NAN, "load case '%s' given twice", sy_scalar(k));
        }
        ds_study_case *lc = &s->cases[s->n_cases];
        memset(lc, 0, sizeof *lc);
        snprintf(lc->name, sizeof lc->name, "%s", sy_scalar(k));
        char path[128];
        sy_join(path, sizeof path, "load_cases", lc->name);
        st = parse_case(c, sy_node_at(c, p->value), path, &s->vehicle, lc);
        s->n_cases++; /* counted even on failure so ds_study_free releases its profile */
        if (st != DS_OK) {
            return st;
        }
    }
    return DS_OK;
}
