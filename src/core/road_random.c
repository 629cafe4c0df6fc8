/* road_random.c: ISO 8608 random roads by harmonic superposition with random phases
 * (include/dampspec/road.h, ds_road_lines): the lines, the class table, the PSD and the closed-form jets
 * of the sum of sines (with its raised-cosine fade-in), so the exact integrator follows the road exactly.
 * SPDX-License-Identifier: MIT */
#include "road_impl.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_bessel.h>
#include <gsl/gsl_sf_gamma.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

ds_status ds_iso8608_class_gd0(const char *cls, double *gd0, ds_error *err)
{
    if (cls != NULL && strlen(cls) == 1) {
        int c = toupper((unsigned char)cls[0]);
        if (c >= 'A' && c <= 'H') {
            /* ISO 8608 class geometric means: Gd(n0) = 16e-6 m^3 x 4^(class - A). */
            *gd0 = 16e-6 * pow(4.0, (double)(c - 'A'));
            return DS_OK;
        }
    }
    return ds_error_set(err, DS_EINVAL, "class", NAN, "ISO 8608 class '%s': accepted A, B, C, D, E, F, G or H",
                        cls ? cls : "(null)");
}

double ds_road_psd_spatial(double gd0, double waviness, double n_cyc)
{
    return n_cyc > 0.0 ? gd0 * pow(n_cyc / DS_ISO8608_N0, -waviness) : 0.0;
}

/* int_a^b gd0 (n/n0)^-w dn in closed form. */
static double psd_integral(double gd0, double w, double a, double b)
{
    const double n0 = DS_ISO8608_N0;
    if (fabs(w - 1.0) < 1e-12) {
        return gd0 * n0 * log(b / a);
    }
    return gd0 * pow(n0, w) * (pow(b, 1.0 - w) - pow(a, 1.0 - w)) / (1.0 - w);
}

/* Coherence (cross-spectrum over auto-spectrum) of two parallel tracks B apart on an isotropic surface
 * with Gd ~ n^-w: rho = 2^(1-nu)/Gamma(nu) u^nu K_nu(u), u = 2 pi n B, nu = w/2 (Dodds and Robson 1973). */
static double isotropic_coherence(double n_cyc, double width, double w)
{
    const double u = 2.0 * M_PI * n_cyc * width;
    const double nu = 0.5 * w;
    if (u < 1e-12) {
        return 1.0;
    }
    if (u > 700.0) {
        return 0.0;
    }
    gsl_sf_result kr;
    if (gsl_sf_bessel_Knu_e(nu, u, &kr) != GSL_SUCCESS) {
        return 0.0;
    }
    double rho = pow(2.0, 1.0 - nu) / gsl_sf_gamma(nu) * pow(u, nu) * kr.val;
    return rho < 0.0 ? 0.0 : (rho > 1.0 ? 1.0 : rho);
}

void ds_road_lines_free(ds_road_lines *lines)
{
    if (lines == NULL) {
        return;
    }
    free(lines->n_cyc);
    free(lines->omega);
    free(lines->amp);
    free(lines->phase);
    free(lines->amp2);
    free(lines->phase2);
    free(lines);
}

ds_status ds_road_lines_alloc(double gd0, double waviness, double n_lo, double n_hi, double speed, double fade,
                              unsigned lines_per_octave, unsigned long seed, ds_track_mode tracks,
                              double track_width, ds_road_lines **out, ds_error *err)
{
    if (out == NULL) {
        return ds_error_set(err, DS_EINVAL, "out", NAN, "ds_road_lines_alloc: out is NULL");
    }
    *out = NULL;
    if (!(isfinite(gd0) && gd0 > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "gd0", gd0, "road Gd(n0) = %g m^3: must be a finite number > 0", gd0);
    }
    if (!(isfinite(waviness) && waviness > 0.0 && waviness < 10.0)) {
        return ds_error_set(err, DS_EINVAL, "waviness", waviness, "road waviness w = %g: must be > 0 and < 10",
                            waviness);
    }
    if (!(isfinite(n_lo) && n_lo > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "n_lo", n_lo, "road band start = %g cycles/m: must be > 0", n_lo);
    }
    if (!(isfinite(n_hi) && n_hi > n_lo)) {
        return ds_error_set(err, DS_EINVAL, "n_hi", n_hi, "road band end = %g cycles/m: must be above its start %g",
                            n_hi, n_lo);
    }
    if (!(isfinite(speed) && speed > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "speed", speed, "speed = %g m/s: must be a finite number > 0", speed);
    }
    if (!(isfinite(fade) && fade >= 0.0)) {
        return ds_error_set(err, DS_EINVAL, "fade", fade, "road fade-in = %g s: must be >= 0", fade);
    }
    if (lines_per_octave < 1 || lines_per_octave > 4096) {
        return ds_error_set(err, DS_EINVAL, "lines_per_octave", (double)lines_per_octave,
                            "road lines per octave = %u: must be 1 to 4096", lines_per_octave);
    }
    if (tracks != DS_TRACKS_IDENTICAL && tracks != DS_TRACKS_INDEPENDENT && tracks != DS_TRACKS_COHERENT) {
        return ds_error_set(err, DS_EINVAL, "tracks", (double)tracks, "track mode %d: unknown", (int)tracks);
    }
    if (tracks == DS_TRACKS_COHERENT && !(isfinite(track_width) && track_width > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "track_width", track_width, "track width = %g m: must be > 0",
                            track_width);
    }
    const double octaves = log2(n_hi / n_lo);
    const double nd = ceil(octaves * (double)lines_per_octave - 1e-9);
    if (nd > 1e6) {
        return ds_error_set(err, DS_EINVAL, "n_hi", n_hi, "road band %g-%g cycles/m at %u lines per octave is "
                            "%.0f lines: more than 1e6", n_lo, n_hi, lines_per_octave, nd);
    }
    const size_t n = nd < 1.0 ? 1 : (size_t)nd;
    ds_road_lines *l = calloc(1, sizeof *l);
    if (l == NULL) {
        return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the road lines");
    }
    l->gd0 = gd0;
    l->waviness = waviness;
    l->n_lo = n_lo;
    l->n_hi = n_hi;
    l->speed = speed;
    l->fade = fade;
    l->tracks = tracks;
    l->track_width = track_width;
    l->seed = seed;
    l->n = n;
    l->n_cyc = malloc(n * sizeof *l->n_cyc);
    l->omega = malloc(n * sizeof *l->omega);
    l->amp = malloc(n * sizeof *l->amp);
    l->phase = malloc(n * sizeof *l->phase);
    l->amp2 = malloc(n * sizeof *l->amp2);
    l->phase2 = malloc(n * sizeof *l->phase2);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!l->n_cyc || !l->omega || !l->amp || !l->phase || !l->amp2 || !l->phase2 || rng == NULL) {
        gsl_rng_free(rng);
        ds_road_lines_free(l);
        return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for %zu road lines", n);
    }
    gsl_rng_set(rng, seed);
    /* n equal bins in log n; the last ends exactly at n_hi. */
    const double ratio = log(n_hi / n_lo) / (double)n;
    for (size_t k = 0; k < n; k++) {
        const double a = n_lo * exp(ratio * (double)k);
        const double b = k + 1 == n ? n_hi : n_lo * exp(ratio * (double)(k + 1));
        const double u = gsl_rng_uniform(rng);
        const double ph = 2.0 * M_PI * gsl_rng_uniform(rng);
        l->n_cyc[k] = a * exp(u * log(b / a));
        l->omega[k] = 2.0 * M_PI * l->n_cyc[k] * speed;
        l->amp[k] = sqrt(2.0 * psd_integral(gd0, waviness, a, b));
        l->phase[k] = ph;
    }
    for (size_t k = 0; k < n; k++) {
        if (tracks == DS_TRACKS_IDENTICAL) {
            l->amp2[k] = l->amp[k];
            l->phase2[k] = l->phase[k];
            continue;
        }
        const double psi = 2.0 * M_PI * gsl_rng_uniform(rng);
        const double rho = tracks == DS_TRACKS_COHERENT ? isotropic_coherence(l->n_cyc[k], track_width, waviness)
                                                        : 0.0;
        const double s = sqrt(1.0 - rho * rho);
        const double re = rho * cos(l->phase[k]) + s * cos(psi);
        const double im = rho * sin(l->phase[k]) + s * sin(psi);
        l->amp2[k] = l->amp[k] * hypot(re, im);
        l->phase2[k] = atan2(im, re);
    }
    gsl_rng_free(rng);
    *out = l;
    return DS_OK;
}

double ds_road_track_coherence(const ds_road_lines *lines, double n_cyc)
{
    if (lines == NULL || lines->tracks == DS_TRACKS_IDENTICAL) {
        return 1.0;
    }
    if (lines->tracks == DS_TRACKS_INDEPENDENT) {
        return 0.0;
    }
    return isotropic_coherence(n_cyc, lines->track_width, lines->waviness);
}

double ds_road_lines_psd(const ds_road_lines *lines, double f_hz)
{
    if (lines == NULL || !(f_hz > 0.0)) {
        return 0.0;
    }
    const double n = f_hz / lines->speed;
    if (n < lines->n_lo || n > lines->n_hi) {
        return 0.0;
    }
    return ds_road_psd_spatial(lines->gd0, lines->waviness, n) / lines->speed;
}

void ds_road_lines_eval(const ds_road_lines *l, size_t track, double t, ds_road_jet *out)
{
    const double *amp = track == 1 ? l->amp2 : l->amp;
    const double *phase = track == 1 ? l->phase2 : l->phase;
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (size_t k = 0; k < l->n; k++) {
        const double w = l->omega[k];
        const double arg = w * t + phase[k];
        const double sn = sin(arg), cs = cos(arg);
        s0 += amp[k] * sn;
        s1 += amp[k] * w * cs;
        s2 -= amp[k] * w * w * sn;
    }
    if (l->fade > 0.0 && t < l->fade) {
        /* Raised-cosine fade-in c(t) = (1 - cos(pi t / T)) / 2: starts at rest with zero slope. */
        const double a = M_PI / l->fade;
        const double c0 = 0.5 * (1.0 - cos(a * t));
        const double c1 = 0.5 * a * sin(a * t);
        const double c2 = 0.5 * a * a * cos(a * t);
        out->y = c0 * s0;
        out->ydot = c1 * s0 + c0 * s1;
        out->yddot = c2 * s0 + 2.0 * c1 * s1 + c0 * s2;
        return;
    }
    out->y = s0;
    out->ydot = s1;
    out->yddot = s2;
}
