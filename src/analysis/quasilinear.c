/* quasilinear.c: self-consistent (quasi-linear) frequency response of a car with non-linear dampers under a
 * sweep's road law, and the effective damping ratio of a resonance read from it. At each frequency every
 * damper is replaced by its harmonic equivalent c_eq(V) at the damper velocity amplitude V the linearised
 * car itself produces (describing-function method, fundamental harmonic).
 * The travel of the dampers depends on their coefficients C = diag(c_j) through a small matrix only:
 * with Z0 = -w^2 M + i w C_0 + K (no suspension dampers), U = Z0^-1 G, x0 = Z0^-1 r0 (G = [g_j],
 * r0 the road's generalised force, beta_j = gy_j . Y) the Woodbury identity gives
 *     t = G^T X + beta = (I + i w B C)^-1 (a + beta),   B = G^T U,  a = G^T x0,
 * so after one complex solve per frequency every trial of V costs a 1x1 or 2x2 solve.
 * SPDX-License-Identifier: MIT */
#include <dampspec/equiv.h>

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>

static const double TWO_PI = 6.283185307179586476925286766559;

/* Root in V: relative width of the final bracket (close to rounding of V). */
#define V_RTOL 1e-14
#define MAX_ITER 200
/* Gauss-Seidel sweeps over the mounts: stop when no V moves by more than this relative amount. */
#define GS_RTOL 1e-13
#define GS_MAX_SWEEPS 500
/* Points of the geometric scan that looks for the smallest sign change of the root function. */
#define SCAN_POINTS 24
/* Peak search: points of the log scan of a window before the Brent refinement. */
#define PEAK_SCAN 96

typedef double complex cplx;

ds_status ds_road_law_from_sweep(ds_road_law *law, const ds_road *road, ds_error *err)
{
    if (law == NULL || road == NULL || road->kind != DS_ROAD_SWEEP) {
        return ds_error_set(err, DS_EINVAL, "road", NAN, "a quasi-linear response needs a sweep road law");
    }
    law->law = road->amplitude_law;
    law->amplitude = road->amplitude_law == DS_AMPLITUDE_VELOCITY ? road->velocity : road->amplitude;
    law->anti_phase = road->anti_phase;
    return DS_OK;
}

static ds_status check_law(const ds_road_law *law, ds_error *err)
{
    if (law == NULL) {
        return ds_error_set(err, DS_EINVAL, "law", NAN, "road law is NULL");
    }
    if (law->law != DS_AMPLITUDE_DISPLACEMENT && law->law != DS_AMPLITUDE_VELOCITY) {
        return ds_error_set(err, DS_EINVAL, "law", (double)law->law, "road amplitude law %d: must be displacement "
                            "or velocity", (int)law->law);
    }
    if (!(law->amplitude > 0.0) || !isfinite(law->amplitude)) {
        return ds_error_set(err, DS_EINVAL, law->law == DS_AMPLITUDE_VELOCITY ? "velocity" : "amplitude",
                            law->amplitude, "road %s = %g %s: must be finite and > 0",
                            law->law == DS_AMPLITUDE_VELOCITY ? "velocity" : "amplitude", law->amplitude,
                            law->law == DS_AMPLITUDE_VELOCITY ? "m/s" : "m");
    }
    return DS_OK;
}

/* Road height amplitude Y(f) [m] of the law. */
static double road_height(const ds_road_law *law, double f_hz)
{
    return law->law == DS_AMPLITUDE_VELOCITY ? law->amplitude / (TWO_PI * f_hz) : law->amplitude;
}

/* One frequency's reduced problem: everything the travel's dependence on C needs. */
typedef struct reduced {
    size_t nm;
    double omega;
    double Y;                   /* road height amplitude [m] */
    cplx B[DS_MAX_MOUNTS][DS_MAX_MOUNTS];
    cplx ab[DS_MAX_MOUNTS];     /* a + beta: the travel per unit road height with no suspension damping */
    const ds_damper *d;         /* dampers[j] */
    double c0[DS_MAX_MOUNTS];   /* c_eq as V -> 0: the slope at v = 0 (mean of both sides at a kink) */
} reduced;

/* Solve Z x = r (n <= DS_MAX_DOF, m right-hand sides) by Gaussian elimination with partial pivoting;
 * -1 if a pivot is not above tiny. */
static int solve_multi(cplx Z[DS_MAX_DOF][DS_MAX_DOF], cplx R[DS_MAX_DOF][DS_MAX_MOUNTS + 1], size_t n, size_t m,
                       double tiny)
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
            for (size_t j = 0; j < n; j++) {
                cplx t = Z[k][j];
                Z[k][j] = Z[piv][j];
                Z[piv][j] = t;
            }
            for (size_t j = 0; j < m; j++) {
                cplx t = R[k][j];
                R[k][j] = R[piv][j];
                R[piv][j] = t;
            }
        }
        for (size_t i = k + 1; i < n; i++) {
            const cplx l = Z[i][k] / Z[k][k];
            for (size_t j = k + 1; j < n; j++) {
                Z[i][j] -= l * Z[k][j];
            }
            for (size_t j = 0; j < m; j++) {
                R[i][j] -= l * R[k][j];
            }
        }
    }
    for (size_t k = n; k-- > 0;) {
        for (size_t j = 0; j < m; j++) {
            cplx s = R[k][j];
            for (size_t c = k + 1; c < n; c++) {
                s -= Z[k][c] * R[c][j];
            }
            R[k][j] = s / Z[k][k];
        }
    }
    return 0;
}

/* Build the reduced problem at f_hz: one solve of Z0 against [r0, g_1, ..., g_nm]. */
static ds_status reduce(const ds_model *model, const ds_damper dampers[], const ds_road_law *law, double f_hz,
                        reduced *r, ds_error *err)
{
    const size_t dof = model->dof, nw = model->n_wheels, nm = model->n_mounts;
    const double omega = TWO_PI * f_hz;
    cplx Z[DS_MAX_DOF][DS_MAX_DOF], R[DS_MAX_DOF][DS_MAX_MOUNTS + 1], Yw[DS_MAX_WHEELS];
    double scale = 0.0;
    for (size_t i = 0; i < dof; i++) {
        for (size_t j = 0; j < dof; j++) {
            const double m = -omega * omega * model->M[i][j], c = omega * model->C[i][j], k = model->K[i][j];
            Z[i][j] = (m + k) + I * c;
            scale = fmax(scale, fabs(m) + fabs(c) + fabs(k));
        }
    }
    for (size_t w = 0; w < nw; w++) {
        /* The model's input pattern, and the anti-phase wheels on -y, as ds_frf_compute_linear drives them. */
        Yw[w] = ds_model_wheel_sign(model, w, law->anti_phase) * cexp(-I * omega * model->delay[w]);
    }
    for (size_t i = 0; i < dof; i++) {
        R[i][0] = 0.0;
        for (size_t w = 0; w < nw; w++) {
            R[i][0] += (model->Kt[i][w] + I * omega * model->Ct[i][w]) * Yw[w];
        }
        for (size_t j = 0; j < nm; j++) {
            R[i][1 + j] = model->g[j][i];
        }
    }
    /* Without the suspension dampers the car can be undamped (c_t = 0) and singular at its natural
     * frequencies: then the frequency is refused, as ds_frf_compute_linear refuses it. */
    if (solve_multi(Z, R, dof, nm + 1, 16.0 * (double)dof * DBL_EPSILON * scale) != 0) {
        return ds_error_set(err, DS_ENUMERIC, "f_hz", f_hz,
                            "the %s model without its dampers is singular at %.17g Hz: move the frequency",
                            ds_model_kind_name(model->kind), f_hz);
    }
    r->nm = nm;
    r->omega = omega;
    r->Y = road_height(law, f_hz);
    r->d = dampers;
    for (size_t j = 0; j < nm; j++) {
        cplx a = 0.0, beta = 0.0;
        for (size_t i = 0; i < dof; i++) {
            a += model->g[j][i] * R[i][0];
        }
        for (size_t w = 0; w < nw; w++) {
            beta += model->gy[j][w] * Yw[w];
        }
        r->ab[j] = a + beta;
        for (size_t k = 0; k < nm; k++) {
            cplx b = 0.0;
            for (size_t i = 0; i < dof; i++) {
                b += model->g[j][i] * R[i][1 + k];
            }
            r->B[j][k] = b;
        }
        r->c0[j] = ds_damper_linearised(&dampers[j]);
    }
    return DS_OK;
}

/* Travel per unit road height t = (I + i w B C)^-1 (a + beta) for coefficients c[]: closed forms for one
 * and two mounts, Gaussian elimination with partial pivoting beyond (the full car's four). */
static void travel_of(const reduced *r, const double c[], cplx t[])
{
    const cplx iw = I * r->omega;
    const size_t nm = r->nm;
    if (nm == 1) {
        t[0] = r->ab[0] / (1.0 + iw * r->B[0][0] * c[0]);
        return;
    }
    if (nm == 2) {
        const cplx m00 = 1.0 + iw * r->B[0][0] * c[0], m01 = iw * r->B[0][1] * c[1];
        const cplx m10 = iw * r->B[1][0] * c[0], m11 = 1.0 + iw * r->B[1][1] * c[1];
        const cplx det = m00 * m11 - m01 * m10;
        t[0] = (m11 * r->ab[0] - m01 * r->ab[1]) / det;
        t[1] = (m00 * r->ab[1] - m10 * r->ab[0]) / det;
        return;
    }
    cplx Mx[DS_MAX_MOUNTS][DS_MAX_MOUNTS];
    for (size_t i = 0; i < nm; i++) {
        for (size_t k = 0; k < nm; k++) {
            Mx[i][k] = (i == k ? 1.0 : 0.0) + iw * r->B[i][k] * c[k];
        }
        t[i] = r->ab[i];
    }
    for (size_t k = 0; k < nm; k++) {
        size_t piv = k;
        for (size_t i = k + 1; i < nm; i++) {
            if (cabs(Mx[i][k]) > cabs(Mx[piv][k])) {
                piv = i;
            }
        }
        if (piv != k) {
            for (size_t j = 0; j < nm; j++) {
                const cplx tmp = Mx[k][j];
                Mx[k][j] = Mx[piv][j];
                Mx[piv][j] = tmp;
            }
            const cplx tmp = t[k];
            t[k] = t[piv];
            t[piv] = tmp;
        }
        for (size_t i = k + 1; i < nm; i++) {
            const cplx l = Mx[i][k] / Mx[k][k];
            for (size_t j = k + 1; j < nm; j++) {
                Mx[i][j] -= l * Mx[k][j];
            }
            t[i] -= l * t[k];
        }
    }
    for (size_t k = nm; k-- > 0;) {
        cplx sum = t[k];
        for (size_t j = k + 1; j < nm; j++) {
            sum -= Mx[k][j] * t[j];
        }
        t[k] = sum / Mx[k][k];
    }
}

static double c_eq_at(const ds_damper *d, double V, double c0)
{
    if (!(V > 0.0)) {
        return c0;
    }
    double c = c0;
    (void)ds_damper_equivalent(d, DS_EQUIV_HARMONIC, V, &c, NULL);
    return c;
}

/* Root function of mount j with the other mounts' V held: g(V) = V - w Y |t_j(c_eq(V))|. */
typedef struct root_ctx {
    const reduced *r;
    size_t j;
    double V[DS_MAX_MOUNTS];
} root_ctx;

static double root_fn(double Vj, void *p)
{
    root_ctx *ctx = p;
    const reduced *r = ctx->r;
    double c[DS_MAX_MOUNTS];
    for (size_t k = 0; k < r->nm; k++) {
        const double V = k == ctx->j ? Vj : ctx->V[k];
        c[k] = c_eq_at(&r->d[k], V, r->c0[k]);
    }
    cplx t[DS_MAX_MOUNTS];
    travel_of(r, c, t);
    return Vj - r->omega * r->Y * cabs(t[ctx->j]);
}

/* The smallest root of root_fn in V_j > 0: a geometric scan up from a small fraction of the linear
 * (v = 0) velocity, widened until the function turns positive, then Brent on the first sign change. */
static ds_status scalar_root(root_ctx *ctx, gsl_root_fsolver *s, double *V_out, ds_error *err)
{
    const reduced *r = ctx->r;
    gsl_function fn = {root_fn, ctx};
    const double g0 = root_fn(0.0, ctx);
    if (!(g0 < 0.0)) {
        *V_out = 0.0; /* the damper does not move (a node of the mode shape) */
        return DS_OK;
    }
    /* Linear response at v = 0 gives the scale; the root lies where g turns positive. */
    double hi = -g0;
    size_t grow = 0;
    while (!(root_fn(hi, ctx) > 0.0)) {
        hi *= 2.0;
        if (++grow > 200 || !isfinite(hi)) {
            return ds_error_set(err, DS_ENUMERIC, "f_hz", r->omega / TWO_PI,
                                "no damper velocity amplitude is self-consistent at %g Hz", r->omega / TWO_PI);
        }
    }
    double lo = 0.0, prev = hi * 1e-6;
    if (root_fn(prev, ctx) > 0.0) {
        hi = prev;
    } else {
        lo = prev;
        const double ratio = pow(hi / prev, 1.0 / SCAN_POINTS);
        for (size_t i = 1; i <= SCAN_POINTS; i++) {
            const double V = i == SCAN_POINTS ? hi : prev * ratio;
            if (root_fn(V, ctx) > 0.0) {
                hi = V;
                break;
            }
            lo = prev = V;
        }
    }
    gsl_root_fsolver_set(s, &fn, lo, hi);
    for (size_t it = 0; it < MAX_ITER; it++) {
        if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS) {
            break;
        }
        lo = gsl_root_fsolver_x_lower(s);
        hi = gsl_root_fsolver_x_upper(s);
        if (gsl_root_test_interval(lo, hi, 0.0, V_RTOL) == GSL_SUCCESS) {
            *V_out = gsl_root_fsolver_root(s);
            return DS_OK;
        }
    }
    return ds_error_set(err, DS_ENUMERIC, "f_hz", r->omega / TWO_PI,
                        "the damper velocity amplitude did not converge at %g Hz", r->omega / TWO_PI);
}

/* Self-consistent V at one frequency: the scalar root, or Gauss-Seidel sweeps of scalar roots. */
static ds_status solve_frequency(const reduced *r, gsl_root_fsolver *s, double V[], ds_error *err)
{
    root_ctx ctx = {.r = r};
    for (size_t j = 0; j < r->nm; j++) {
        ctx.V[j] = 0.0;
    }
    for (size_t sweep = 0; sweep < GS_MAX_SWEEPS; sweep++) {
        double change = 0.0;
        for (size_t j = 0; j < r->nm; j++) {
            ctx.j = j;
            double Vj = 0.0;
            ds_status st = scalar_root(&ctx, s, &Vj, err);
            if (st != DS_OK) {
                return st;
            }
            if (Vj > 0.0) {
                change = fmax(change, fabs(Vj - ctx.V[j]) / Vj);
            }
            ctx.V[j] = Vj;
        }
        if (r->nm == 1 || change <= GS_RTOL) {
            memcpy(V, ctx.V, r->nm * sizeof V[0]);
            return DS_OK;
        }
    }
    return ds_error_set(err, DS_ENUMERIC, "f_hz", r->omega / TWO_PI,
                        "the mounts' damper velocity amplitudes did not settle at %g Hz", r->omega / TWO_PI);
}

static ds_status check_inputs(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                              const ds_road_law *law, ds_error *err)
{
    double c[DS_MAX_MOUNTS];
    ds_status st = ds_modes_damper_slopes(model, dampers, n_dampers, c, NULL, err);
    if (st != DS_OK) {
        return st;
    }
    st = ds_modes_check_linear(model, c, err);
    if (st != DS_OK) {
        return st;
    }
    return check_law(law, err);
}

/* The solution at one frequency: V, c_eq and the full response point. */
static ds_status point_at(const ds_model *model, const ds_damper dampers[], const ds_road_law *law, double f_hz,
                          gsl_root_fsolver *s, ds_frf_point *pt, double V[], double c[], ds_error *err)
{
    reduced r;
    ds_status st = reduce(model, dampers, law, f_hz, &r, err);
    if (st != DS_OK) {
        return st;
    }
    st = solve_frequency(&r, s, V, err);
    if (st != DS_OK) {
        return st;
    }
    for (size_t j = 0; j < r.nm; j++) {
        c[j] = c_eq_at(&dampers[j], V[j], r.c0[j]);
    }
    /* The response itself through the ordinary linear solver, at the coefficients found. */
    return ds_frf_compute_linear(model, c, law->anti_phase, &f_hz, 1, pt, err);
}

ds_status ds_frf_quasilinear(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                             const ds_road_law *law, const double f_hz[], size_t n, ds_frf_point out[],
                             double v_amp[], double c_eq[], ds_error *err)
{
    ds_status st = check_inputs(model, dampers, n_dampers, law, err);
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
    if (n == 0) {
        return DS_OK;
    }
    const size_t nm = model->n_mounts;
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    ds_frf_point *res = malloc(n * sizeof *res);
    double *vbuf = malloc(2 * n * nm * sizeof *vbuf);
    if (s == NULL || res == NULL || vbuf == NULL) {
        gsl_root_fsolver_free(s);
        free(res);
        free(vbuf);
        return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for a quasi-linear response of %zu points", n);
    }
    for (size_t i = 0; i < n && st == DS_OK; i++) {
        st = point_at(model, dampers, law, f_hz[i], s, &res[i], vbuf + i * nm, vbuf + (n + i) * nm, err);
    }
    if (st == DS_OK) {
        memcpy(out, res, n * sizeof *res);
        if (v_amp != NULL) {
            memcpy(v_amp, vbuf, n * nm * sizeof *vbuf);
        }
        if (c_eq != NULL) {
            memcpy(c_eq, vbuf + n * nm, n * nm * sizeof *vbuf);
        }
    }
    gsl_root_fsolver_free(s);
    free(res);
    free(vbuf);
    return st;
}

/* ---- effective damping ratio of a resonance ---- */

typedef struct peak_ctx {
    const ds_model *model;
    const ds_damper *dampers;
    const ds_road_law *law;
    gsl_root_fsolver *s;
    size_t coord;
    double level; /* half-power target (used by half_fn) */
    ds_status st;
    ds_error *err;
} peak_ctx;

/* |X_coord| per unit road height of the quasi-linear response at f (negated for the minimiser). */
static double magnitude_at(peak_ctx *p, double f_hz)
{
    if (p->st != DS_OK) {
        return NAN;
    }
    ds_frf_point pt;
    double V[DS_MAX_MOUNTS], c[DS_MAX_MOUNTS];
    p->st = point_at(p->model, p->dampers, p->law, f_hz, p->s, &pt, V, c, p->err);
    return p->st == DS_OK ? hypot(pt.q_re[p->coord], pt.q_im[p->coord]) : NAN;
}

static double neg_mag_log(double lf, void *vp)
{
    return -magnitude_at(vp, exp(lf));
}

static double half_fn(double lf, void *vp)
{
    peak_ctx *p = vp;
    return magnitude_at(p, exp(lf)) - p->level;
}

/* Crossing of half_fn (|X| = level) between log-frequencies a and b, by Brent. */
static ds_status find_crossing(peak_ctx *p, double a, double b, double *f_out)
{
    gsl_root_fsolver *rs = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (rs == NULL) {
        return ds_error_set(p->err, DS_ENOMEM, NULL, NAN, "out of memory for a root solver");
    }
    gsl_function fn = {half_fn, p};
    const double lo = fmin(a, b), hi = fmax(a, b);
    *f_out = NAN;
    if (gsl_root_fsolver_set(rs, &fn, lo, hi) == GSL_SUCCESS) {
        for (size_t it = 0; it < MAX_ITER && p->st == DS_OK; it++) {
            if (gsl_root_fsolver_iterate(rs) != GSL_SUCCESS) {
                break;
            }
            if (gsl_root_test_interval(gsl_root_fsolver_x_lower(rs), gsl_root_fsolver_x_upper(rs), 1e-13, 0.0) ==
                GSL_SUCCESS) {
                *f_out = exp(gsl_root_fsolver_root(rs));
                break;
            }
        }
    }
    gsl_root_fsolver_free(rs);
    return p->st;
}

ds_status ds_equiv_zeta_compute(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                const ds_road_law *law, ds_equiv_resonance which, ds_equiv_zeta *out, ds_error *err)
{
    ds_status st = check_inputs(model, dampers, n_dampers, law, err);
    if (st != DS_OK) {
        return st;
    }
    if (which != DS_RESONANCE_BODY && which != DS_RESONANCE_WHEEL_HOP) {
        return ds_error_set(err, DS_EINVAL, "which", (double)which, "resonance %d: must be body or wheel hop",
                            (int)which);
    }
    if (which == DS_RESONANCE_WHEEL_HOP && !model->has_tyre) {
        return ds_error_set(err, DS_EINVAL, "which", (double)which, "the %s model has no wheel hop",
                            ds_model_kind_name(model->kind));
    }
    if (out == NULL) {
        return ds_error_set(err, DS_EINVAL, "out", NAN, "out is NULL");
    }
    /* Windows from the modes at v = 0: the body's and the wheel's natural frequencies. */
    ds_modes m0;
    st = ds_modes_compute(model, dampers, n_dampers, &m0, err);
    if (st != DS_OK) {
        return st;
    }
    double f_body = NAN, f_wheel = NAN;
    for (size_t i = 0; i < m0.n; i++) {
        const ds_mode *md = &m0.mode[i];
        const int wheel = ds_modes_is_wheel_label(md->label);
        if (!wheel && isnan(f_body)) {
            f_body = md->f_n;
        }
        if (wheel && md->oscillatory && isnan(f_wheel)) {
            f_wheel = md->f_n;
        }
    }
    if (isnan(f_wheel)) {
        /* No oscillatory wheel mode at v = 0 (stiff dampers or quarter1): the tyre alone sets its scale. */
        f_wheel = model->has_tyre ? sqrt(model->k_tyre[0] / model->M[model->wheel_dof[0]][model->wheel_dof[0]]) /
                                        TWO_PI
                                  : 3.0 * f_body;
    }
    const double f_mid = sqrt(f_body * f_wheel);
    double f_lo = f_body / 3.0, f_hi = f_mid;
    /* The body coordinate the road drives: bounce in phase; under an anti-phase road the roll (or, where
     * the car has none, the pitch) coordinate. */
    size_t coord = 0;
    if (law->anti_phase) {
        for (size_t k = model->dof; k-- > 0;) {
            if (strcmp(model->coord[k], "roll") == 0 || (coord == 0 && strcmp(model->coord[k], "pitch") == 0)) {
                coord = k;
            }
        }
    }
    if (which == DS_RESONANCE_WHEEL_HOP) {
        f_lo = f_mid;
        f_hi = 2.5 * f_wheel;
        coord = model->wheel_dof[0];
    }
    if (!model->has_tyre) {
        f_hi = 3.0 * f_body;
    }

    peak_ctx p = {.model = model, .dampers = dampers, .law = law, .coord = coord, .st = DS_OK, .err = err};
    p.s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_min_fminimizer *mz = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (p.s == NULL || mz == NULL) {
        gsl_root_fsolver_free(p.s);
        gsl_min_fminimizer_free(mz);
        return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the peak search");
    }
    /* Log scan of the window, then Brent minimisation of -|X| in log f around the largest sample. */
    const double l0 = log(f_lo), l1 = log(f_hi);
    double best = -INFINITY, mags[PEAK_SCAN];
    size_t ib = 0;
    for (size_t i = 0; i < PEAK_SCAN && p.st == DS_OK; i++) {
        mags[i] = magnitude_at(&p, exp(l0 + (l1 - l0) * (double)i / (PEAK_SCAN - 1)));
        if (mags[i] > best) {
            best = mags[i];
            ib = i;
        }
    }
    double lpk = NAN;
    if (p.st == DS_OK && (ib == 0 || ib == PEAK_SCAN - 1)) {
        p.st = ds_error_set(err, DS_ENUMERIC, "which", (double)which,
                            "the quasi-linear %s response has no peak between %g and %g Hz",
                            which == DS_RESONANCE_BODY ? "body" : "wheel", f_lo, f_hi);
    }
    if (p.st == DS_OK) {
        const double step = (l1 - l0) / (PEAK_SCAN - 1);
        const double a = l0 + step * (double)(ib - 1), b = l0 + step * (double)(ib + 1), x = l0 + step * (double)ib;
        gsl_function fn = {neg_mag_log, &p};
        lpk = x;
        if (gsl_min_fminimizer_set_with_values(mz, &fn, x, -mags[ib], a, -mags[ib - 1], b, -mags[ib + 1]) ==
            GSL_SUCCESS) {
            for (size_t it = 0; it < MAX_ITER && p.st == DS_OK; it++) {
                if (gsl_min_fminimizer_iterate(mz) != GSL_SUCCESS) {
                    break;
                }
                lpk = gsl_min_fminimizer_x_minimum(mz);
                if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(mz), gsl_min_fminimizer_x_upper(mz), 1e-12,
                                          0.0) == GSL_SUCCESS) {
                    break;
                }
            }
        }
    }
    ds_equiv_zeta res;
    memset(&res, 0, sizeof res);
    res.which = which;
    if (p.st == DS_OK) {
        res.f_peak_hz = exp(lpk);
        ds_frf_point pt;
        p.st = point_at(model, dampers, law, res.f_peak_hz, p.s, &pt, res.v_amp, res.c_eq, err);
        if (p.st == DS_OK) {
            res.peak = hypot(pt.q_re[coord], pt.q_im[coord]);
        }
    }
    /* Half-power points: where |X| falls to peak / sqrt 2 on each side, inside the window. */
    res.zeta_half_power = NAN;
    if (p.st == DS_OK) {
        p.level = res.peak / sqrt(2.0);
        double f_a = NAN, f_b = NAN;
        for (size_t i = ib + 1; i-- > 0 && p.st == DS_OK;) {
            if (mags[i] < p.level) {
                const double step = (l1 - l0) / (PEAK_SCAN - 1);
                p.st = find_crossing(&p, l0 + step * (double)i, fmin(lpk, l0 + step * (double)(i + 1)), &f_a);
                break;
            }
        }
        for (size_t i = ib; i < PEAK_SCAN && p.st == DS_OK; i++) {
            if (mags[i] < p.level) {
                const double step = (l1 - l0) / (PEAK_SCAN - 1);
                p.st = find_crossing(&p, fmax(lpk, l0 + step * (double)(i - 1)), l0 + step * (double)i, &f_b);
                break;
            }
        }
        if (p.st == DS_OK && isfinite(f_a) && isfinite(f_b)) {
            res.zeta_half_power = (f_b - f_a) / (2.0 * res.f_peak_hz);
        }
    }
    gsl_root_fsolver_free(p.s);
    gsl_min_fminimizer_free(mz);
    if (p.st != DS_OK) {
        return p.st;
    }
    /* The pole pair of the car linearised at the peak's amplitudes. */
    ds_modes mq;
    st = ds_modes_compute_linear(model, res.c_eq, &mq, err);
    if (st != DS_OK) {
        return st;
    }
    /* The mode of that kind closest to the peak in frequency; a symmetric half car's two wheel modes are
     * close together, so there the one the road law drives (in phase: hop; anti-phase: tramp) wins. */
    const char *preferred = model->coord[coord]; /* body: the mode named as its coordinate */
    if (which == DS_RESONANCE_WHEEL_HOP) {
        preferred = NULL;
        if (model->n_wheels >= 2) {
            preferred = model->kind == DS_MODEL_HALF_PITCH ? (law->anti_phase ? "hop_anti_phase" : "hop_in_phase")
                                                           : (law->anti_phase ? "tramp" : "hop");
        }
    }
    const ds_mode *pick = NULL;
    for (size_t i = 0; i < mq.n; i++) {
        const ds_mode *md = &mq.mode[i];
        const int wheel = ds_modes_is_wheel_label(md->label);
        if (!md->oscillatory || wheel != (which == DS_RESONANCE_WHEEL_HOP)) {
            continue;
        }
        if (preferred != NULL && strcmp(md->label, preferred) == 0) {
            pick = md;
            break;
        }
        if (pick == NULL || fabs(md->f_n - res.f_peak_hz) < fabs(pick->f_n - res.f_peak_hz)) {
            pick = md;
        }
    }
    if (pick == NULL) {
        return ds_error_set(err, DS_ENUMERIC, "which", (double)which,
                            "no oscillatory %s mode at the quasi-linear peak (%g Hz): the pair is over-damped",
                            which == DS_RESONANCE_BODY ? "body" : "wheel-hop", res.f_peak_hz);
    }
    res.mode = *pick;
    res.zeta = pick->zeta;
    *out = res;
    return DS_OK;
}
