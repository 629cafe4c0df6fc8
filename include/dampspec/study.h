/* study.h: a study file (YAML, read with libyaml): the vehicle, its named candidate dampers, named load
 * cases, the analyses to run and the output folder, with the same names as the CLI flags (docs/examples.md).
 * Bad input is reported as FILE:LINE:COLUMN plus the key's path in the study ("dampers.soft.rebound.knee").
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_STUDY_H
#define DAMPSPEC_STUDY_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/plausibility.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_STUDY_NAME_MAX 64      /* longest damper / load-case name, with the NUL */
#define DS_STUDY_TEXT_MAX 512     /* longest free text (title, description, paths), with the NUL */
#define DS_STUDY_MAX_DAMPERS 12   /* most named dampers in one study */
#define DS_STUDY_MAX_CASES 8      /* most named load cases */
#define DS_STUDY_MAX_RATIOS 32    /* most mass ratios of a matching analysis */
#define DS_STUDY_MAX_BANDS 8      /* most frequency sectors */
#define DS_STUDY_MAX_FREQ 1000    /* most frequencies of an frf `freq:` list */
#define DS_STUDY_MAX_RESPONSES 32 /* most metric names a comparison lists */
#define DS_STUDY_METRIC_MAX 96    /* longest metric name (metrics.h grammar), with the NUL */

/* One named damper curve; the same curve sits at every mount of the model. */
typedef struct ds_study_damper {
    char name[DS_STUDY_NAME_MAX];
    ds_damper damper;                   /* the curve */
    char table_path[DS_STUDY_TEXT_MAX]; /* resolved CSV path if given as `table:`, else "" */
} ds_study_damper;

/* One named load case: a road input and how long / how finely to record it. */
typedef struct ds_study_case {
    char name[DS_STUDY_NAME_MAX];
    ds_road road;                         /* a profile borrows profile_t / profile_y below */
    ds_sim_options sim;                   /* duration [s], rate [Hz] (defaults: 5 s; sweeps T + 3 s; 1000 Hz),
                                             substeps, input-order (the CLI's defaults, sim.h) */
    double *profile_t, *profile_y;        /* owned by the study for `profile:` cases, else NULL */
    char profile_path[DS_STUDY_TEXT_MAX]; /* resolved CSV path of a profile, else "" */
    ds_road_lines *lines;                 /* owned by the study for `road:` cases (ISO 8608 / psd), else NULL */
} ds_study_case;

/* The analyses, each off unless the study names it (`modes: true`, `frf: {...}`, ...). */
typedef struct ds_study_analyses {
    int modes;                          /* poles and modes of every damper's linearisation */
    int frf;                            /* frequency response of every damper's linearisation */
    double frf_fmin_hz, frf_fmax_hz;    /* [Hz], default 0.1 and 20 */
    size_t frf_points;                  /* log-spaced points, default 300 */
    int frf_anti;                       /* `phase: anti`: half cars, second wheel driven with -y (roll) */
    size_t n_frf_freq;                  /* `freq: [F, ...]` (the CLI's --freq) instead of the log grid; 0 none */
    double frf_freq[DS_STUDY_MAX_FREQ]; /* [Hz], > 0 */
    int step;                           /* every damper on a step load case, overlaid, with step metrics */
    char step_case[DS_STUDY_NAME_MAX];  /* load case name (must be a step) */
    int sweep;                          /* every damper on a sweep: band RMS per sector, estimated Bode */
    char sweep_case[DS_STUDY_NAME_MAX]; /* load case name (must be a sweep) */
    size_t n_bands;                     /* sectors: bands[i] .. bands[i+1], default 0, 1, 3, 8, 15 Hz */
    double bands[DS_STUDY_MAX_BANDS + 1];
    int sweep_welch;   /* `estimator: welch` (default sweep: whole-record spectra) */
    size_t sweep_nfft; /* `nfft`: Welch segment length (0 = spectral.h default 8192) */
    double sweep_overlap; /* `overlap`: Welch segment overlap fraction, 0 <= x < 1 (default 0.5) */
    int sweep_window;     /* `window: hann|hamming|rect` (ds_window_kind, default hann) */
    int sweep_detrend;    /* `detrend: none|mean|linear` (ds_detrend_kind, default none) */
    int compare;       /* chosen dampers side by side on one load case, every metric */
    char compare_case[DS_STUDY_NAME_MAX];
    size_t n_compare; /* dampers compared (0 = all, in study order; first = baseline) */
    char compare_dampers[DS_STUDY_MAX_DAMPERS][DS_STUDY_NAME_MAX];
    size_t n_responses; /* metric names (metrics.h), 0 = the whole catalogue */
    char responses[DS_STUDY_MAX_RESPONSES][DS_STUDY_METRIC_MAX];
    int doe;                              /* 2^3 full factorial of knee curves: LS slope, HS slope, knee */
    char doe_case[DS_STUDY_NAME_MAX];     /* load case name (a sweep for band responses, or a step) */
    double doe_ls[2], doe_hs[2];          /* low / high levels of the slopes [N s/m] */
    double doe_knee[2];                   /* low / high knee velocity [m/s] */
    int doe_center;                       /* `center: true`: add the centre run (curvature) */
    int match;                            /* response matching of the reference damper for other masses */
    char match_damper[DS_STUDY_NAME_MAX]; /* reference damper name (default: the first damper) */
    int match_1dof;                       /* `method: 1dof` (default 2dof) */
    size_t n_ratios;                      /* sprung-mass ratios m_s'/m_s (`new-ms: [M, ...]` kg, the CLI's
                                             --new-ms, is read as M / the study car's sprung mass) */
    double ratios[DS_STUDY_MAX_RATIOS];
    int ride;                            /* every damper on a random-road case: ISO 2631-1 comfort, DLC */
    char ride_case[DS_STUDY_NAME_MAX];   /* load case name (must be a `road:` case) */
    int vary;                            /* modes while one vehicle parameter varies */
    char vary_param[16];                 /* CLI short name ("ms", "ks", ...) */
    double vary_from, vary_to;           /* range in the parameter's unit */
    size_t vary_points;                  /* >= 2, default 21 */
    char vary_damper[DS_STUDY_NAME_MAX]; /* damper used (default: the first damper) */
    int vary_log;                        /* `spacing: log` (default linear) */
    int vary_keep_body;                  /* `keep-body: true`: re-match the body pole at every point */
    /* `design:` the words of `dampspec design` (design.h, metric.h):
     *   design: {base: DAMPER, free: [cs=500:8000, ...], targets: ['body.zeta = 0.3', ...],
     *            minimize: METRIC | maximize: METRIC | pareto: [M1, M2], points: N,
     *            load_cases: [NAME, ...] (default every load case), spec_velocities: [0.05, ...],
     *            seed: N, budget: N}
     * free variables, targets and metrics are checked when the study is read (file:line:column). */
    int design;
    char design_base[DS_STUDY_NAME_MAX];       /* base damper (default: the first damper) */
    size_t n_design_free;
    char design_free[10][64];                  /* "NAME=LO:HI" */
    size_t n_design_targets;
    char design_targets[32][160];              /* "METRIC OP VALUE [+- X%]" */
    int design_goal;                           /* 0 none, 1 minimize, 2 maximize, 3 pareto */
    char design_objective[2][DS_STUDY_METRIC_MAX + 64];
    size_t design_points;                      /* Pareto points (default 10) */
    size_t n_design_loads;                     /* 0 = every load case */
    char design_loads[8][DS_STUDY_NAME_MAX];
    size_t n_design_spec;                      /* 0 = the default spec velocities */
    double design_spec[32];                    /* [m/s] */
    unsigned long design_seed;                 /* default 1 */
    size_t design_budget;                      /* default 600 */
} ds_study_analyses;

/* Output formats, a bit set. results.json and report.html are always written. */
#define DS_STUDY_OUT_PNG 1u
#define DS_STUDY_OUT_SVG 2u
#define DS_STUDY_OUT_CSV 4u

typedef struct ds_study {
    char title[DS_STUDY_TEXT_MAX];       /* `title:` (default "dampspec study") */
    char description[DS_STUDY_TEXT_MAX]; /* `description:` free text, shown in the report */
    char source[DS_STUDY_TEXT_MAX];      /* the file it came from, or "built-in default study" */
    ds_vehicle vehicle;                  /* `vehicle:` model and parameters (defaults: thesis reference car) */
    size_t n_dampers;
    ds_study_damper dampers[DS_STUDY_MAX_DAMPERS];
    size_t n_cases;
    ds_study_case cases[DS_STUDY_MAX_CASES];
    ds_study_analyses analyses;
    char
        output_folder[DS_STUDY_TEXT_MAX]; /* `output.folder`, default "dampspec-out" (relative to the current folder) */
    unsigned output_formats;              /* `output.formats`, default PNG | CSV (SVG on request) */
    int output_histories;                 /* `output.histories`: 1 writes every run's full-rate channels as
                                             CSV (step_<damper>.csv, sweep_<damper>.csv); default 0 */
    double max_memory;                    /* `max-memory:` budget of every up-front estimate [bytes] (budget.h,
                                             the CLI's --max-memory); 0 = DS_BUDGET_DEFAULT_BYTES. Copied into
                                             every load case's sim.max_bytes */
} ds_study;

/* Parse a study from YAML text of len bytes. file names the text in messages ("study.yaml");
 * base_dir (may be NULL = ".") resolves relative table and profile paths.
 * Returns a new study (free with ds_study_free) or NULL with err filled:
 *   DS_EPARSE  YAML syntax error: msg "FILE:LINE:COLUMN: <libyaml's problem>";
 *   DS_EINVAL  unknown key (msg names it and the accepted keys, with "did you mean" only for a plausible
 *              typo: at most a third of the word, 1 to 3 edits; a CLI option the study cannot carry yet
 *              says "not yet supported in study files; use the command line: dampspec CMD --FLAG"),
 *              missing required field (also an analysis given with an empty value), wrong type,
 *              value out of range; param is the key's path ("dampers.soft.rebound.knee") and msg starts
 *              with "FILE:LINE:COLUMN: <path>";
 *   DS_EIO / DS_EPARSE  a table or profile file that does not exist or does not parse (path named);
 *   DS_ENOMEM. */
DS_API ds_study *ds_study_parse(const char *text, size_t len, const char *file, const char *base_dir, ds_error *err);

/* Read and parse a study file (relative paths inside resolve against the file's folder). DS_EIO when
 * the file cannot be read; then as ds_study_parse. */
DS_API ds_study *ds_study_load(const char *path, ds_error *err);

/* The built-in default study: the thesis workflow on its reference quarter car (ds_study_default_text).
 * NULL only on DS_ENOMEM. */
DS_API ds_study *ds_study_default(ds_error *err);

/* The commented YAML text of the default study (what `dampspec init` writes). Static storage. */
DS_API const char *ds_study_default_text(void);

/* Frees the study and the profile samples it owns; NULL does nothing. */
DS_API void ds_study_free(ds_study *study);

/* The load case / damper of a name, or NULL. */
DS_API const ds_study_case *ds_study_find_case(const ds_study *study, const char *name);
DS_API const ds_study_damper *ds_study_find_damper(const ds_study *study, const char *name);

/* The plausibility warnings of a study (plausibility.h): each damper on the study's car, then each load
 * case's road. A warning's param names where it comes from ("damper soft", "load case sweep"); a
 * warning about the car alone (a body frequency) is given once, not once per damper. Statuses of
 * ds_plausibility_check; out untouched on failure. */
DS_API ds_status ds_study_plausibility(const ds_study *study, ds_warnings *out, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
