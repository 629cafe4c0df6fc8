/* vary.h: parameter studies (thesis Figs. 4.4, 4.5): vary one model parameter or the linear damping over
 * a range, optionally re-matching the body pole at every point, track every mode, and locate where a
 * pole pair turns real (over-damped) by bisection on the number of oscillatory modes.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_VARY_H
#define DAMPSPEC_VARY_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/modes.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_VARY_MAX_CROSSINGS 8 /* most over-damping transitions reported */
#define DS_VARY_DEFAULT_POINTS 21

typedef enum ds_vary_spacing {
    DS_VARY_LINEAR, /* value_i = from + (to - from) i / (points - 1) (the default) */
    DS_VARY_LOG     /* value_i = from (to / from)^(i / (points - 1)); needs from > 0 */
} ds_vary_spacing;

typedef struct ds_vary_spec {
    char param[16];  /* "cs" (linear damping at every mount [N s/m]; the curve is replaced by a
                        straight line), "ratio" (sprung mass / the given car's, applied with
                        ds_match_scale_mass: half cars scale the body inertia too) or a ds_vehicle_set
                        name ("ms", "mu", "kt", ...) */
    double from, to; /* range, from < to, in the parameter's unit */
    size_t points;   /* >= 2 */
    ds_vary_spacing spacing;
    int keep_body; /* 1: at every point re-match spring rate and damping (2dof, match.h) so the
                      body pole equals the reference car's; not allowed for "cs", "ks", "k",
                      "k1", "k2" (the matched unknowns) */
} ds_vary_spec;

/* Parse "NAME=FROM:TO[:POINTS]" (POINTS default DS_VARY_DEFAULT_POINTS) into spec: param, from, to,
 * points; spacing and keep_body are left as they were. DS_EPARSE for bad syntax, DS_EINVAL (naming the
 * parameter, value and accepted range) for FROM >= TO, POINTS < 2 or a name too long; the name itself is
 * checked by ds_vary_run. spec untouched on failure. */
DS_API ds_status ds_vary_parse(const char *text, ds_vary_spec *spec, ds_error *err);

/* The i-th value of the range (i < points). */
DS_API double ds_vary_value(const ds_vary_spec *spec, size_t i);

/* One point of the study. */
typedef struct ds_vary_point {
    double value;       /* the parameter's value */
    ds_vehicle vehicle; /* the car at this point (keep_body: springs re-matched) */
    double c_s;         /* linear(ised) damping at every mount at this point [N s/m] */
    ds_modes modes;     /* every mode, sorted by omega_n, labelled by energy (modes.h) */
    size_t iterations;  /* keep_body: root-finder iterations; else 0 */
    double residual;    /* keep_body: |p' - p| / |p| of the body pole; else 0 */
} ds_vary_point;

/* A pole pair turning real between two points, located by bisection on the number of oscillatory
 * modes. The ends of a grid interval may show the same count while a pair turns real and back inside
 * it, so every interval is first probed at 7 interior points (8 parts), and a part whose ends differ in
 * count or labels is cut again (up to 3 levels, 1/512 of the grid step) before bisecting: a coarse grid
 * finds the transitions a fine one does (half-roll cs = 500:20000:8: the bounce pair real in about
 * 5872..6003 N s/m; quarter2: the body pair for c_s in about 5862..5953 N s/m). Two transitions that
 * cancel within one finest cell with the same labels at its ends are missed. */
typedef struct ds_vary_crossing {
    const char *mode;     /* label of the pair on its oscillatory side (the one whose zeta -> 1) */
    double at;            /* parameter value where it turns real, to about 1e-12 relative */
    int overdamped_above; /* 1: the pair is real for values above `at`; 0: below */
    ds_modes modes;       /* every mode just on the oscillatory side of `at` (e.g. the body's zeta there) */
} ds_vary_crossing;

typedef struct ds_vary_result {
    size_t n_crossings;                               /* over-damping transitions found */
    ds_vary_crossing crossing[DS_VARY_MAX_CROSSINGS]; /* in increasing `at` */
    int truncated;                                    /* 1 if more than DS_VARY_MAX_CROSSINGS were found */
} ds_vary_result;

/* Run the study on vehicle v with `damper` at every mount: points[i] for i < spec->points
 * (n_points must equal spec->points, else DS_EBADLEN). Reference of keep_body: v and damper as given
 * (so "ratio" with keep_body is thesis Fig. 4.4: the body pole held while the sprung mass scales).
 * DS_EINVAL for an unknown parameter name (the message lists the model's names and "cs"), a bad range,
 * keep_body with a matched unknown, or a parameter value the model rejects (names it and the point);
 * DS_EUNREACHABLE when keep_body cannot match a point (names the value); DS_ENUMERIC from the
 * eigen-solver. points and out are left in an unspecified state on failure. */
DS_API ds_status ds_vary_run(const ds_vehicle *v, const ds_damper *damper, const ds_vary_spec *spec,
                             ds_vary_point points[], size_t n_points, ds_vary_result *out, ds_error *err);

/* Bytes a study of spec->points points holds: the points array and the text written from it (JSON or
 * CSV, DS_VARY_TEXT_BYTES per point, an upper estimate), for the shared budget (budget.h) before the
 * points are allocated. */
#define DS_VARY_TEXT_BYTES 2048.0
DS_API double ds_vary_bytes(const ds_vary_spec *spec);

/* The shared budget check of a study: DS_OK when ds_vary_bytes(spec) fits max_bytes (0: the default),
 * else DS_ETOOBIG naming "points": "N points hold X GB, more than the Y GB allowed; fewer points or
 * raise --max-memory". */
DS_API ds_status ds_vary_budget(const ds_vary_spec *spec, double max_bytes, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
