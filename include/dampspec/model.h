/* model.h: vehicle parameters (thesis notation) and the assembled linear model M, C, K with road-input
 * matrices and damper mounts, so one integrator and one frequency-response solver serve every model.
 * Models: quarter1 (1-DoF, thesis eq. 2.1), quarter2 (2-DoF, eqs. 2.2-2.3), half-roll (4-DoF bounce,
 * roll, left and right wheel, eqs. 2.4-2.7 with anti-roll bar), half-pitch (4-DoF bounce, pitch, front
 * and rear axle, rear road input delayed by (a_1 + a_2)/speed), full (7-DoF bounce, pitch, roll and
 * four wheels FL FR RL RR, a damper per corner, anti-roll bars per axle, rear delayed by (a + b)/speed).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_MODEL_H
#define DAMPSPEC_MODEL_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_MAX_DOF 7    /* most generalised coordinates (full car) */
#define DS_MAX_STATE 14 /* 2 * DS_MAX_DOF */
#define DS_MAX_WHEELS 4 /* most road inputs */
#define DS_MAX_MOUNTS 4 /* most dampers */

typedef enum ds_model_kind {
    DS_MODEL_QUARTER1,
    DS_MODEL_QUARTER2,
    DS_MODEL_HALF_ROLL,
    DS_MODEL_HALF_PITCH,
    DS_MODEL_FULL,
    DS_MODEL_COUNT
} ds_model_kind;

/* Vehicle parameters, SI units, as a plain value. Each model reads only its own fields:
 * quarter1: m_s k_s; quarter2: m_s m_u k_s k_t c_t; half-roll: m i_x m_1 m_2 k k_t c_t b_1 b_2 k_r;
 * half-pitch: m i_y m_1 m_2 k_1 k_2 k_t c_t a_1 a_2 speed;
 * full: m i_x i_y a b t_f t_r y_cg k_front k_rear mu_front mu_rear k_t c_t arb_front arb_rear speed and
 * the per-corner overrides k_fl .. k_rr, mu_fl .. mu_rr (0 = the corner takes its axle's value). */
typedef struct ds_vehicle {
    ds_model_kind kind;
    double m_s;   /* sprung mass [kg] */
    double m_u;   /* unsprung mass [kg] */
    double k_s;   /* suspension spring rate [N/m] */
    double k_t;   /* tyre stiffness [N/m] (every wheel) */
    double c_t;   /* tyre damping [N s/m] (every wheel), >= 0 */
    double m;     /* half car: sprung mass [kg] */
    double i_x;   /* half-roll: roll inertia [kg m^2] */
    double i_y;   /* half-pitch: pitch inertia [kg m^2] */
    double m_1;   /* half car: left / front unsprung mass [kg] */
    double m_2;   /* half car: right / rear unsprung mass [kg] */
    double k;     /* half-roll: suspension spring rate per side [N/m] */
    double k_1;   /* half-pitch: front spring rate [N/m] */
    double k_2;   /* half-pitch: rear spring rate [N/m] */
    double b_1;   /* half-roll: CoG to left wheel [m] */
    double b_2;   /* half-roll: CoG to right wheel [m] */
    double k_r;   /* half-roll: anti-roll bar rate [N m/rad], >= 0 */
    double a_1;   /* half-pitch: CoG to front axle [m] */
    double a_2;   /* half-pitch: CoG to rear axle [m] */
    double speed; /* half-pitch, full: forward speed [m/s] (wheelbase delay) */
    double arb;   /* half-roll: anti-roll bar [N m/rad] on body roll relative to the axle's wheel roll
                     (x_1 - x_2) / (b_1 + b_2), >= 0 (k_r acts on body roll alone, as in the thesis) */
    /* full car (m, i_x, i_y, k_t, c_t and speed above are shared) */
    double a;           /* CoG to front axle [m] */
    double b;           /* CoG to rear axle [m] */
    double t_f;         /* front track [m] */
    double t_r;         /* rear track [m] */
    double y_cg;        /* lateral CoG offset from the centre line, positive to the left [m] */
    double k_front;     /* spring per front corner [N/m] */
    double k_rear;      /* spring per rear corner [N/m] */
    double mu_front;    /* unsprung mass per front corner [kg] */
    double mu_rear;     /* unsprung mass per rear corner [kg] */
    double arb_front;   /* front anti-roll bar [N m/rad], >= 0 */
    double arb_rear;    /* rear anti-roll bar [N m/rad], >= 0 */
    double k_corner[4]; /* per-corner spring override FL FR RL RR [N/m]; 0 = the axle's k_front/k_rear */
    double mu_corner[4];/* per-corner unsprung-mass override [kg]; 0 = the axle's mu_front/mu_rear */
} ds_vehicle;

/* The thesis's reference vehicle of a kind (Table 3.2; Table A.1 for the half cars). */
DS_API void ds_vehicle_default(ds_vehicle *v, ds_model_kind kind);

/* Parameter access by the CLI short name ("ms", "mu", "ks", "kt", "ct", "m", "ix", "iy", "m1", "m2",
 * "k", "k1", "k2", "b1", "b2", "kr", "a1", "a2", "speed", "arb"; full car: "a", "b", "tf", "tr", "y-cg",
 * "k-front", "k-rear", "mu-front", "mu-rear", "arb-front", "arb-rear", "k-fl" .. "k-rr", "mu-fl" ..
 * "mu-rr"). Setting an axle value ("k-front") leaves per-corner overrides alone; reading a corner
 * ("k-fl") gives the value the corner uses (its override, else its axle's). Unknown name: DS_EINVAL.
 * set does not validate the value; call ds_vehicle_check. */
DS_API ds_status ds_vehicle_set(ds_vehicle *v, const char *name, double value, ds_error *err);
DS_API ds_status ds_vehicle_get(const ds_vehicle *v, const char *name, double *value, ds_error *err);

/* The parameter names a model kind reads, in display order; returns how many (at most cap written). */
DS_API size_t ds_vehicle_param_names(ds_model_kind kind, const char *names[], size_t cap);

/* Unit text of a parameter name ("kg", "N/m", ...), "" if unknown. */
DS_API const char *ds_vehicle_param_unit(const char *name);

/* 1 if the parameter may be zero (damping, anti-roll bars, per-corner overrides), 2 if it may take any
 * finite value (y-cg), 0 if it must be > 0; -1 for an unknown name. */
DS_API int ds_vehicle_param_range(const char *name);

/* The accepted range [lo, hi] of a parameter (short or field name) in its unit: masses 1e-3..1e7 kg,
 * inertias 1e-3..1e8 kg m^2, springs and tyres 1e-9..1e13 N/m, c_t 0..1e9 N s/m, k_r and bars
 * 0..1e13 N m/rad, lengths 1e-3..1e3 m, speed 1e-2..1e3 m/s: wide, but finite so the numerics keep
 * their digits (lo is 0 where zero is allowed). DS_EINVAL (nothing written) for an unknown name. */
DS_API ds_status ds_vehicle_param_bounds(const char *name, double *lo, double *hi);

/* Check the parameters the kind reads: finite and within ds_vehicle_param_bounds; masses, inertias,
 * stiffnesses, lengths, speed > 0; c_t, k_r,
 * bars >= 0; full car: per-corner overrides >= 0 (0 = not overridden), the CoG inside the track
 * (|y_cg| < t_f / 2 and t_r / 2; a, b > 0 put it inside the wheelbase).
 * DS_EINVAL names the parameter, value and accepted range. */
DS_API ds_status ds_vehicle_check(const ds_vehicle *v, ds_error *err);

/* "quarter1", "quarter2", "half-roll", "half-pitch", "full" and back. */
DS_API const char *ds_model_kind_name(ds_model_kind kind);
DS_API ds_status ds_model_kind_parse(const char *text, ds_model_kind *kind, ds_error *err);

/* The assembled model. Generalised coordinates q (up positive, from static equilibrium):
 * quarter1: [x_s]; quarter2: [x_s, x_u]; half-roll: [x, phi, x_1, x_2] (left point moves x + b_1 phi,
 * right point x - b_2 phi); half-pitch: [x, theta, x_1, x_2] (front point x - a_1 theta, rear x + a_2 theta,
 * theta positive nose down); full: [x, theta, phi, x_fl, x_fr, x_rl, x_rr], the body point at
 * (x_p forward of the CoG, y_p left of it) moving x - x_p theta + y_p phi (ds_model_point).
 * Equations: M qddot + C qdot + K q = Kt y + Ct ydot - sum_j g_j F_j(v_j),
 * damper j: v_j = g_j . qdot + gy_j . ydot, travel_j = g_j . q + gy_j . y (extension positive).
 * Tyre w: force variation k_tyre[w] (y_w - q[wheel_dof[w]]) + c_tyre[w] (ydot_w - qdot[wheel_dof[w]]).
 * Road input of wheel w: y_w(t) = ds_model_wheel_sign(model, w, anti_phase) * y(t - delay[w]): the
 * in-phase pattern sign[w] (1 on every wheel unless ds_model_excite chose another), times anti_sign[w]
 * when the road is anti-phase (-1 on the right wheels; half-pitch: on the rear axle). */
typedef struct ds_model {
    ds_model_kind kind;
    ds_vehicle vehicle;                     /* the parameters it was built from */
    size_t dof;                             /* coordinates */
    size_t n_wheels;                        /* road inputs */
    size_t n_mounts;                        /* dampers */
    int has_tyre;                           /* 0 for quarter1 (no tyre, no wheel) */
    double M[DS_MAX_DOF][DS_MAX_DOF];       /* mass / inertia matrix [kg, kg m^2] */
    double C[DS_MAX_DOF][DS_MAX_DOF];       /* damping without the suspension dampers [N s/m] */
    double K[DS_MAX_DOF][DS_MAX_DOF];       /* stiffness: springs, tyres, anti-roll bar [N/m] */
    double Kt[DS_MAX_DOF][DS_MAX_WHEELS];   /* generalised force per unit road height [N/m] */
    double Ct[DS_MAX_DOF][DS_MAX_WHEELS];   /* generalised force per unit road rate [N s/m] */
    double g[DS_MAX_MOUNTS][DS_MAX_DOF];    /* damper velocity per unit coordinate rate */
    double gy[DS_MAX_MOUNTS][DS_MAX_WHEELS];/* damper velocity per unit road rate (quarter1 only) */
    size_t wheel_dof[DS_MAX_WHEELS];        /* coordinate standing on wheel w */
    double k_tyre[DS_MAX_WHEELS];           /* [N/m] */
    double c_tyre[DS_MAX_WHEELS];           /* [N s/m] */
    double delay[DS_MAX_WHEELS];            /* road delay of wheel w [s] */
    const char *coord[DS_MAX_DOF];          /* channel stem: "body", "wheel"; "bounce", "roll",
                                               "left_wheel", "right_wheel"; "bounce", "pitch",
                                               "front_wheel", "rear_wheel" */
    const char *mount[DS_MAX_MOUNTS];       /* "" for quarter cars; "left"/"right", "front"/"rear" */
    const char *wheel[DS_MAX_WHEELS];       /* "" for quarter cars; "left"/"right", "front"/"rear" */
    int angular[DS_MAX_DOF];                /* 1 if coordinate is an angle [rad] */
    double sign[DS_MAX_WHEELS];             /* in-phase input pattern (1, or 0 for an undriven wheel) */
    double anti_sign[DS_MAX_WHEELS];        /* extra sign of wheel w under an anti-phase road */
    double x_pos[DS_MAX_WHEELS];            /* full car: corner position forward of the CoG [m] */
    double y_pos[DS_MAX_WHEELS];            /* full car: corner position left of the CoG [m] */
} ds_model;

/* The sign of wheel w's road input: sign[w] * (anti_phase ? anti_sign[w] : 1). */
DS_API double ds_model_wheel_sign(const ds_model *model, size_t w, int anti_phase);

/* Named excitations of the wheels (frequency responses, time runs): they set the model's sign[] and
 * delay[]. DS_EXCITE_ROAD is what ds_model_build gives: every wheel driven, the rear delayed by the
 * wheelbase / speed (half-pitch, full). The others drive the wheels at once, without delay:
 *   bounce: every wheel in phase; pitch: the road as driven (the front-rear phase is the wheelbase
 *   delay, as ROAD); roll: left +, right - ; warp: FL and RR +, FR and RL - ; wheel: one wheel alone. */
typedef enum ds_excitation {
    DS_EXCITE_ROAD,
    DS_EXCITE_BOUNCE,
    DS_EXCITE_PITCH,
    DS_EXCITE_ROLL,
    DS_EXCITE_WARP,
    DS_EXCITE_WHEEL
} ds_excitation;

/* Set the pattern; wheel is the wheel index for DS_EXCITE_WHEEL (ignored otherwise). DS_EINVAL when
 * the model has no such pattern (pitch needs a front and a rear axle, roll a left and a right side,
 * warp both; wheel must be < n_wheels). model unchanged on failure. */
DS_API ds_status ds_model_excite(ds_model *model, ds_excitation e, size_t wheel, ds_error *err);

/* The name ds_model_excitation_parse reads back: "road", "bounce", "pitch", "roll", "warp", or the model's
 * name of the wheel (DS_EXCITE_WHEEL); "" for an unknown value. Static storage. */
DS_API const char *ds_excitation_name(const ds_model *model, ds_excitation e, size_t wheel);

/* Apply a road's wheel pattern (road->excitation, road->excite_wheel; road.h) to a built model: nothing
 * when it is DS_EXCITE_ROAD (0) or road is NULL, else ds_model_excite. Every analysis that builds a model
 * from a vehicle for a run on a road goes through this (or ds_model_build_for_road), so a pattern chosen
 * once (--excitation, a study's load case) reaches every run of a DoE, comparison, match or design. */
struct ds_road;
DS_API ds_status ds_model_excite_road(ds_model *model, const struct ds_road *road, ds_error *err);

/* ds_model_build, then ds_model_excite_road. model unspecified on failure. */
DS_API ds_status ds_model_build_for_road(ds_model *model, const ds_vehicle *v, const struct ds_road *road,
                                         ds_error *err);

/* Parse "road", "bounce", "pitch", "roll", "warp" or a wheel name of the model ("fl", "left", ...)
 * into an excitation and wheel; DS_EINVAL listing the accepted names. */
DS_API ds_status ds_model_excitation_parse(const ds_model *model, const char *text, ds_excitation *e, size_t *wheel,
                                           ds_error *err);

/* Body displacement at the point (x_p forward of the CoG, y_p left of it) per unit coordinate: the
 * row r with z = r . q (half-pitch: x_p only; half-roll: y_p only; quarter cars: the body). */
DS_API void ds_model_point(const ds_model *model, double x_p, double y_p, double r[DS_MAX_DOF]);

/* Mount names and groups: the mounts a name stands for ("fl", "front" = fl + fr, "left" = fl + rl on
 * the full car; "left"/"right" on the half-roll car; "front"/"rear" on the half-pitch car; "all" on
 * every model). Writes a 0/1 flag per mount into sel and returns how many are selected; 0 for a name
 * the model does not have. */
DS_API size_t ds_model_mount_select(const ds_model *model, const char *name, int sel[DS_MAX_MOUNTS]);

/* The names ds_model_mount_select accepts for the model, space-separated ("fl fr rl rr front rear left
 * right all"), into buf (len bytes). Returns the length it needs. */
DS_API size_t ds_model_mount_names(const ds_model *model, char *buf, size_t len);

/* Assemble the model of a vehicle (checked with ds_vehicle_check first). */
DS_API ds_status ds_model_build(ds_model *model, const ds_vehicle *v, ds_error *err);

/* First-order state-space form with the dampers replaced by linear pieces c_mount[j] (slope) and
 * f_mount[j] (offset, may be NULL = 0): state x = [q; qdot] (n = 2 dof),
 * xdot = A x + B0 y + B1 ydot + b, with y, ydot the per-wheel road heights and rates.
 * A is n x n, B0 and B1 are n x n_wheels, b is n (may be NULL); rows beyond n untouched. */
DS_API void ds_model_state_space(const ds_model *model, const double c_mount[], const double f_mount[],
                                 double A[DS_MAX_STATE][DS_MAX_STATE], double B0[DS_MAX_STATE][DS_MAX_WHEELS],
                                 double B1[DS_MAX_STATE][DS_MAX_WHEELS], double b[DS_MAX_STATE]);

/* Damping matrix and road-rate input matrix with every damper linearised at slope c_mount[j]:
 * C_lin = C + sum_j c_j g_j g_j^T, Ct_lin = Ct - sum_j c_j g_j gy_j^T. */
DS_API void ds_model_linear_damping(const ds_model *model, const double c_mount[],
                                    double C_lin[DS_MAX_DOF][DS_MAX_DOF], double Ct_lin[DS_MAX_DOF][DS_MAX_WHEELS]);

#ifdef __cplusplus
}
#endif
#endif
