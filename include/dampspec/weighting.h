/* weighting.h: the frequency weightings of ISO 2631-1 (whole-body vibration) for comfort: Wk (vertical,
 * z axis) and Wd (horizontal, x and y axes), built from the standard's filter definitions (its Annex A):
 * band limiting (second-order Butterworth high pass at f1 and low pass at f2), the acceleration-velocity
 * transition (f3, f4, Q4) and the upward step (f5, Q5, f6, Q6; Wk only), with p = i 2 pi f:
 *   Hh = 1 / (1 + sqrt2 w1/p + (w1/p)^2),        Hl = 1 / (1 + sqrt2 p/w2 + (p/w2)^2),
 *   Ht = (1 + p/w3) / (1 + p/(Q4 w4) + (p/w4)^2),
 *   Hs = (1 + p/(Q5 w5) + (p/w5)^2) / (1 + p/(Q6 w6) + (p/w6)^2) (w5/w6)^2,   W = Hh Hl Ht Hs.
 * Wk: f1 0.4, f2 100, f3 12.5, f4 12.5 Hz, Q4 0.63, f5 2.37 Hz, Q5 0.91, f6 3.35 Hz, Q6 0.91.
 * Wd: f1 0.4, f2 100, f3 2.0, f4 2.0 Hz, Q4 0.63, no upward step.
 * In time, a record is weighted by fast convolution: its zero-padded DFT times W at every bin, then back
 * (the analog filter's exact response at the bins; the padding keeps the filter's ring-out from wrapping).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_WEIGHTING_H
#define DAMPSPEC_WEIGHTING_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_weighting_kind { DS_WEIGHTING_WK, DS_WEIGHTING_WD, DS_WEIGHTING_COUNT } ds_weighting_kind;

/* "wk", "wd" and back (DS_EINVAL naming "weighting" for anything else). */
DS_API const char *ds_weighting_name(ds_weighting_kind kind);
DS_API ds_status ds_weighting_parse(const char *text, ds_weighting_kind *kind, ds_error *err);

/* Complex weighting W(i 2 pi f) at f_hz >= 0 (0 at f = 0). */
DS_API void ds_weighting_response(ds_weighting_kind kind, double f_hz, double *re, double *im);
/* |W(f)| [-]. */
DS_API double ds_weighting_mag(ds_weighting_kind kind, double f_hz);

/* Weighted signal out[0..n) of a[0..n) sampled at rate [Hz] (out may equal a). n >= 2, rate > 0.
 * DS_EINVAL names "n" or "rate"; DS_ENOMEM. */
DS_API ds_status ds_weighting_apply(ds_weighting_kind kind, const double a[], size_t n, double rate, double out[],
                                    ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
