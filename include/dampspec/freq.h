/* freq.h: frequency response of the linear(ised) model, solved directly at each frequency
 * (docs/models.md): (-w^2 M + i w C + K) X = sum_w s_w e^{-i w tau_w} (i w Ct + Kt)_w, per unit road height,
 * then acceleration -w^2 X, tyre force variation and suspension travel (thesis eqs. 2.14-2.16).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_FREQ_H
#define DAMPSPEC_FREQ_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Complex response per unit road height at one frequency. */
typedef struct ds_frf_point {
    double f_hz;                                          /* [Hz] */
    double q_re[DS_MAX_DOF], q_im[DS_MAX_DOF];            /* coordinates [m/m or rad/m] */
    double tyre_re[DS_MAX_WHEELS], tyre_im[DS_MAX_WHEELS];/* tyre force variation [N/m] */
    double travel_re[DS_MAX_MOUNTS], travel_im[DS_MAX_MOUNTS]; /* suspension travel [m/m] */
} ds_frf_point;

/* Response at n frequencies f_hz[i] > 0 into out[i] (caller's array of n). Dampers linearised at v = 0;
 * anti_phase drives wheel 1 with -y (half cars). *linearised (may be NULL) set to 1 if any curve was
 * non-linear. DS_EINVAL for a frequency <= 0 or not finite; DS_ENUMERIC for a singular system. */
DS_API ds_status ds_frf_compute(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                int anti_phase, const double f_hz[], size_t n, ds_frf_point out[],
                                int *linearised, ds_error *err);

/* Same with explicit linear damping slopes per mount [N s/m]. */
DS_API ds_status ds_frf_compute_linear(const ds_model *model, const double c_mount[], int anti_phase,
                                       const double f_hz[], size_t n, ds_frf_point out[], ds_error *err);

/* n log-spaced frequencies from fmin to fmax inclusive (0 < fmin < fmax, n >= 2). */
DS_API ds_status ds_frf_log_grid(double fmin_hz, double fmax_hz, size_t n, double f_hz[], ds_error *err);

/* Magnitude and phase [deg] of a complex number. */
DS_API double ds_frf_mag(double re, double im);
DS_API double ds_frf_phase_deg(double re, double im);

#ifdef __cplusplus
}
#endif
#endif
