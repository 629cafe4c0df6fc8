/* study_yaml.c: reads a study file (YAML via libyaml's document API) into a ds_study, checking every key,
 * type and range, and reporting FILE:LINE:COLUMN plus the key's path ("dampers.soft.rebound.knee");
 * also holds the built-in default study (the thesis workflow on its reference quarter car). This part has
 * the default study, the root and output blocks and the entry points; the rest is in study_yaml_*.c.
 * SPDX-License-Identifier: MIT */
#include "study_yaml_impl.h"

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
    "# `profile: FILE.csv` (time,height); `road: iso8608:A..H` or `psd:GD0[,W]` (a random road,\n"
    "# with `speed` [m/s] and `seed`). `duration` [s] and `rate` [Hz] set the recording,\n"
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
    "  rough_road:\n"
    "    road: iso8608:C     # ISO 8608 class C (average road), harmonic superposition, seed 1\n"
    "    speed: 20           # [m/s]\n"
    "    duration: 32        # 2 s fade-in, then 30 s of road\n"
    "    rate: 500\n"
    "\n"
    "analyses:\n"
    "  modes: true           # poles, natural frequencies, damping ratios (dampers linearised at v = 0)\n"
    "  frf:                  # analytic frequency response of the linearised car\n"
    "    fmin: 0.1\n"
    "    fmax: 20\n"
    "    points: 150         # log-spaced: 65 per decade resolve every peak; results.json stays small\n"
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
    "  ride:                 # every damper on the rough road: ISO 2631-1 comfort, road holding\n"
    "    load_case: rough_road\n"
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

/* ---- output --------------------------------------------------------------------------------------- */

static ds_status parse_output(const pctx *c, const yaml_node_t *n, ds_study *s)
{
    static const char *const keys[] = {"folder", "formats", "histories"};
    static const char *const formats[] = {"png", "svg", "csv"};
    ds_status st = sy_need_mapping(c, n, "output");
    if (st == DS_OK) {
        st = sy_check_keys(c, n, "output", keys, 3);
    }
    if (st == DS_OK) {
        st = sy_get_bool(c, n, "output", "histories", &s->output_histories);
    }
    if (st == DS_OK) {
        st = sy_get_string(c, n, "output", "folder", 0, s->output_folder, sizeof s->output_folder, NULL);
    }
    if (st == DS_OK && s->output_folder[0] == '\0') {
        st = sy_fail(c, DS_EINVAL, sy_map_find(c, n, "folder"), "output.folder", NAN, "must not be empty");
    }
    yaml_node_t *f = sy_map_find(c, n, "formats");
    if (st != DS_OK || f == NULL) {
        return st;
    }
    if (f->type != YAML_SEQUENCE_NODE) {
        return sy_fail(c, DS_EINVAL, f, "output.formats", NAN, "expected a list like [png, svg, csv], got %s",
                       sy_type_name(f));
    }
    s->output_formats = 0;
    for (yaml_node_item_t *it = f->data.sequence.items.start; it < f->data.sequence.items.top; it++) {
        yaml_node_t *x = sy_node_at(c, *it);
        char item[64];
        snprintf(item, sizeof item, "output.formats[%zu]", (size_t)(it - f->data.sequence.items.start));
        size_t i = 0;
        while (x->type == YAML_SCALAR_NODE && i < 3 && strcmp(sy_scalar(x), formats[i]) != 0) {
            i++;
        }
        if (x->type != YAML_SCALAR_NODE || i == 3) {
            const char *word = x->type == YAML_SCALAR_NODE ? sy_scalar(x) : "?";
            char tail[200];
            sy_hint(tail, sizeof tail, word, formats, 3, "accepted");
            return sy_fail(c, DS_EINVAL, x, item, NAN,
                           "'%s' is not an output format%s; results.json and report.html are always written", word,
                           tail);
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
    s->analyses.sweep_overlap = 0.5; /* spectral.h defaults: Hann, no detrending */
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
        return sy_fail(c, DS_EINVAL, NULL, "", NAN, "the study is empty: it needs at least vehicle, dampers, analyses");
    }
    ds_status st = sy_need_mapping(c, root, "");
    if (st == DS_OK) {
        st = sy_check_keys(c, root, "", keys, sizeof keys / sizeof keys[0]);
    }
    if (st == DS_OK) {
        st = sy_get_string(c, root, "", "title", 0, s->title, sizeof s->title, NULL);
    }
    if (st == DS_OK) {
        st = sy_get_string(c, root, "", "description", 0, s->description, sizeof s->description, NULL);
    }
    if (st == DS_OK) {
        st = sy_get_number(c, root, "", "max-memory", 0, POSITIVE, "bytes", &s->max_memory, NULL);
    }
    static const char *const required[] = {"vehicle", "dampers", "analyses"};
    for (size_t i = 0; st == DS_OK && i < 3; i++) {
        if (sy_map_find(c, root, required[i]) == NULL) {
            st = sy_fail(c, DS_EINVAL, root, required[i], NAN, "missing required field '%s'", required[i]);
        }
    }
    if (st == DS_OK) {
        st = sy_parse_vehicle(c, sy_map_find(c, root, "vehicle"), &s->vehicle);
    }
    if (st == DS_OK) {
        st = sy_parse_dampers(c, sy_map_find(c, root, "dampers"), s);
    }
    yaml_node_t *lc = sy_map_find(c, root, "load_cases");
    if (st == DS_OK && lc != NULL) {
        st = sy_parse_cases(c, lc, s);
    }
    if (st == DS_OK) {
        st = sy_parse_analyses(c, sy_map_find(c, root, "analyses"), s);
    }
    yaml_node_t *out = sy_map_find(c, root, "output");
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
        ds_road_lines_free(study->cases[i].lines);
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
