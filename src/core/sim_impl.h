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

/* One linear region: xdot = A x + B0 y + B1 ydot + b, with A = V diag(lam) W, W = V^-1.
 * Phi, G and Gam give the exact transition over the nominal step h for the Hermite road data J:
 * x(h) = Phi x(0) + sum_w sum_m G[w][m] J[w][m] + Gam. */
typedef struct ds_region_sys {
    int built;
    size_t piece[DS_MAX_MOUNTS];      /* piece index of each damper */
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
                          double h, ds_error *err);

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

#endif
