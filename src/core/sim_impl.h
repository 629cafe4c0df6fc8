/* sim_impl.h: private structures of the simulator: one linear region of the piecewise-linear system
 * (every damper on one straight piece of its curve) with its modal decomposition and exact one-step
 * transition, and the helpers that evaluate the region's closed-form solution at any instant.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_SIM_IMPL_H
#define DAMPSPEC_SIM_IMPL_H

#include <complex.h>
#include <stddef.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>

#include <dampspec/damper.h>
#include <dampspec/model.h>
#include <dampspec/status.h>

#define DS_SIM_MAX_ORDER 5                  /* highest road polynomial degree inside a step */
#define DS_SIM_MAX_JET (DS_SIM_MAX_ORDER + 1) /* Hermite data per wheel and step */

/* Road polynomial over one segment of length L: y_w(s) = sum_k a[w][k] sigma^k, sigma = s / L. */
typedef struct ds_road_poly {
    double a[DS_MAX_WHEELS][DS_SIM_MAX_JET];
    double length; /* L [s] */
} ds_road_poly;

/* The car's limits a region is built with (sim.h: lift-off, bump and rebound stops), from the options. */
typedef struct ds_region_limits {
    int lift_off;                          /* tyres may leave the road */
    double static_load[DS_MAX_WHEELS];     /* static tyre load [N]: in flight the tyre's force variation is -this */
    double bump_gap, bump_k;               /* bump stop: engaged at travel < -bump_gap [m], rate [N/m]; k 0 none */
    double rebound_gap, rebound_k;         /* rebound stop: engaged at travel > rebound_gap [m] */
} ds_region_limits;

/* Stop state of a mount in a region. */
enum { DS_STOP_FREE = 0, DS_STOP_BUMP = 1, DS_STOP_REBOUND = 2 };

/* One linear region: xdot = A x + B0 y + B1 ydot + b, with A = V diag(lam) W, W = V^-1.
 * Phi, G and Gam give the exact transition over the nominal step h for the Hermite road data J:
 * x(h) = Phi x(0) + sum_w sum_m G[w][m] J[w][m] + Gam. */
typedef struct ds_region_sys {
    int built;
    size_t piece[DS_MAX_MOUNTS];      /* piece index of each damper */
    int flying[DS_MAX_WHEELS];        /* 1: wheel w is off the road (its tyre carries nothing) */
    int stop[DS_MAX_MOUNTS];          /* DS_STOP_* of each mount */
    int expm;                         /* 1: no modal form (a free rigid-body motion in flight): evaluated by
                                         the matrix exponential of the augmented system instead */
    double lo[DS_MAX_MOUNTS];         /* velocity interval of the pieces [m/s] */
    double hi[DS_MAX_MOUNTS];
    double A[DS_MAX_STATE][DS_MAX_STATE];
    double B0[DS_MAX_STATE][DS_MAX_WHEELS];
    double B1[DS_MAX_STATE][DS_MAX_WHEELS];
    double b[DS_MAX_STATE];
    double complex lam[DS_MAX_STATE];
    double complex V[DS_MAX_STATE][DS_MAX_STATE];
    double complex W[DS_MAX_STATE][DS_MAX_STATE];
    double complex WB0[DS_MAX_STATE][DS_MAX_WHEELS];
    double complex WB1[DS_MAX_STATE][DS_MAX_WHEELS];
    double complex Wb[DS_MAX_STATE];
    double Phi[DS_MAX_STATE][DS_MAX_STATE];
    double G[DS_MAX_WHEELS][DS_SIM_MAX_JET][DS_MAX_STATE];
    double Gam[DS_MAX_STATE];
    /* Phi and G side by side, for the hot path: x(h) = Gam + T [x(0); J flattened wheel by wheel]. */
    double T[DS_MAX_STATE][DS_MAX_STATE + DS_MAX_WHEELS * DS_SIM_MAX_JET];
} ds_region_sys;

/* Workspace for building regions (GSL objects allocated once per simulation). */
typedef struct ds_region_ws {
    size_t n;                 /* state dimension */
    size_t n_wheels;
    unsigned order;           /* road polynomial degree */
    size_t n_jet;             /* order + 1 */
    double H[DS_SIM_MAX_JET][DS_SIM_MAX_JET]; /* Hermite: a = H J (J scaled by powers of L) */
    gsl_matrix *A;
    gsl_vector_complex *eval;
    gsl_matrix_complex *evec;
    gsl_eigen_nonsymmv_workspace *eig;
} ds_region_ws;

ds_status ds_region_ws_init(ds_region_ws *ws, size_t n, size_t n_wheels, unsigned order, ds_error *err);
void ds_region_ws_free(ds_region_ws *ws);

/* Build region sys for the damper pieces already stored in sys->piece, over nominal step h. */
ds_status ds_region_build(ds_region_sys *sys, ds_region_ws *ws, const ds_model *model, const ds_damper dampers[],
                          const ds_region_limits *limits, double h, ds_error *err);

/* The model of a region's contact and stop state: a flying wheel loses its tyre's rows (k_t, c_t out of
 * K, C, Kt, Ct) and gains the constant force -static_load on its coordinate (gen_force); an engaged stop
 * adds its rate along the mount (k g g^T to K, -k g gy^T to Kt) and its preload to f_mount[j]. */
void ds_region_limit_model(const ds_region_sys *sys, const ds_region_limits *limits, const ds_model *model,
                           ds_model *out, double f_mount[DS_MAX_MOUNTS], double gen_force[DS_MAX_DOF]);

/* Matrix exponential e = exp(a) of an n x n matrix, n <= DS_EXPM_MAX (expm.c). */
#define DS_EXPM_MAX (DS_MAX_STATE + DS_SIM_MAX_JET)
void ds_expm(size_t n, const double a[DS_EXPM_MAX][DS_EXPM_MAX], double e[DS_EXPM_MAX][DS_EXPM_MAX]);

/* Road polynomial from Hermite data: J[w][m] are the unscaled derivatives y, ydot, yddot at the two ends
 * (layout: order 1: y0 y1; order 3: y0 yd0 y1 yd1; order 5: y0 yd0 ydd0 y1 yd1 ydd1). */
void ds_road_poly_from_jets(ds_road_poly *p, const ds_region_ws *ws, const double J[DS_MAX_WHEELS][DS_SIM_MAX_JET],
                            double length);

/* Road height, rate and acceleration of wheel w at sigma from the polynomial. */
void ds_road_poly_eval(const ds_road_poly *p, size_t w, unsigned order, double sigma, double *y, double *ydot,
                       double *yddot);

/* A region's forcing in modal coordinates, re-expanded about sigma_a: g(sigma_a + u) = sum_k gh[i][k] u^k. */
typedef struct ds_modal_forcing {
    double sigma_a;
    double x_a[DS_MAX_STATE];                          /* expm regions: the state at sigma_a */
    double F[DS_SIM_MAX_JET][DS_MAX_STATE];            /* expm regions: forcing f(sigma) = sum_k F_k sigma^k */
    double complex xi_a[DS_MAX_STATE];                 /* W x(sigma_a) */
    double complex gh[DS_MAX_STATE][DS_SIM_MAX_JET];
} ds_modal_forcing;

void ds_modal_forcing_init(ds_modal_forcing *mf, const ds_region_sys *sys, const ds_region_ws *ws,
                           const ds_road_poly *p, double sigma_a, const double x_a[]);

/* Exact state of the region at sigma >= sigma_a (same segment). */
void ds_modal_eval(const ds_modal_forcing *mf, const ds_region_sys *sys, const ds_region_ws *ws,
                   const ds_road_poly *p, double sigma, double x[]);

/* phi_k(z) = int_0^1 e^{z (1 - v)} v^k dv for k = 0..kmax (kmax <= DS_SIM_MAX_ORDER). */
void ds_phi_functions(double complex z, size_t kmax, double complex phi[]);

/* What a recorded channel measures. */
typedef enum ch_kind {
    CH_TIME,
    CH_ROAD,
    CH_ROAD_RATE,
    CH_Q,
    CH_QDOT,
    CH_QDDOT,
    CH_JERK,
    CH_TRAVEL,
    CH_DAMPER_VELOCITY,
    CH_DAMPER_FORCE,
    CH_DAMPER_REGION,
    CH_TYRE_FORCE
} ch_kind;

/* Where each kind of quantity sits in the per-sample value table of record(). */
enum value_slot {
    SLOT_TIME = 0,
    SLOT_ROAD = 1,
    SLOT_ROAD_RATE = SLOT_ROAD + DS_MAX_WHEELS,
    SLOT_Q = SLOT_ROAD_RATE + DS_MAX_WHEELS,
    SLOT_QDOT = SLOT_Q + DS_MAX_DOF,
    SLOT_QDDOT = SLOT_QDOT + DS_MAX_DOF,
    SLOT_JERK = SLOT_QDDOT + DS_MAX_DOF,
    SLOT_TRAVEL = SLOT_JERK + DS_MAX_DOF,
    SLOT_DAMPER_VELOCITY = SLOT_TRAVEL + DS_MAX_MOUNTS,
    SLOT_DAMPER_FORCE = SLOT_DAMPER_VELOCITY + DS_MAX_MOUNTS,
    SLOT_DAMPER_REGION = SLOT_DAMPER_FORCE + DS_MAX_MOUNTS,
    SLOT_TYRE = SLOT_DAMPER_REGION + DS_MAX_MOUNTS,
    VALUE_SLOTS = SLOT_TYRE + DS_MAX_WHEELS
};

typedef struct ch_desc {
    const char *name;
    const char *unit;
    ch_kind kind;
    size_t index; /* coordinate, mount or wheel */
} ch_desc;

/* The channel table of a model kind and its length (sim_channels.c). */
const ch_desc *ds_sim_channel_table(ds_model_kind kind, size_t *n_ch);

#endif
