/* equiv_doc.h: the equivalent-damping words and documents both front ends share: the "harmonic:V" /
 * "gaussian:SIGMA" level of `dampspec modes --equivalent`, and the parts that `modes --equivalent` and
 * `frf --quasi-linear` add to their --json documents, so `dampspec serve` answers those requests byte for
 * byte as the CLI does. Numbers follow json.h's policy.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_EQUIV_DOC_H
#define DAMPSPEC_EQUIV_DOC_H

#include <stddef.h>

#include <jansson.h>

#include <dampspec/equiv.h>
#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/modes.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* "harmonic:V" (velocity amplitude V > 0 m/s) or "gaussian:SIGMA" (RMS velocity SIGMA > 0 m/s): the kind
 * and the level [m/s]. DS_EINVAL with err->param = param and a message naming param and text. */
DS_API ds_status ds_equiv_level_parse(const char *param, const char *text, ds_equiv_kind *kind, double *level,
                                      ds_error *err);

/* `modes --equivalent KIND:LEVEL`: add to root (ds_json_modes_doc of the equivalent modes) "equivalent":
 * {"kind", "level", "c_eq" [per mount, N s/m], "slope_at_zero" [per mount]} and to each mode of
 * root's "modes" its "zeta_at_zero" (that mode's zeta in at_zero, found by label; NaN, i.e. null, when
 * none). 0, or -1 when out of memory (root is then incomplete: release it). */
DS_API int ds_json_modes_equivalent(json_t *root, const ds_model *model, ds_equiv_kind kind, double level,
                                    const double c_eq[], const ds_modes *at_zero, const ds_modes *modes);

/* `frf --quasi-linear`: add to root (ds_json_frf_doc) "quasi_linear": {"law": "velocity" | "amplitude", and
 * that key with law->amplitude}, then "damper_velocity_amplitude" and "c_eq" at the n frequencies (v_amp
 * and c_eq as ds_frf_quasilinear fills them: n x n_mounts, frequency-major): one array for one mount,
 * else an object of arrays keyed by the mount names. 0, or -1 when out of memory. */
DS_API int ds_json_frf_quasilinear(json_t *root, const ds_model *model, const ds_road_law *law, const double v_amp[],
                                   const double c_eq[], size_t n);

#ifdef __cplusplus
}
#endif
#endif
