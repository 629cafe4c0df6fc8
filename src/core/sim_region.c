/* sim_region.c: one linear region of the piecewise-linear car (every damper on one straight piece of
 * its F-v curve): modal decomposition A = V diag(lam) V^-1, exact transition over the nominal step with
 * the road as a Hermite polynomial, and the closed-form solution at any instant, used to locate
 * breakpoint crossings. With the forcing written in modal coordinates as a polynomial g(u),
 *   xi(u) = e^{lam L u} xi(0) + L sum_k g_k u^(k+1) phi_k(lam L u),  phi_k(z) = int_0^1 e^{z(1-v)} v^k dv,
 * which is exact for polynomial input (the only approximation is the road's polynomial representation).
 * SPDX-License-Identifier: MIT */
#include "sim_impl.h"

#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <dampspec/lu.h>

/* Largest accepted condition estimate of the eigenvector matrix: beyond it the region is too close to a
 * defective (critically damped) system for the modal form to keep 1e-9 accuracy. */
#define MAX_EIGENVECTOR_CONDITION 1e12

/* Below this |z| phi_k is summed as a series (downward recurrence is then stable); above, the forward
 * recurrence from phi_0 = (e^z - 1)/z loses at most a factor k/|z| < 2 per order. */
#define PHI_SERIES_RADIUS 4.0

static double cnorm2(double complex z)
{
    return creal(z) * creal(z) + cimag(z) * cimag(z);
}

void ds_phi_functions(double complex z, size_t kmax, double complex phi[])
{
    if (cnorm2(z) < PHI_SERIES_RADIUS * PHI_SERIES_RADIUS) {
        /* phi_K(z) = K! sum_m z^m / (m + K + 1)!, summed until a term is below 1e-17 of the sum */
        double complex term = 1.0 / (double)(kmax + 1);
        double complex sum = term;
        for (size_t m = 1; m < 200; m++) {
            term *= z / (double)(m + kmax + 1);
            sum += term;
            if (cnorm2(term) <= 1e-34 * cnorm2(sum)) {
                break;
            }
        }
        phi[kmax] = sum;
        for (size_t k = kmax; k > 0; k--) {
            phi[k - 1] = (z * phi[k] + 1.0) / (double)k;
        }
    } else {
        phi[0] = (cexp(z) - 1.0) / z;
        for (size_t k = 1; k <= kmax; k++) {
            phi[k] = ((double)k * phi[k - 1] - 1.0) / z;
        }
    }
}

/* Order of the derivative that Hermite datum m carries (layout in sim_impl.h). */
static unsigned jet_derivative(unsigned order, size_t m)
{
    size_t per_end = (order + 1) / 2;
    return (unsigned)(m % per_end);
}

static double falling(unsigned k, unsigned d)
{
    double r = 1.0;
    for (unsigned i = 0; i < d; i++) {
        r *= (double)(k - i);
    }
    return r;
}

ds_status ds_region_ws_init(ds_region_ws *ws, size_t n, size_t n_wheels, unsigned order, ds_error *err)
{
    memset(ws, 0, sizeof *ws);
    ws->n = n;
    ws->n_wheels = n_wheels;
    ws->order = order;
    ws->n_jet = order + 1;
    ws->A = gsl_matrix_alloc(n, n);
    ws->eval = gsl_vector_complex_alloc(n);
    ws->evec = gsl_matrix_complex_alloc(n, n);
    ws->eig = gsl_eigen_nonsymmv_alloc(n);
    if (!ws->A || !ws->eval || !ws->evec || !ws->eig) {
        ds_region_ws_free(ws);
        return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the eigen-solver workspace");
    }
    gsl_eigen_nonsymmv_params(1, ws->eig); /* balance: positions [m] and rates [m/s] differ in scale */

    /* Hermite interpolation on [0, 1]: the polynomial sum_k a_k sigma^k matches the value and the first
     * (order-1)/2 derivatives at both ends. Row m of the constraint matrix evaluates datum m. */
    size_t nj = ws->n_jet;
    size_t per_end = nj / 2;
    double C[DS_SIM_MAX_JET * DS_SIM_MAX_JET];
    size_t p[DS_SIM_MAX_JET];
    for (size_t m = 0; m < nj; m++) {
        unsigned d = jet_derivative(order, m);
        int at_one = m >= per_end;
        for (unsigned k = 0; k < nj; k++) {
            double v = 0.0;
            if (k >= d) {
                v = at_one ? falling(k, d) : (k == d ? falling(k, d) : 0.0);
            }
            C[m * nj + k] = v;
        }
    }
    /* Our own LU in caller storage: GSL 2.7's LU decompositions allocate their pivots unchecked. */
    if (ds_lu_decomp(nj, C, nj, p, NULL, NULL) != DS_OK) {
        ds_region_ws_free(ws);
        return ds_error_set(err, DS_ENUMERIC, NULL, NAN, "Hermite matrix of order %u is singular", order);
    }
    ds_lu_invert(nj, C, nj, p, &ws->H[0][0], DS_SIM_MAX_JET);
    return DS_OK;
}

void ds_region_ws_free(ds_region_ws *ws)
{
    if (ws == NULL) {
        return;
    }
    gsl_matrix_free(ws->A);
    gsl_vector_complex_free(ws->eval);
    gsl_matrix_complex_free(ws->evec);
    if (ws->eig) {
        gsl_eigen_nonsymmv_free(ws->eig);
    }
    memset(ws, 0, sizeof *ws);
}

void ds_road_poly_from_jets(ds_road_poly *p, const ds_region_ws *ws, const double J[DS_MAX_WHEELS][DS_SIM_MAX_JET],
                            double length)
{
    size_t nj = ws->n_jet;
    double scale[DS_SIM_MAX_JET];
    for (size_t m = 0; m < nj; m++) {
        unsigned d = jet_derivative(ws->order, m);
        scale[m] = d == 0 ? 1.0 : (d == 1 ? length : length * length);
    }
    p->length = length;
    for (size_t w = 0; w < ws->n_wheels; w++) {
        for (size_t k = 0; k < nj; k++) {
            double s = 0.0;
            for (size_t m = 0; m < nj; m++) {
                s += ws->H[k][m] * J[w][m] * scale[m];
            }
            p->a[w][k] = s;
        }
    }
}

void ds_road_poly_eval(const ds_road_poly *p, size_t w, unsigned order, double sigma, double *y, double *ydot,
                       double *yddot)
{
    double y0 = 0.0, y1 = 0.0, y2 = 0.0;
    for (size_t k = order + 1; k-- > 0;) {
        y2 = y2 * sigma + 2.0 * y1;
        y1 = y1 * sigma + y0;
        y0 = y0 * sigma + p->a[w][k];
    }
    /* Horner with derivatives: y1 = dy/dsigma, y2 = d2y/dsigma2 (the 2 y1 update gives the factor 2). */
    *y = y0;
    *ydot = y1 / p->length;
    *yddot = y2 / (p->length * p->length);
}

/* Coefficients of the forcing f(sigma) = sum_k F_k sigma^k for the road polynomial p (with b in F_0). */
static void forcing_coefficients(const ds_region_sys *sys, const ds_region_ws *ws, const ds_road_poly *p,
                                 double F[DS_SIM_MAX_JET][DS_MAX_STATE])
{
    size_t n = ws->n;
    size_t nj = ws->n_jet;
    for (size_t k = 0; k < nj; k++) {
        for (size_t i = 0; i < n; i++) {
            double s = k == 0 ? sys->b[i] : 0.0;
            for (size_t w = 0; w < ws->n_wheels; w++) {
                double a_next = k + 1 < nj ? p->a[w][k + 1] : 0.0;
                s += sys->B0[i][w] * p->a[w][k] + sys->B1[i][w] * (double)(k + 1) * a_next / p->length;
            }
            F[k][i] = s;
        }
    }
}

/* The exact solution of a region without a modal form, dx/dsigma = L (A x + f(sigma)), f = sum_k F_k sigma^k,
 * from x_a at sigma_a to sigma_a + u: the augmented state z = [x; w_k = sigma^k / k!] obeys dz/dsigma = Z z
 * with Z = [[L A, L F_k k!], [0, shift]] (dw_k/dsigma = w_(k-1)), so z(sigma_a + u) = exp(u Z) z(sigma_a). */
static void expm_solution(const ds_region_sys *sys, size_t n, size_t nj, const double F[DS_SIM_MAX_JET][DS_MAX_STATE],
                          double L, double sigma_a, double u, const double x_a[], double x[])
{
    double Z[DS_EXPM_MAX][DS_EXPM_MAX] = {{0}}, E[DS_EXPM_MAX][DS_EXPM_MAX];
    size_t N = n + nj;
    for (size_t i = 0; i < n; i++) {
        for (size_t k = 0; k < n; k++) {
            Z[i][k] = u * L * sys->A[i][k];
        }
        double fact = 1.0;
        for (size_t k = 0; k < nj; k++) {
            fact *= k > 0 ? (double)k : 1.0;
            Z[i][n + k] = u * L * F[k][i] * fact;
        }
    }
    for (size_t k = 1; k < nj; k++) {
        Z[n + k][n + k - 1] = u;
    }
    ds_expm(N, Z, E);
    double z0[DS_EXPM_MAX];
    memcpy(z0, x_a, n * sizeof z0[0]);
    double w = 1.0;
    for (size_t k = 0; k < nj; k++) {
        w *= k > 0 ? sigma_a / (double)k : 1.0;
        z0[n + k] = w;
    }
    for (size_t i = 0; i < n; i++) {
        double v = 0.0;
        for (size_t k = 0; k < N; k++) {
            v += E[i][k] * z0[k];
        }
        x[i] = v;
    }
}

void ds_modal_forcing_init(ds_modal_forcing *mf, const ds_region_sys *sys, const ds_region_ws *ws,
                           const ds_road_poly *p, double sigma_a, const double x_a[])
{
    size_t n = ws->n;
    size_t nj = ws->n_jet;
    double F[DS_SIM_MAX_JET][DS_MAX_STATE];
    forcing_coefficients(sys, ws, p, F);
    mf->sigma_a = sigma_a;
    if (sys->expm) {
        memcpy(mf->F, F, sizeof F);
        memcpy(mf->x_a, x_a, n * sizeof x_a[0]);
        return;
    }
    for (size_t i = 0; i < n; i++) {
        double complex xi = 0.0;
        for (size_t j = 0; j < n; j++) {
            xi += sys->W[i][j] * x_a[j];
        }
        mf->xi_a[i] = xi;
        double complex g[DS_SIM_MAX_JET];
        for (size_t k = 0; k < nj; k++) {
            double complex s = 0.0;
            for (size_t j = 0; j < n; j++) {
                s += sys->W[i][j] * F[k][j];
            }
            g[k] = s;
        }
        /* Taylor shift to u = sigma - sigma_a: repeated synthetic division (Horner). */
        for (size_t k = 0; k < nj; k++) {
            for (size_t j = nj - 1; j > k; j--) {
                g[j - 1] += sigma_a * g[j];
            }
        }
        for (size_t k = 0; k < nj; k++) {
            mf->gh[i][k] = g[k];
        }
    }
}

void ds_modal_eval(const ds_modal_forcing *mf, const ds_region_sys *sys, const ds_region_ws *ws,
                   const ds_road_poly *p, double sigma, double x[])
{
    size_t n = ws->n;
    size_t nj = ws->n_jet;
    double u = sigma - mf->sigma_a;
    double L = p->length;
    if (sys->expm) {
        expm_solution(sys, n, nj, mf->F, L, mf->sigma_a, u, mf->x_a, x);
        return;
    }
    double complex xi[DS_MAX_STATE];
    for (size_t i = 0; i < n; i++) {
        double complex z = sys->lam[i] * L * u;
        double complex phi[DS_SIM_MAX_JET];
        ds_phi_functions(z, nj - 1, phi);
        double complex forced = 0.0;
        double upow = u;
        for (size_t k = 0; k < nj; k++) {
            forced += mf->gh[i][k] * upow * phi[k];
            upow *= u;
        }
        xi[i] = cexp(z) * mf->xi_a[i] + L * forced;
    }
    for (size_t r = 0; r < n; r++) {
        double complex s = 0.0;
        for (size_t i = 0; i < n; i++) {
            s += sys->V[r][i] * xi[i];
        }
        x[r] = creal(s);
    }
}

/* The nominal transition of a region without a modal form (sys->expm): Phi = exp(h A), and the forced
 * responses to b and to each unit Hermite datum by the augmented exponential. */
static void build_by_expm(ds_region_sys *sys, const ds_region_ws *ws, double h)
{
    size_t n = ws->n;
    size_t nj = ws->n_jet;
    double Z[DS_EXPM_MAX][DS_EXPM_MAX] = {{0}}, E[DS_EXPM_MAX][DS_EXPM_MAX];
    for (size_t i = 0; i < n; i++) {
        for (size_t k = 0; k < n; k++) {
            Z[i][k] = h * sys->A[i][k];
        }
    }
    ds_expm(n, Z, E);
    for (size_t r = 0; r < n; r++) {
        for (size_t col = 0; col < n; col++) {
            sys->Phi[r][col] = E[r][col];
        }
    }
    const double zero[DS_MAX_STATE] = {0};
    double F[DS_SIM_MAX_JET][DS_MAX_STATE] = {{0}};
    for (size_t i = 0; i < n; i++) {
        F[0][i] = sys->b[i];
    }
    expm_solution(sys, n, nj, F, h, 0.0, 1.0, zero, sys->Gam);
    for (size_t w = 0; w < ws->n_wheels; w++) {
        for (size_t m = 0; m < nj; m++) {
            double J[DS_MAX_WHEELS][DS_SIM_MAX_JET] = {{0}};
            J[w][m] = 1.0;
            ds_road_poly p;
            ds_road_poly_from_jets(&p, ws, J, h);
            for (size_t k = 0; k < nj; k++) {
                double a_next = k + 1 < nj ? p.a[w][k + 1] : 0.0;
                for (size_t i = 0; i < n; i++) {
                    F[k][i] = sys->B0[i][w] * p.a[w][k] + sys->B1[i][w] * (double)(k + 1) * a_next / h;
                }
            }
            double x[DS_MAX_STATE];
            expm_solution(sys, n, nj, F, h, 0.0, 1.0, zero, x);
            for (size_t r = 0; r < n; r++) {
                sys->G[w][m][r] = x[r];
            }
        }
    }
}

/* A region's equations with its contact and stop state: the damper pieces' slopes and offsets on the
 * model of ds_region_limit_model, plus M^-1 times the constant generalised force of a wheel in flight. */
static ds_status region_equations(ds_region_sys *sys, const ds_model *model, const ds_damper dampers[],
                                  const ds_region_limits *limits, ds_error *err)
{
    double c[DS_MAX_MOUNTS], f[DS_MAX_MOUNTS];
    ds_model lm;
    double f_stop[DS_MAX_MOUNTS], gen[DS_MAX_DOF];
    ds_region_limit_model(sys, limits, model, &lm, f_stop, gen);
    for (size_t j = 0; j < model->n_mounts; j++) {
        const ds_damper *d = &dampers[j];
        size_t pc = sys->piece[j];
        c[j] = d->slope[pc];
        f[j] = d->offset[pc] + f_stop[j];
        sys->lo[j] = pc == 0 ? -INFINITY : d->bp[pc - 1];
        sys->hi[j] = pc == d->n_bp ? INFINITY : d->bp[pc];
    }
    ds_model_state_space(&lm, c, f, sys->A, sys->B0, sys->B1, sys->b);
    int any = 0;
    for (size_t i = 0; i < model->dof; i++) {
        any |= gen[i] != 0.0;
    }
    if (any) {
        const size_t dof = model->dof;
        double Mlu[DS_MAX_DOF * DS_MAX_DOF], acc[DS_MAX_DOF];
        size_t perm[DS_MAX_DOF];
        for (size_t i = 0; i < dof; i++) {
            for (size_t k = 0; k < dof; k++) {
                Mlu[i * dof + k] = model->M[i][k];
            }
        }
        if (ds_lu_decomp(dof, Mlu, dof, perm, NULL, NULL) != DS_OK) {
            return ds_error_set(err, DS_ENUMERIC, "M", NAN, "mass matrix is singular");
        }
        ds_lu_solve(dof, Mlu, dof, perm, gen, acc);
        for (size_t i = 0; i < dof; i++) {
            sys->b[dof + i] += acc[i];
        }
    }
    return DS_OK;
}

/* Modal decomposition of the region: 0 when it exists and is well conditioned, else a status (the
 * message in err). */
static ds_status region_modes(ds_region_sys *sys, ds_region_ws *ws, ds_error *err);
static void modal_transition(ds_region_sys *sys, const ds_region_ws *ws, double h);

ds_status ds_region_build(ds_region_sys *sys, ds_region_ws *ws, const ds_model *model, const ds_damper dampers[],
                          const ds_region_limits *limits, double h, ds_error *err)
{
    ds_status st = region_equations(sys, model, dampers, limits, err);
    if (st != DS_OK) {
        return st;
    }
    int flying = 0;
    for (size_t w = 0; w < model->n_wheels; w++) {
        flying |= sys->flying[w];
    }
    if (flying) {
        /* A wheel in flight can leave a free rigid-body motion (a whole quarter car in the air): a Jordan
         * block at zero, no modal form, or a nearly defective one that would lose digits. The matrix
         * exponential needs none. */
        sys->expm = 1;
        build_by_expm(sys, ws, h);
    } else {
        st = region_modes(sys, ws, err);
        if (st != DS_OK) {
            return st;
        }
        sys->expm = 0;
        modal_transition(sys, ws, h);
    }
    size_t n = ws->n;
    for (size_t r = 0; r < n; r++) {
        for (size_t col = 0; col < n; col++) {
            sys->T[r][col] = sys->Phi[r][col];
        }
        for (size_t w = 0; w < ws->n_wheels; w++) {
            for (size_t m = 0; m < ws->n_jet; m++) {
                sys->T[r][n + w * ws->n_jet + m] = sys->G[w][m][r];
            }
        }
    }
    sys->built = 1;
    return DS_OK;
}

static ds_status region_modes(ds_region_sys *sys, ds_region_ws *ws, ds_error *err)
{
    size_t n = ws->n;
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++) {
            gsl_matrix_set(ws->A, i, j, sys->A[i][j]);
        }
    }
    int rc = gsl_eigen_nonsymmv(ws->A, ws->eval, ws->evec, ws->eig);
    if (rc != GSL_SUCCESS) {
        return ds_error_set(err, DS_ENUMERIC, NULL, NAN, "eigen-solver failed on a damper region (%s)",
                            gsl_strerror(rc));
    }
    /* W = V^-1 by our own LU (no allocation inside). */
    double complex lu[DS_MAX_STATE * DS_MAX_STATE];
    size_t perm[DS_MAX_STATE];
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++) {
            gsl_complex v = gsl_matrix_complex_get(ws->evec, i, j);
            lu[i * n + j] = GSL_REAL(v) + I * GSL_IMAG(v);
        }
    }
    if (ds_lu_complex_decomp(n, lu, n, perm, NULL, NULL) != DS_OK) {
        return ds_error_set(err, DS_ENUMERIC, NULL, NAN, "eigenvectors of a damper region are singular");
    }
    ds_lu_complex_invert(n, lu, n, perm, &sys->W[0][0], DS_MAX_STATE);
    double vmax = 0.0, wmax = 0.0;
    for (size_t i = 0; i < n; i++) {
        gsl_complex e = gsl_vector_complex_get(ws->eval, i);
        sys->lam[i] = GSL_REAL(e) + I * GSL_IMAG(e);
        for (size_t j = 0; j < n; j++) {
            gsl_complex v = gsl_matrix_complex_get(ws->evec, i, j);
            sys->V[i][j] = GSL_REAL(v) + I * GSL_IMAG(v);
            vmax = fmax(vmax, cabs(sys->V[i][j]));
            wmax = fmax(wmax, cabs(sys->W[i][j]));
        }
    }
    if (!(vmax * wmax * (double)n < MAX_EIGENVECTOR_CONDITION)) {
        return ds_error_set(err, DS_ENUMERIC, NULL, vmax * wmax * (double)n,
                            "a damper region is too close to critically damped for the modal solution "
                            "(eigenvector condition %.3g)",
                            vmax * wmax * (double)n);
    }
    for (size_t i = 0; i < n; i++) {
        for (size_t w = 0; w < ws->n_wheels; w++) {
            double complex s0 = 0.0, s1 = 0.0;
            for (size_t j = 0; j < n; j++) {
                s0 += sys->W[i][j] * sys->B0[j][w];
                s1 += sys->W[i][j] * sys->B1[j][w];
            }
            sys->WB0[i][w] = s0;
            sys->WB1[i][w] = s1;
        }
        double complex sb = 0.0;
        for (size_t j = 0; j < n; j++) {
            sb += sys->W[i][j] * sys->b[j];
        }
        sys->Wb[i] = sb;
    }
    return DS_OK;
}

/* The modal region's nominal transition over h. */
static void modal_transition(ds_region_sys *sys, const ds_region_ws *ws, double h)
{
    size_t n = ws->n;
    size_t nj = ws->n_jet;
    /* Nominal transition: Phi = V e^{lam h} W, and the forced response to each unit Hermite datum, the
     * polynomial it defines pushed through the modal formula at u = 1. */
    double complex ez[DS_MAX_STATE];
    double complex phi[DS_MAX_STATE][DS_SIM_MAX_JET];
    for (size_t i = 0; i < n; i++) {
        ez[i] = cexp(sys->lam[i] * h);
        ds_phi_functions(sys->lam[i] * h, nj - 1, phi[i]);
    }
    for (size_t r = 0; r < n; r++) {
        for (size_t col = 0; col < n; col++) {
            double complex s = 0.0;
            for (size_t i = 0; i < n; i++) {
                s += sys->V[r][i] * ez[i] * sys->W[i][col];
            }
            sys->Phi[r][col] = creal(s);
        }
    }
    /* Mk[r][col] = Re(V diag(h phi_k) W) applied to forcing coefficient vectors. */
    double Mk[DS_SIM_MAX_JET][DS_MAX_STATE][DS_MAX_STATE];
    for (size_t k = 0; k < nj; k++) {
        for (size_t r = 0; r < n; r++) {
            for (size_t col = 0; col < n; col++) {
                double complex s = 0.0;
                for (size_t i = 0; i < n; i++) {
                    s += sys->V[r][i] * h * phi[i][k] * sys->W[i][col];
                }
                Mk[k][r][col] = creal(s);
            }
        }
    }
    for (size_t r = 0; r < n; r++) {
        double s = 0.0;
        for (size_t col = 0; col < n; col++) {
            s += Mk[0][r][col] * sys->b[col];
        }
        sys->Gam[r] = s;
    }
    for (size_t w = 0; w < ws->n_wheels; w++) {
        for (size_t m = 0; m < nj; m++) {
            double J[DS_MAX_WHEELS][DS_SIM_MAX_JET] = {{0}};
            J[w][m] = 1.0;
            ds_road_poly p;
            ds_road_poly_from_jets(&p, ws, J, h);
            for (size_t r = 0; r < n; r++) {
                double s = 0.0;
                for (size_t k = 0; k < nj; k++) {
                    double a_next = k + 1 < nj ? p.a[w][k + 1] : 0.0;
                    for (size_t col = 0; col < n; col++) {
                        double Fk = sys->B0[col][w] * p.a[w][k] + sys->B1[col][w] * (double)(k + 1) * a_next / h;
                        s += Mk[k][r][col] * Fk;
                    }
                }
                sys->G[w][m][r] = s;
            }
        }
    }
}
