/* json.h: JSON output shared by the CLI and the study report, built on jansson, so every number has one
 * source of truth. Number policy: a finite double is a JSON real printed with the shortest text that
 * reads back exactly (15 significant digits if they round-trip through strtod, else 17), with a '.'
 * decimal point whatever the locale; NaN and +-Inf become JSON null (e.g. a rise time that never happened).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_JSON_H
#define DAMPSPEC_JSON_H

#include <stddef.h>

#include <jansson.h>

#include <dampspec/export.h>
#include <dampspec/compare.h>
#include <dampspec/freq.h>
#include <dampspec/model.h>
#include <dampspec/modes.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>
#include <dampspec/stepinfo.h>
#include <dampspec/sweep.h>
#include <dampspec/doe.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A new reference: json_real(x) for finite x, json_null() otherwise. NULL only if out of memory. */
DS_API json_t *ds_json_number(double x);

/* A new array of n numbers (policy above). */
DS_API json_t *ds_json_array(const double x[], size_t n);

/* Serialise root: keys in insertion order, numbers by the policy above; indent 0 = one line,
 * else pretty with that many spaces. Ends with no newline. malloc'd: free with free(). NULL on ENOMEM. */
DS_API char *ds_json_dumps(const json_t *root, int indent);

/* Write ds_json_dumps(root, 2) plus a newline to path atomically (path.tmp, then rename); on failure
 * no file named path is created or changed and the temporary is removed. DS_EIO names the path. */
DS_API ds_status ds_json_dump_file(const char *path, const json_t *root, ds_error *err);

/* {"model": "quarter2", "linearised": bool, "damping": [c per mount, N s/m],
 *  "modes": [{"label", "omega_n" [rad/s], "f_n" [Hz], "zeta", "oscillatory": bool,
 *             "pole": {"re", "im"} [rad/s], "energy": {"<coordinate>": share, ...}}]}.
 * model may be NULL: then no "model" key and energy is an array in coordinate order. New reference. */
DS_API json_t *ds_json_modes(const ds_model *model, const ds_modes *modes);

/* {"model": "quarter2", "linearised": bool, "frequency_hz": [...],
 *  "transmissibility": {"mag", "phase_deg"}  x / y of coordinate 0 (body; half cars: bounce) [m/m],
 *  "body_acceleration": {"mag", "phase_deg"} -w^2 x / y of coordinate 0 [(m/s^2)/m],
 *  "tyre_force": {"mag", "phase_deg"} [N/m] (absent for quarter1, which has no tyre),
 *  "travel": {"mag", "phase_deg"} [m/m],
 *  then every other coordinate k by its channel stem model->coord[k] ("wheel"; "roll", "left_wheel", ...)
 *  [m/m or rad/m] and "<stem>_acceleration"}. Half cars: tyre_force and travel are objects keyed by wheel
 *  or mount name ({"left": {"mag","phase_deg"}, "right": {...}}). Phases in degrees, (-180, 180].
 *  New reference; NULL on ENOMEM or a NULL model. */
DS_API json_t *ds_json_frf(const ds_model *model, const ds_frf_point pts[], size_t n, int linearised);

/* {"body": {"final", "peak", "peak_time", "overshoot_pct", "undershoot_pct", "rise_time", "settling_time",
 *           "settled": bool, "peak_acceleration", "peak_acceleration_time", "peak_jerk",
 *           "rms_acceleration"}, "wheel": {same keys}, ... one object per ds_step_body by its name,
 *  then for quarter cars "travel": {"min","max"} [m], "damper_velocity": {"min","max"} [m/s],
 *  "damper_force": {"min","max"} [N]; for half cars those three are objects keyed by mount name
 *  ("travel": {"left": {"min","max"}, "right": {...}}). New reference. */
DS_API json_t *ds_json_step_metrics(const ds_step_metrics *m);

/* Summary of every channel but "time" and the region channels: {"<name>": {"unit", "min", "max", "rms"}}
 * in channel order, plus for each region channel {"<name>": {"ls_rebound": share, ...}} (fraction of
 * samples in each region). Used for sweep and profile runs. New reference. */
DS_API json_t *ds_json_channel_summary(const ds_channels *ch);

/* The sweep analysis (sweep.h) as `dampspec sweep --json` prints it:
 * {"model", "damper": SPEC text of damper, "input": input (a new reference, stolen; may be NULL only on
 *  ENOMEM), "tfestimate": {"estimator", "input": channel, ["nfft", "overlap" for welch], "frequency_hz",
 *  "<channel>": {"mag" [unit/m], "phase_deg", ["coherence"]}...},
 *  "bands": [{"lo_hz", "hi_hz", "time_rms": {"<channel>": x}, "spectral_rms": {...}, "peak": {"<channel>":
 *  {"mag", "f_hz"}}, "samples", "damper_regions": {"ls_rebound": share, ...} (half cars: keyed by mount)}],
 *  "knee_crossings": [{["mount"], "t", "f_hz", "direction", "into"}],
 *  "leaves_low_speed": {"t", "f_hz", "crossings"} (half cars: keyed by mount)}.
 * New reference; NULL on ENOMEM (never a tree with keys missing) or a NULL argument. */
DS_API json_t *ds_json_sweep(const ds_model *model, const ds_damper *damper, json_t *input, const ds_sweep_result *r);

/* A two-level full factorial (doe.h) as `dampspec doe --json` prints it: {"model": kind's name,
 * "base_damper": SPEC text, "input": input (a new reference, stolen), "factors": [{"name", "label", "low",
 * "high", "unit"}], "columns": [names], "runs": [{"coded": [+-1 per column], "values": {factor: x},
 * "responses": {name: y}}], ["center": {"values", "responses", "curvature"}], "effects": {response:
 * [{"column", "effect", "magnitude", "normalised", "rank", "state", "reading"} in Pareto order]},
 * "undefined": {response: {"run" (from 1), "reason"}}}. New reference; NULL on ENOMEM or a NULL argument. */
DS_API json_t *ds_json_doe(ds_model_kind kind, const char *base_damper, json_t *input, const ds_doe_result *r);

/* The rows [first, first + n) of a comparison (compare.h): [{"name", "unit", "best_rule" ("lower" |
 * "none"), "relative_of" ("magnitude" | "value"), "values", "relative_pct", "best": NAME | null (null when
 * several tie), "best_all": [every tied best NAME]}]; values and relative_pct keyed by damper name when
 * keyed (the CLI's shape), else arrays in damper order (results.json). New reference; NULL on ENOMEM or a
 * bad range. */
DS_API json_t *ds_json_compare_rows(const ds_compare_result *r, size_t first, size_t n, int keyed);

/* `dampspec compare --json`: one load case (grouped 0): {"model", "input", "dampers": [{"name", "spec":
 * specs[d]}], "metrics": rows}; named load cases (grouped 1): {"model", "dampers", "load_cases": [{"name",
 * "input" (+ "anti_phase" on cars with more than one wheel), "metrics"}]}. New reference; NULL on ENOMEM. */
DS_API json_t *ds_json_compare(const ds_model *model, const ds_compare_result *r, const char *const specs[],
                               int grouped);

#ifdef __cplusplus
}
#endif
#endif
