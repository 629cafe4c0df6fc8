/* match.h: response matching (thesis 3.1, 3.3.1, 4.1): give a heavier or lighter car the body response
 * of a reference car. 1dof: k' = k r, c' = c r with r = m_s'/m_s (eq. 4.1); 2dof: k', c' such that the
 * body (half car: bounce) pole pair equals the reference's, solved by a GSL root finder from the 1dof
 * answer; a non-linear curve scales every slope by c_LS'/c_LS (eq. 3.9), knees kept.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_MATCH_H
#define DAMPSPEC_MATCH_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/modes.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_match_method {
    DS_MATCH_1DOF, /* closed form k' = k r, c' = c r (exact for quarter1, a first guess otherwise) */
    DS_MATCH_2DOF  /* body pole pair of the new car = the reference's (root finder) */
} ds_match_method;

typedef struct ds_match_options {
    ds_match_method method; /* default DS_MATCH_2DOF */
    double epsrel;          /* converged when |p' - p| <= epsrel |p| (default 1e-12; must be in (0, 1e-3]) */
    size_t max_iter;        /* root-finder iterations allowed (default 100, >= 1) */
    const char *mode;       /* the body pair kept: NULL = ds_match_body_label(kind) ("body", "bounce");
                               "pitch" (half-pitch, full) or "roll" (half-roll, full); static or the
                               caller's (default NULL) */
} ds_match_options;

/* method 2dof, epsrel 1e-12, max_iter 100, mode NULL. */
DS_API void ds_match_options_default(ds_match_options *opt);

/* "1dof", "2dof" and back (DS_EINVAL naming "method" otherwise). */
DS_API const char *ds_match_method_name(ds_match_method method);
DS_API ds_status ds_match_method_parse(const char *text, ds_match_method *method, ds_error *err);

/* The sprung-mass parameter name of a model kind for ds_vehicle_set: "ms" (quarter cars), "m" (half cars).
 * The label of the mode that matching keeps: "body" (quarter cars), "bounce" (half cars). */
DS_API const char *ds_match_mass_name(ds_model_kind kind);
DS_API const char *ds_match_body_label(ds_model_kind kind);

/* The new car of a mass ratio r = m'/m > 0 (DS_EINVAL naming "mass_ratio" otherwise, out untouched):
 * a copy of ref with the sprung mass times r and, for half cars, the body inertia (i_x or i_y) times r
 * too (same geometry and radius of gyration). Springs are left as in ref: matching sets them. */
DS_API ds_status ds_match_scale_mass(const ds_vehicle *ref, double ratio, ds_vehicle *out, ds_error *err);

/* Which numbers the match changed and what it achieved. A plain value. */
typedef struct ds_match_result {
    ds_match_method method;
    double mass_ratio;           /* r = sprung mass of the new car / the reference's */
    ds_vehicle reference;        /* the reference car, as given */
    ds_damper reference_damper;  /* the reference curve (at every mount), as given */
    ds_vehicle vehicle;          /* the new car: target's masses, springs matched */
    ds_damper damper;            /* the new curve: reference_damper with every slope times gain */
    double k_ref, k_new;         /* suspension spring rate before / after [N/m] (quarter: k_s; half-roll: k
                                    per side; half-pitch: k_1, with k_2 scaled alike) */
    double c_ref, c_new;         /* linearised damping at v = 0 before / after [N s/m] */
    double spring_gain;          /* k_new / k_ref, applied to every suspension spring */
    double gain;                 /* c_new / c_ref (thesis eq. 3.9), applied to every damper slope */
    ds_modes reference_modes;    /* modes of the reference car */
    ds_modes new_modes;          /* modes of the new car */
    const char *body_label;      /* "body" or "bounce": the mode kept */
    double target_re, target_im; /* the reference's body pole (im > 0) [rad/s] */
    double pole_re, pole_im;     /* the new car's body pole [rad/s] */
    double residual;             /* |p' - p| / |p| */
    size_t iterations;           /* root-finder iterations (0 for 1dof) */
    const char *wheel_label;     /* wheel mode whose shift is reported ("wheel_hop", "hop", "front_hop"),
                                    NULL for quarter1 */
    double wheel_domega_n;       /* omega_n(new) - omega_n(ref) of that mode [rad/s] (NaN if it is not
                                    oscillatory in both cars) */
    double wheel_dzeta;          /* zeta(new) - zeta(ref) of that mode (NaN likewise) */
} ds_match_result;

/* Match target (the new car's parameters: masses, tyre, geometry; its spring rates are replaced) to the
 * reference car ref with `damper` at every mount. The 1dof rule uses r = sprung mass ratio target/ref.
 * 2dof: unknowns spring_gain and c_new; residual = (p' - p)/|p| in real and imaginary part, solved with
 * gsl_multiroot_fsolver_hybrids from the 1dof rule, converged when |p' - p| <= epsrel |p|, or within the
 * eigen-solver's rounding of the body pole where that is larger (16 eps (w/|p|)^2 / 2, w^2 the largest
 * K_ii/M_ii: about 1e-9 for k_t = 1e9 N/m on the reference car; below 1e-12 at ordinary tyre rates).
 * Returns DS_EINVAL (bad vehicle, damper with c_ref <= 0, target of another kind, bad options; message
 * names the parameter), DS_EUNREACHABLE when no positive spring rate and non-negative damping give the
 * reference's pole pair (the message gives the closest reachable pole pair and its k, c; out is then
 * filled with that closest car so the caller can show it), DS_ENUMERIC when the eigen-solver fails.
 * out untouched on DS_EINVAL / DS_ENUMERIC. */
DS_API ds_status ds_match_compute(const ds_vehicle *ref, const ds_damper *damper, const ds_vehicle *target,
                                  const ds_match_options *opt, ds_match_result *out, ds_error *err);

/* Difference of one displacement channel between the new and the reference car over a run. */
typedef struct ds_match_diff {
    const char *channel; /* e.g. "body_displacement", "bounce_displacement", "left_wheel_displacement" */
    double rms_diff;     /* RMS over every sample of x'(t) - x(t) [m] */
    double peak_diff;    /* max |x'(t) - x(t)| [m] */
    double rms_ref;      /* RMS of the reference x(t) [m] */
    double peak_ref;     /* max |x(t)| of the reference [m] */
    double rms_rel;      /* rms_diff / rms_ref */
    double peak_rel;     /* peak_diff / peak_ref */
} ds_match_diff;

typedef struct ds_match_verification {
    ds_match_diff body;  /* body displacement: the coordinate of the pair kept (bounce; pitch, roll with --mode) */
    int has_wheel;       /* 0 for quarter1 */
    ds_match_diff wheel; /* first wheel's displacement (zeros when has_wheel = 0) */
} ds_match_verification;

/* Simulate the reference car and the new car of m (both with their curves at every mount) on road with
 * opt and compare body and wheel displacement. Statuses of ds_simulate pass through; out untouched on
 * failure. */
DS_API ds_status ds_match_verify(const ds_match_result *m, const ds_road *road, const ds_sim_options *opt,
                                 ds_match_verification *out, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
