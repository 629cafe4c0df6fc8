/* freq.c: frequency response of the linear(ised) model by a direct complex solve at each frequency
 * (docs/models.md; thesis eq. 2.14): (-w^2 M + i w C_lin + K) X = sum_w Y_w (Kt_w + i w Ct_lin_w), with the
 * wheel inputs Y_w = s_w exp(-i w delay_w); then tyre force variation (eq. 2.16) and suspension travel.
 * SPDX-License-Identifier: MIT */
#include <dampspec/freq.h>
#include <dampspec/modes.h>

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double TWO_PI = 6.283185307179586476925286766559;
static const double RAD_TO_DEG = 57.295779513082320876798154814105;

/* A pivot no larger than this many roundings of the assembled terms' size (|w^2 M| + |w C| + |K|,
 * before they cancel) means the system is singular to working precision: an undamped car driven
 * exactly at a natural frequency. The solution would be pure rounding noise (condition >~ 1e14). */
#define SINGULAR_ROUNDINGS 16.0
#define FRF_STACK_POINTS 8 /* up to this many points the scratch results live on the stack */

typedef double complex cplx;

/* Solve Z x = r in place (n <= DS_MAX_DOF) by Gaussian elimination with partial pivoting.
 * Returns 0, or -1 if a pivot is below tiny (singular to working precision). No allocation. */
static int complex_solve(cplx Z[DS_MAX_DOF][DS_MAX_DOF], cplx r[DS_MAX_DOF], size_t n, double tiny)
{
    for (size_t k = 0; k < n; k++) {
        size_t piv = k;
        for (size_t i = k + 1; i < n; i++) {
            if (cabs(Z[i][k]) > cabs(Z[piv][k])) {
                piv = i;
            }
        }
        if (!(cabs(Z[piv][k]) > tiny)) {
            return -1;
        }
        if (piv != k) {
            for (size_t j = k; j < n; j++) {
                cplx t = Z[k][j];
                Z[k][j] = Z[piv][j];
                Z[piv][j] = t;
            }
            cplx t = r[k];
            r[k] = r[piv];
            r[piv] = t;
        }
        for (size_t i = k + 1; i < n; i++) {
            cplx l = Z[i][k] / Z[k][k];
            for (size_t j = k + 1; j < n; j++) {
                Z[i][j] -= l * Z[k][j];
            }
            r[i] -= l * r[k];
        }
    }
    for (size_t k = n; k-- > 0;) {
        cplx s = r[k];
        for (size_t j = k + 1; j < n; j++) {
            s -= Z[k][j] * r[j];
        }
        r[k] = s / Z[k][k];
    }
    return 0;
}

static ds_status check_common(const ds_model *model, const double c_mount[], const double f_hz[], size_t n,
                              const ds_frf_point out[], ds_error *err)
{
    ds_status st = ds_modes_check_linear(model, c_mount, err);
    if (st != DS_OK) {
        return st;
    }
    if (n > 0 && (f_hz == NULL || out == NULL)) {
        return ds_error_set(err, DS_EINVAL, f_hz == NULL ? "f_hz" : "out", NAN, "%s is NULL for %zu frequencies",
                            f_hz == NULL ? "f_hz" : "out", n);
    }
    for (size_t i = 0; i < n; i++) {
        if (!(f_hz[i] > 0.0) || !isfinite(f_hz[i])) {
            return ds_error_set(err, DS_EINVAL, "f_hz", f_hz[i], "frequency f_hz[%zu] = %g Hz: must be finite and > 0",
                                i, f_hz[i]);
        }
    }
    return DS_OK;
}

ds_status ds_frf_compute_linear(const ds_model *model, const double c_mount[], int anti_phase, const double f_hz[],
                                size_t n, ds_frf_point out[], ds_error *err)
{
    ds_status st = check_common(model, c_mount, f_hz, n, out, err);
    if (st != DS_OK || n == 0) {
        return st;
    }
    const size_t dof = model->dof, nw = model->n_wheels, nm = model->n_mounts;
    double C_lin[DS_MAX_DOF][DS_MAX_DOF], Ct_lin[DS_MAX_DOF][DS_MAX_WHEELS];
    ds_model_linear_damping(model, c_mount, C_lin, Ct_lin);

    /* Results go to a scratch array first (allocated once per call), so out is untouched if a
     * frequency turns out singular. */
    ds_frf_point small[FRF_STACK_POINTS]; /* a few points need no allocation (no failure to hide) */
    ds_frf_point *res = n <= FRF_STACK_POINTS ? small : malloc(n * sizeof *res);
    if (res == NULL) {
        return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for %zu frequency-response points", n);
    }

    /* The model's input pattern, and the anti-phase wheels on -y (ds_model_wheel_sign). */
    double sign[DS_MAX_WHEELS];
    for (size_t w = 0; w < nw; w++) {
        sign[w] = ds_model_wheel_sign(model, w, anti_phase);
    }

    for (size_t i = 0; i < n; i++) {
        const double omega = TWO_PI * f_hz[i];
        cplx Z[DS_MAX_DOF][DS_MAX_DOF], X[DS_MAX_DOF], Y[DS_MAX_WHEELS];
        double scale = 0.0;
        for (size_t r = 0; r < dof; r++) {
            for (size_t c = 0; c < dof; c++) {
                double m = -omega * omega * model->M[r][c], d = omega * C_lin[r][c], k = model->K[r][c];
                Z[r][c] = (m + k) + I * d;
                scale = fmax(scale, fabs(m) + fabs(d) + fabs(k));
            }
        }
        /* Road input of wheel w per unit road height: s_w exp(-i w tau_w) (a delay tau is a phase
         * lag w tau). The generalised force it drives is (Kt_w + i w Ct_lin_w) Y_w. */
        for (size_t w = 0; w < nw; w++) {
            Y[w] = sign[w] * cexp(-I * omega * model->delay[w]);
        }
        for (size_t r = 0; r < dof; r++) {
            X[r] = 0.0;
            for (size_t w = 0; w < nw; w++) {
                X[r] += (model->Kt[r][w] + I * omega * Ct_lin[r][w]) * Y[w];
            }
        }
        if (complex_solve(Z, X, dof, SINGULAR_ROUNDINGS * (double)dof * DBL_EPSILON * scale) != 0) {
            if (res != small) {
                free(res);
            }
            return ds_error_set(err, DS_ENUMERIC, "f_hz", f_hz[i],
                                "the %s model is singular at f_hz[%zu] = %.17g Hz (undamped resonance): add damping "
                                "or move the frequency",
                                ds_model_kind_name(model->kind), i, f_hz[i]);
        }

        ds_frf_point *p = &res[i];
        memset(p, 0, sizeof *p);
        p->f_hz = f_hz[i];
        for (size_t r = 0; r < dof; r++) {
            p->q_re[r] = creal(X[r]);
            p->q_im[r] = cimag(X[r]);
        }
        /* Tyre force variation, eq. 2.16 with tyre damping: (k_t + i w c_t)(Y_w - X_wheel), using the
         * wheel's own (delayed, signed) input. quarter1 has no tyre. */
        for (size_t w = 0; w < nw; w++) {
            if (model->has_tyre) {
                cplx f = (model->k_tyre[w] + I * omega * model->c_tyre[w]) * (Y[w] - X[model->wheel_dof[w]]);
                p->tyre_re[w] = creal(f);
                p->tyre_im[w] = cimag(f);
            } else {
                p->tyre_re[w] = NAN;
                p->tyre_im[w] = NAN;
            }
        }
        /* Suspension travel (extension positive): g_j . X + gy_j . Y. */
        for (size_t j = 0; j < nm; j++) {
            cplx t = 0.0;
            for (size_t r = 0; r < dof; r++) {
                t += model->g[j][r] * X[r];
            }
            for (size_t w = 0; w < nw; w++) {
                t += model->gy[j][w] * Y[w];
            }
            p->travel_re[j] = creal(t);
            p->travel_im[j] = cimag(t);
        }
    }
    memcpy(out, res, n * sizeof *res);
    if (res != small) {
        free(res);
    }
    return DS_OK;
}

ds_status ds_frf_compute(const ds_model *model, const ds_damper dampers[], size_t n_dampers, int anti_phase,
                         const double f_hz[], size_t n, ds_frf_point out[], int *linearised, ds_error *err)
{
    double c_mount[DS_MAX_MOUNTS] = {0};
    int lin = 0;
    ds_status st = ds_modes_damper_slopes(model, dampers, n_dampers, c_mount, &lin, err);
    if (st != DS_OK) {
        return st;
    }
    st = ds_frf_compute_linear(model, c_mount, anti_phase, f_hz, n, out, err);
    if (st == DS_OK && linearised != NULL) {
        *linearised = lin;
    }
    return st;
}

ds_status ds_frf_log_grid(double fmin_hz, double fmax_hz, size_t n, double f_hz[], ds_error *err)
{
    if (!(fmin_hz > 0.0) || !isfinite(fmin_hz)) {
        return ds_error_set(err, DS_EINVAL, "fmin_hz", fmin_hz, "fmin_hz = %g Hz: must be finite and > 0", fmin_hz);
    }
    if (!(fmax_hz > fmin_hz) || !isfinite(fmax_hz)) {
        return ds_error_set(err, DS_EINVAL, "fmax_hz", fmax_hz, "fmax_hz = %g Hz: must be finite and > fmin_hz = %g Hz",
                            fmax_hz, fmin_hz);
    }
    if (n < 2) {
        return ds_error_set(err, DS_EINVAL, "n", (double)n, "n = %zu frequencies: must be >= 2", n);
    }
    if (f_hz == NULL) {
        return ds_error_set(err, DS_EINVAL, "f_hz", NAN, "f_hz is NULL");
    }
    const double span = log(fmax_hz / fmin_hz);
    for (size_t i = 0; i < n; i++) {
        f_hz[i] = fmin_hz * exp(span * (double)i / (double)(n - 1));
    }
    /* The ends exactly as given, not as exp(log()) rounds them. */
    f_hz[0] = fmin_hz;
    f_hz[n - 1] = fmax_hz;
    return DS_OK;
}

double ds_frf_mag(double re, double im)
{
    return hypot(re, im);
}

double ds_frf_phase_deg(double re, double im)
{
    return atan2(im, re) * RAD_TO_DEG;
}
