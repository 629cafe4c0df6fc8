/* model.h: vehicle parameters (thesis notation) and the assembled linear model M, C, K with road-input
 * matrices and damper mounts, so one integrator and one frequency-response solver serve every model.
 * Models: quarter1 (1-DoF, thesis eq. 2.1), quarter2 (2-DoF, eqs. 2.2-2.3), half-roll (4-DoF bounce,
 * roll, left and right wheel, eqs. 2.4-2.7 with anti-roll bar), half-pitch (4-DoF bounce, pitch, front
 * and rear axle, rear road input delayed by (a_1 + a_2)/speed).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_MODEL_H
#define DAMPSPEC_MODEL_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_MAX_DOF 4    /* most generalised coordinates */
#define DS_MAX_STATE 8  /* 2 * DS_MAX_DOF */
#define DS_MAX_WHEELS 2 /* most road inputs */
#define DS_MAX_MOUNTS 2 /* most dampers */

typedef enum ds_model_kind {
    DS_MODEL_QUARTER1,
    DS_MODEL_QUARTER2,
    DS_MODEL_HALF_ROLL,
    DS_MODEL_HALF_PITCH,
    DS_MODEL_COUNT
} ds_model_kind;

/* Vehicle parameters, SI units, as a plain value. Each model reads only its own fields:
 * quarter1: m_s k_s; quarter2: m_s m_u k_s k_t c_t; half-roll: m i_x m_1 m_2 k k_t c_t b_1 b_2 k_r;
 * half-pitch: m i_y m_1 m_2 k_1 k_2 k_t c_t a_1 a_2 speed. */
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
    double speed; /* half-pitch: forward speed [m/s] (wheelbase delay) */
} ds_vehicle;

/* The thesis's reference vehicle of a kind (Table 3.2; Table A.1 for the half cars). */
DS_API void ds_vehicle_default(ds_vehicle *v, ds_model_kind kind);

/* Parameter access by the CLI short name ("ms", "mu", "ks", "kt", "ct", "m", "ix", "iy", "m1", "m2",
 * "k", "k1", "k2", "b1", "b2", "kr", "a1", "a2", "speed"). Unknown name: DS_EINVAL naming it.
 * set does not validate the value; call ds_vehicle_check. */
DS_API ds_status ds_vehicle_set(ds_vehicle *v, const char *name, double value, ds_error *err);
DS_API ds_status ds_vehicle_get(const ds_vehicle *v, const char *name, double *value, ds_error *err);

/* The parameter names a model kind reads, in display order; returns how many (at most cap written). */
DS_API size_t ds_vehicle_param_names(ds_model_kind kind, const char *names[], size_t cap);

/* Unit text of a parameter name ("kg", "N/m", ...), "" if unknown. */
DS_API const char *ds_vehicle_param_unit(const char *name);

/* Check the parameters the kind reads: masses, inertias, stiffnesses, lengths, speed > 0; c_t, k_r >= 0.
 * DS_EINVAL names the parameter, value and accepted range. */
DS_API ds_status ds_vehicle_check(const ds_vehicle *v, ds_error *err);

/* "quarter1", "quarter2", "half-roll", "half-pitch" and back. */
DS_API const char *ds_model_kind_name(ds_model_kind kind);
DS_API ds_status ds_model_kind_parse(const char *text, ds_model_kind *kind, ds_error *err);

/* The assembled model. Generalised coordinates q (up positive, from static equilibrium):
 * quarter1: [x_s]; quarter2: [x_s, x_u]; half-roll: [x, phi, x_1, x_2] (left point moves x + b_1 phi,
 * right point x - b_2 phi); half-pitch: [x, theta, x_1, x_2] (front point x - a_1 theta, rear x + a_2 theta,
 * theta positive nose down).
 * Equations: M qddot + C qdot + K q = Kt y + Ct ydot - sum_j g_j F_j(v_j),
 * damper j: v_j = g_j . qdot + gy_j . ydot, travel_j = g_j . q + gy_j . y (extension positive).
 * Tyre w: force variation k_tyre[w] (y_w - q[wheel_dof[w]]) + c_tyre[w] (ydot_w - qdot[wheel_dof[w]]).
 * Road input of wheel w: y_w(t) = sign * y(t - delay[w]) (sign -1 on wheel 1 for anti-phase). */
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
} ds_model;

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
