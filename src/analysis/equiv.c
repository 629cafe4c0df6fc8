/* equiv.c: equivalent linear damping of a piecewise-linear F-v curve in closed form, and the modes of
 * the car with every damper replaced by it. Harmonic: the describing function's fundamental (equal energy
 * per cycle of v = V sin(w t)); Gaussian: statistical linearisation E[F(v) v] / sigma^2. Each linear piece
 * F = s v + o contributes integrals of sin^2 and sin (harmonic) or of v^2 and v against the normal
 * density (Gaussian), which have the antiderivatives used below.
 * SPDX-License-Identifier: MIT */
#include <dampspec/equiv.h>

#include <math.h>
#include <string.h>

static const double PI = 3.14159265358979323846264338327950;
static const double INV_SQRT2 = 0.70710678118654752440084436210485;
static const double INV_SQRT_2PI = 0.39894228040143267793994605993438;

const char *ds_equiv_kind_name(ds_equiv_kind kind)
{
    switch (kind) {
    case DS_EQUIV_HARMONIC:
        return "harmonic";
    case DS_EQUIV_GAUSSIAN:
        return "gaussian";
    }
    return "unknown";
}

ds_status ds_equiv_kind_parse(const char *text, ds_equiv_kind *kind, ds_error *err)
{
    if (text != NULL && strcmp(text, "harmonic") == 0) {
        *kind = DS_EQUIV_HARMONIC;
        return DS_OK;
    }
    if (text != NULL && strcmp(text, "gaussian") == 0) {
        *kind = DS_EQUIV_GAUSSIAN;
        return DS_OK;
    }
    return ds_error_set(err, DS_EINVAL, "equivalent", NAN, "equivalent '%s': must be harmonic or gaussian",
                        text == NULL ? "(null)" : text);
}

/* Harmonic antiderivatives in u = sin(th), th in [0, pi/2]:
 * S2(u) = int sin^2 = (th - sin th cos th) / 2, S1(u) = int sin = -cos th. */
static double s2(double u)
{
    return 0.5 * (asin(u) - u * sqrt(fmax(0.0, 1.0 - u * u)));
}

static double s1(double u)
{
    return -sqrt(fmax(0.0, 1.0 - u * u));
}

/* c_eq(V) = 1/(pi V) int_0^{2 pi} F(V sin th) sin th dth
 *         = 2/(pi V) int_0^{pi/2} [F(V sin th) - F(-V sin th)] sin th dth   (the half-waves are symmetric)
 * A piece F = s v + o on [a, b] is met in rebound for u = v/V in [max(a,0), min(b,V)]/V, where it adds
 * s V [S2] + o [S1], and in compression (v = -V u) for u in [max(-b,0), min(-a,V)]/V, adding
 * s V [S2] - o [S1]. Offsets cancel between the half-waves for a curve through the origin. */
static double harmonic(const ds_damper *d, double V)
{
    double sum = 0.0;
    for (size_t i = 0; i <= d->n_bp; i++) {
        const double a = i == 0 ? -INFINITY : d->bp[i - 1];
        const double b = i == d->n_bp ? INFINITY : d->bp[i];
        const double s = d->slope[i], o = d->offset[i];
        /* rebound half-wave */
        double lo = fmax(a, 0.0), hi = fmin(b, V);
        if (hi > lo) {
            const double ul = lo / V, uh = hi / V;
            sum += s * V * (s2(uh) - s2(ul)) + o * (s1(uh) - s1(ul));
        }
        /* compression half-wave */
        lo = fmax(-b, 0.0);
        hi = fmin(-a, V);
        if (hi > lo) {
            const double ul = lo / V, uh = hi / V;
            sum += s * V * (s2(uh) - s2(ul)) - o * (s1(uh) - s1(ul));
        }
    }
    return 2.0 * sum / (PI * V);
}

/* Standard normal density and Phi(zb) - Phi(za) for za <= zb, each tail through erfc so that pieces far
 * out keep their relative accuracy. */
static double phi(double z)
{
    return isinf(z) ? 0.0 : INV_SQRT_2PI * exp(-0.5 * z * z);
}

static double z_phi(double z)
{
    return isinf(z) ? 0.0 : z * phi(z);
}

static double phi_cdf_diff(double za, double zb)
{
    if (za >= 0.0) {
        return 0.5 * (erfc(za * INV_SQRT2) - erfc(zb * INV_SQRT2));
    }
    if (zb <= 0.0) {
        return 0.5 * (erfc(-zb * INV_SQRT2) - erfc(-za * INV_SQRT2));
    }
    return 0.5 * (erf(zb * INV_SQRT2) - erf(za * INV_SQRT2));
}

/* c_eq(sigma) = E[F(v) v] / sigma^2. With z = v / sigma and phi the standard density, a piece
 * F = s v + o on [a, b] adds  s [Phi(z) - z phi(z)]_za^zb - (o / sigma) [phi(z)]_za^zb,
 * from int z^2 phi = Phi - z phi and int z phi = -phi. */
static double gaussian(const ds_damper *d, double sigma)
{
    double sum = 0.0;
    for (size_t i = 0; i <= d->n_bp; i++) {
        const double za = i == 0 ? -INFINITY : d->bp[i - 1] / sigma;
        const double zb = i == d->n_bp ? INFINITY : d->bp[i] / sigma;
        const double s = d->slope[i], o = d->offset[i];
        sum += s * (phi_cdf_diff(za, zb) - (z_phi(zb) - z_phi(za))) - (o / sigma) * (phi(zb) - phi(za));
    }
    return sum;
}

ds_status ds_damper_equivalent(const ds_damper *d, ds_equiv_kind kind, double level, double *c_eq, ds_error *err)
{
    if (d == NULL || c_eq == NULL) {
        return ds_error_set(err, DS_EINVAL, d == NULL ? "damper" : "c_eq", NAN, "%s is NULL",
                            d == NULL ? "damper" : "c_eq");
    }
    if (!(level > 0.0) || !isfinite(level)) {
        return ds_error_set(err, DS_EINVAL, "level", level, "%s level = %g m/s: must be finite and > 0",
                            kind == DS_EQUIV_GAUSSIAN ? "gaussian RMS velocity" : "harmonic velocity amplitude",
                            level);
    }
    switch (kind) {
    case DS_EQUIV_HARMONIC:
        *c_eq = harmonic(d, level);
        return DS_OK;
    case DS_EQUIV_GAUSSIAN:
        *c_eq = gaussian(d, level);
        return DS_OK;
    }
    return ds_error_set(err, DS_EINVAL, "kind", (double)kind, "equivalent kind %d: must be harmonic or gaussian",
                        (int)kind);
}

ds_status ds_modes_equivalent(const ds_model *model, const ds_damper dampers[], size_t n_dampers, ds_equiv_kind kind,
                              double level, ds_modes *out, double c_eq_out[], ds_error *err)
{
    double c[DS_MAX_MOUNTS] = {0};
    /* Checks the model, the damper array and its length the same way ds_modes_compute does. */
    ds_status st = ds_modes_damper_slopes(model, dampers, n_dampers, c, NULL, err);
    if (st != DS_OK) {
        return st;
    }
    for (size_t j = 0; j < model->n_mounts; j++) {
        st = ds_damper_equivalent(&dampers[j], kind, level, &c[j], err);
        if (st != DS_OK) {
            return st;
        }
    }
    ds_modes res;
    st = ds_modes_compute_linear(model, c, &res, err);
    if (st != DS_OK) {
        return st;
    }
    res.linearised = 0;
    if (out != NULL) {
        *out = res;
    }
    if (c_eq_out != NULL) {
        memcpy(c_eq_out, c, model->n_mounts * sizeof c[0]);
    }
    return DS_OK;
}
