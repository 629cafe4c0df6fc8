/* smooth_octave.c: fractional-octave smoothing of a magnitude spectrum (the power mean over a band of
 * constant relative width around each bin), for reading a noisy swept-sine estimate of a non-linear car.
 * SPDX-License-Identifier: MIT */
#include <math.h>

#include <dampspec/spectral.h>

ds_status ds_spectral_smooth_octave(const double f_hz[], const double mag[], size_t n, double fraction, double out[],
                                    ds_error *err)
{
    if (!(fraction > 0) || !(fraction <= 4)) {
        return ds_error_set(err, DS_EINVAL, "fraction", fraction,
                            "smoothing width %g octaves: must be > 0 and <= 4 (1/3 = 0.333 is third-octave)", fraction);
    }
    for (size_t k = 1; k < n; k++) {
        if (!(f_hz[k] > f_hz[k - 1])) {
            return ds_error_set(err, DS_EINVAL, "f_hz", f_hz[k], "frequencies must increase (bin %zu: %g Hz after %g Hz)",
                                k, f_hz[k], f_hz[k - 1]);
        }
    }
    const double half = pow(2.0, 0.5 * fraction);
    size_t lo = 0, hi = 0; /* window [lo, hi): the bins with f in [f_k / half, f_k * half] */
    for (size_t k = 0; k < n; k++) {
        if (!(f_hz[k] > 0)) {
            out[k] = mag[k]; /* the 0 Hz bin has no octave band */
            continue;
        }
        while (hi < n && f_hz[hi] <= f_hz[k] * half) {
            hi++;
        }
        while (lo < hi && f_hz[lo] < f_hz[k] / half) {
            lo++;
        }
        /* Summed afresh per bin, not slid: a resonance peak leaving the window would leave its rounding in a
         * running sum, swamping the small values after it. */
        double sum = 0;
        size_t count = 0;
        for (size_t j = lo; j < hi; j++) {
            if (f_hz[j] > 0 && isfinite(mag[j])) {
                sum += mag[j] * mag[j];
                count++;
            }
        }
        out[k] = count > 0 ? sqrt(sum / (double)count) : NAN;
    }
    return DS_OK;
}
