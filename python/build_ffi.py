#!/usr/bin/python3
"""build_ffi.py: compile the dampspec Python package's C glue, dampspec/_dampspec_ffi (cffi, API mode),
against libdampspec's headers and shared library. Struct layouts come from the compiler (the "...;"
declarations below), so the package follows the headers instead of copying them.

usage: build_ffi.py INCLUDE_DIR LIBRARY_DIR OUT_DIR
"""
import os
import sys

import cffi

CDEF = r"""
typedef int... ds_status;
typedef int... ds_model_kind;
typedef int... ds_sweep_law;
typedef int... ds_amplitude_law;
typedef int... ds_spectral_method;
#define DS_MAX_MOUNTS ...
typedef struct { ds_status code; char param[...]; double value; int has_value; char msg[...]; ...; } ds_error;
typedef struct { ...; } ds_vehicle;
typedef struct { ds_model_kind kind; size_t dof; size_t n_mounts; ...; } ds_model;
typedef struct { ...; } ds_damper;
typedef struct { int anti_phase; double amplitude; ...; } ds_road;
typedef struct { double duration; double rate; ...; } ds_sim_options;
typedef struct { size_t n; size_t n_ch; double rate; const char *name[...]; const char *unit[...]; double *data; ...; } ds_channels;
typedef struct { ...; } ds_modes;
typedef struct { ...; } ds_frf_point;
typedef struct { ...; } ds_step_metrics;
typedef struct { ...; } ds_spectral_options;
typedef struct { ...; } ds_bands;
typedef struct { ds_spectral_options spectral; ds_bands bands; size_t max_crossings; ...; } ds_sweep_options;
typedef struct { ds_channels *run; ...; } ds_sweep_result;
typedef struct json_t json_t;
#define DS_DOE_MAX_FACTORS ...
#define DS_METRICS_MAX ...
typedef struct { ...; } ds_doe_factor;
typedef struct { ...; } ds_metric;
typedef struct { int center; unsigned threads; ...; } ds_doe_options;
typedef struct { ...; } ds_doe_result;

const char *ds_version(int *major, int *minor, int *patch);
ds_status ds_init(ds_error *err);
void ds_vehicle_default(ds_vehicle *v, ds_model_kind kind);
ds_status ds_vehicle_set(ds_vehicle *v, const char *name, double value, ds_error *err);
ds_status ds_model_kind_parse(const char *text, ds_model_kind *kind, ds_error *err);
ds_status ds_model_build(ds_model *model, const ds_vehicle *v, ds_error *err);
ds_status ds_damper_spec_parse(const char *text, ds_damper *d, ds_error *err);
ds_status ds_modes_compute(const ds_model *model, const ds_damper dampers[], size_t n_dampers, ds_modes *out,
                           ds_error *err);
ds_status ds_frf_log_grid(double fmin_hz, double fmax_hz, size_t n, double f_hz[], ds_error *err);
ds_status ds_frf_compute(const ds_model *model, const ds_damper dampers[], size_t n_dampers, int anti_phase,
                         const double f_hz[], size_t n, ds_frf_point out[], int *linearised, ds_error *err);
ds_status ds_road_step(ds_road *r, double amplitude, double ramp, ds_error *err);
ds_status ds_road_sweep(ds_road *r, double f0_hz, double f1_hz, double sweep_time, ds_sweep_law law,
                        ds_amplitude_law amplitude_law, double amplitude_or_velocity, ds_error *err);
void ds_sim_options_default(ds_sim_options *opt);
ds_status ds_simulate(const ds_model *model, const ds_damper dampers[], size_t n_dampers, const ds_road *road,
                      const ds_sim_options *opt, ds_channels **out, ds_error *err);
void ds_channels_free(ds_channels *ch);
ds_status ds_step_metrics_compute(const ds_model *model, const ds_channels *ch, double amplitude,
                                  ds_step_metrics *out, ds_error *err);
double ds_metrics_sweep_duration(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                 const ds_road *road);
ds_status ds_spectral_method_parse(const char *text, ds_spectral_method *method, ds_error *err);
ds_status ds_bandrms_parse(const char *text, ds_bands *bands, ds_error *err);
void ds_sweep_options_default(ds_sweep_options *opt);
ds_status ds_sweep_run(const ds_model *m, const ds_damper dampers[], size_t n_dampers, const ds_road *road,
                       const ds_sim_options *sim, const ds_sweep_options *opt, ds_sweep_result **out,
                       ds_error *err);
void ds_sweep_result_free(ds_sweep_result *r);

json_t *ds_json_input(const ds_model *model, const ds_road *r, const ds_sim_options *sim, size_t samples);
json_t *ds_json_modes_doc(const ds_model *model, const ds_damper *damper, const ds_modes *modes);
json_t *ds_json_frf_doc(const ds_model *model, const ds_damper *damper, const ds_frf_point pts[], size_t n,
                        int linearised, int anti_phase);
json_t *ds_json_simulate_doc(const ds_model *model, const ds_damper *damper, const ds_road *road,
                             const ds_sim_options *sim, const ds_channels *ch, const ds_step_metrics *metrics);
json_t *ds_json_sweep(const ds_model *model, const ds_damper *damper, json_t *input, const ds_sweep_result *r);
ds_status ds_doe_factor_parse(const char *text, ds_model_kind kind, ds_doe_factor *f, ds_error *err);
ds_status ds_doe_factors_check(const ds_doe_factor f[], size_t k, ds_error *err);
size_t ds_metrics_default(const ds_model *model, const ds_road *road, ds_metric out[], size_t cap);
ds_status ds_metric_grammar_parse_run(const char *text, const ds_model *model, const ds_road *road, ds_metric *m,
                                      ds_error *err);
void ds_doe_options_default(ds_doe_options *opt);
ds_status ds_doe_simulate_mounts(const ds_doe_factor f[], size_t k, const ds_vehicle *base_vehicle,
                                 const ds_damper base_dampers[], size_t n_dampers, const ds_road *road,
                                 const ds_sim_options *sim, const ds_metric responses[], size_t n_responses,
                                 const ds_doe_options *opt, ds_doe_result **out, ds_error *err);
void ds_doe_result_free(ds_doe_result *r);
size_t ds_damper_spec_format(const ds_damper *d, char *buf, size_t len);
json_t *ds_json_doe(ds_model_kind kind, const char *base_damper, json_t *input, const ds_doe_result *r);
char *ds_json_dumps(const json_t *root, int indent);
void json_decref(json_t *json);
void free(void *p);
#define DS_DESIGN_MAX_FREE ...
#define DS_DESIGN_MAX_SPEC ...
#define DS_DESIGN_MAX_TARGETS ...
typedef int... ds_design_goal;
typedef struct { ...; } ds_design_metric;
typedef struct { ...; } ds_design_target;
typedef struct { char name[...]; ds_road road; ds_sim_options sim; ...; } ds_design_load;
typedef struct { ds_vehicle vehicle; ds_damper base; ds_doe_factor free[...]; size_t n_free;
                 ds_design_load loads[...]; size_t n_loads; ds_design_target targets[...]; size_t n_targets;
                 ds_design_goal goal; ds_design_metric objective[2]; size_t pareto_points;
                 double spec_velocities[...]; size_t n_spec; unsigned long seed; size_t budget;
                 unsigned threads; ...; } ds_design_problem;
typedef struct { ds_status status; ...; } ds_design_result;
typedef struct { const ds_model *model; const ds_damper *base; const char *const *load_names;
                 const ds_road *roads; size_t n_loads; int allow_modal; int suggest; ...; } ds_metric_context;
void ds_design_problem_init(ds_design_problem *p);
ds_status ds_design_free_parse(const char *text, ds_model_kind kind, ds_doe_factor *f, ds_error *err);
ds_status ds_design_target_parse(const char *what, const char *text, const ds_metric_context *ctx,
                                 ds_design_target *out, ds_error *err);
ds_status ds_metric_grammar_parse(const char *text, const ds_metric_context *ctx, ds_design_metric *out,
                                  ds_error *err);
ds_status ds_design_check(const ds_design_problem *p, ds_error *err);
ds_status ds_design_run(const ds_design_problem *p, ds_design_result **out, ds_error *err);
json_t *ds_design_json(const ds_design_problem *p, const ds_design_result *r);
int ds_glue_design_goal(const char *word);
int ds_glue_road_kind(const ds_road *r);
void ds_glue_set_spectral(ds_spectral_options *o, ds_spectral_method method, size_t nfft, double overlap);
int ds_glue_is_sweep_method(ds_spectral_method method);
"""

SOURCE = r"""
#include <stdlib.h>
#include <string.h>
#include <dampspec/dampspec.h>
#include <dampspec/design_io.h>
#include <dampspec/json.h>
#include <dampspec/json_doc.h>
#include <dampspec/metric.h>

/* Field access cffi cannot express by name on a partly declared struct. */
static void ds_glue_set_spectral(ds_spectral_options *o, ds_spectral_method method, size_t nfft, double overlap)
{
    o->method = method;
    if (nfft > 0) {
        o->nfft = nfft;
    }
    if (overlap >= 0) {
        o->overlap = overlap;
    }
}

/* DS_DESIGN_MINIMIZE / MAXIMIZE / PARETO for "minimize" / "maximize" / "pareto", else FEASIBLE. */
static int ds_glue_design_goal(const char *word)
{
    return strcmp(word, "minimize") == 0   ? DS_DESIGN_MINIMIZE
           : strcmp(word, "maximize") == 0 ? DS_DESIGN_MAXIMIZE
           : strcmp(word, "pareto") == 0   ? DS_DESIGN_PARETO
                                           : DS_DESIGN_FEASIBLE;
}

/* 0 step, 1 sweep, 2 any other road (the CLI names a lone load case after its kind). */
static int ds_glue_road_kind(const ds_road *r)
{
    return r->kind == DS_ROAD_STEP ? 0 : r->kind == DS_ROAD_SWEEP ? 1 : 2;
}

static int ds_glue_is_sweep_method(ds_spectral_method method)
{
    return method == DS_SPECTRAL_SWEEP;
}
"""


def main():
    if len(sys.argv) != 4:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    include_dir, library_dir, out_dir = (os.path.abspath(a) for a in sys.argv[1:])
    ffi = cffi.FFI()
    ffi.cdef(CDEF)
    ffi.set_source("dampspec._dampspec_ffi", SOURCE, include_dirs=[include_dir], library_dirs=[library_dir],
                   runtime_library_dirs=[library_dir], libraries=["dampspec", "jansson"],
                   extra_compile_args=["-std=c17", "-D_POSIX_C_SOURCE=200809L"])
    os.makedirs(out_dir, exist_ok=True)
    ffi.compile(tmpdir=out_dir, verbose=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
