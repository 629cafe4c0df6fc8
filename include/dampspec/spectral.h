/* spectral.h: transfer-function estimates of an output channel against the road input, from time
 * records, with FFTW3 (docs/estimators.md, thesis sections 3.3 and 4.3): the swept-sine estimate (ratio of the
 * whole record's spectra, response rung out) and MATLAB tfestimate-style H1 = Pxy / Pxx by Welch's
 * method with coherence; plus Welch's one-sided power spectral density.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_SPECTRAL_H
#define DAMPSPEC_SPECTRAL_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_spectral_method {
    /* Swept-sine estimate H(f_k) = Y(f_k) / U(f_k), Y and U the DFTs of the whole records (zero-padded to
     * a length with prime factors 2, 3, 5, 7 only, which changes the bin grid, not the ratio). Exact for a
     * linear system that starts at rest and has rung out by the end of the record, up to aliasing and
     * rounding; meaningful only where the input has energy (inside the sweep band). No coherence. */
    DS_SPECTRAL_SWEEP,
    /* Welch H1 = Pxy / Pxx with Pxy(f_k) = sum_segments conj(U_s(f_k)) Y_s(f_k), Pxx = sum |U_s|^2,
     * segments of nfft samples advancing by nfft - floor(overlap nfft), as many whole segments as fit
     * (the remainder at the end is not used, as in MATLAB), each detrended then windowed.
     * Coherence gamma^2 = |Pxy|^2 / (Pxx Pyy), in [0, 1]. */
    DS_SPECTRAL_WELCH
} ds_spectral_method;

typedef enum ds_window_kind {
    DS_WINDOW_HANN,    /* symmetric Hann, MATLAB hann(nfft): w[n] = 0.5 (1 - cos(2 pi n / (nfft - 1))) */
    DS_WINDOW_HAMMING, /* symmetric Hamming, MATLAB hamming(nfft): 0.54 - 0.46 cos(2 pi n / (nfft - 1)) */
    DS_WINDOW_RECT     /* rectangular (no window) */
} ds_window_kind;

typedef enum ds_detrend_kind {
    DS_DETREND_NONE,  /* tfestimate's default: segments are used as they are */
    DS_DETREND_MEAN,  /* subtract each segment's mean */
    DS_DETREND_LINEAR /* subtract each segment's least-squares straight line */
} ds_detrend_kind;

/* Options, a plain value; start from ds_spectral_options_default. */
typedef struct ds_spectral_options {
    ds_spectral_method method; /* DS_SPECTRAL_SWEEP (default) or DS_SPECTRAL_WELCH */
    double rate;               /* sample rate of the records [Hz], > 0 (default 1000) */
    double fmin_hz;            /* lowest output frequency [Hz], >= 0 (default 0) */
    double fmax_hz;            /* highest output frequency [Hz], fmin <= fmax <= rate / 2;
                                  0 means the Nyquist frequency rate / 2 (default 0) */
    /* Welch only (ignored by the sweep estimate): */
    size_t nfft;             /* segment length, a power of two, 2 <= nfft <= n_record (default 8192) */
    double overlap;          /* overlap fraction of consecutive segments, 0 <= overlap < 1 (default 0.5) */
    ds_window_kind window;   /* default DS_WINDOW_HANN */
    ds_detrend_kind detrend; /* default DS_DETREND_NONE (as tfestimate) */
    double max_bytes;        /* memory budget of the workspace [bytes]; 0 (default): DS_BUDGET_DEFAULT_BYTES
                                (budget.h); beyond it ds_spectral_alloc fails with DS_ETOOBIG */
} ds_spectral_options;

/* method sweep, rate 1000 Hz, fmin 0, fmax 0 (Nyquist), nfft 8192, overlap 0.5, Hann, no detrend. */
DS_API void ds_spectral_options_default(ds_spectral_options *opt);

/* "sweep" / "welch" and back (DS_EINVAL naming "estimator" for other text). */
DS_API const char *ds_spectral_method_name(ds_spectral_method method);
DS_API ds_status ds_spectral_method_parse(const char *text, ds_spectral_method *method, ds_error *err);

typedef struct ds_spectral ds_spectral; /* opaque: FFTW plans, buffers, the cached input spectra */

/* A workspace for records of exactly n_record samples at opt->rate (the options are copied). The output
 * frequencies are the FFT bins f_k = k rate / N inside [fmin_hz, fmax_hz] (N: the padded record length
 * for the sweep estimate, nfft for Welch); there must be at least one.
 * FFTW plans are made here (FFTW_ESTIMATE) and destroyed in ds_spectral_free under a mutex private to
 * spectral.c, so threads may allocate and free workspaces concurrently; one workspace must not be used by
 * two threads at once, distinct workspaces may.
 * Returns NULL and fills err: DS_EINVAL naming "n_record" (< 2), "rate", "fmin_hz", "fmax_hz", "nfft"
 * (not a power of two, < 2 or > n_record), "overlap", "window", "detrend", "method", or "bins" (no bin
 * inside the range); DS_ENOMEM; DS_ENUMERIC if FFTW cannot make a plan. */
DS_API ds_spectral *ds_spectral_alloc(size_t n_record, const ds_spectral_options *opt, ds_error *err);

/* Frees everything; NULL does nothing. */
DS_API void ds_spectral_free(ds_spectral *sp);

/* Number of output frequencies (the length of every output array below). */
DS_API size_t ds_spectral_bins(const ds_spectral *sp);

/* Record length the workspace was made for, and (sweep) the padded DFT length or (Welch) nfft. */
DS_API size_t ds_spectral_record_length(const ds_spectral *sp);
DS_API size_t ds_spectral_dft_length(const ds_spectral *sp);

/* Welch: the number of segments used (floor((n_record - noverlap) / (nfft - noverlap))); sweep: 1. */
DS_API size_t ds_spectral_segments(const ds_spectral *sp);

/* OUT f_hz[n_bins]: the output frequencies [Hz], increasing. DS_EBADLEN if n_bins != ds_spectral_bins. */
DS_API ds_status ds_spectral_frequencies(const ds_spectral *sp, double f_hz[], size_t n_bins, ds_error *err);

#define DS_SPECTRAL_MAX_JUMPS 16 /* most jump instants a sweep workspace corrects */

/* Sweep estimate of sampled continuous-time signals: the DFT of a record is a Riemann sum of its Fourier
 * integral, accurate to O(dt^2) where the signal is continuous but off by O(J dt) at a jump of size J
 * (a road sweep stops with a jump at T; the tyre force jumps with the road rate at 0). Declaring the
 * instants t_jump[0..n) [s] where recorded signals may jump makes the transform use the trapezoidal
 * weight there: the first sample m at or after t_jump (which holds the right-hand value, as ds_simulate
 * records at road events) is corrected by -J (1/2 - eps), eps = m - t_jump rate, with J = x[m] minus the
 * left-hand value extrapolated to t_m from the samples before (quadratic through m-3..m-1; 0 before the
 * first sample, since records start at rest). A listed instant where a signal does not jump changes it
 * by O(dt^3). Applies to both the input and the outputs; Welch ignores it. n = 0 clears the list.
 * Call before ds_spectral_set_input. DS_EINVAL naming "jumps" for n > DS_SPECTRAL_MAX_JUMPS, an instant
 * not finite or outside [0, (n_record - 1) / rate], or two instants fewer than 4 samples apart. */
DS_API ds_status ds_spectral_set_jumps(ds_spectral *sp, const double t_jump[], size_t n, ds_error *err);

/* The instants [s] where the channels of a ds_simulate run of model on road can jump: 0 and every road
 * event (ds_road_events: a sweep's end, a step and its ramp end) delayed by each wheel's delay, inside
 * [0, duration], increasing, duplicates removed (a profile is continuous: 0 only). Writes at most cap,
 * returns how many there are. */
DS_API size_t ds_spectral_run_jumps(const ds_model *model, const ds_road *road, double duration, double t_jump[],
                                    size_t cap);

/* A Dirac impulse weight * delta(t - t0) that a recorded channel carries but its samples cannot hold. */
typedef struct ds_impulse {
    double t;      /* t0 [s] */
    double weight; /* [channel unit * s] */
} ds_impulse;

/* The impulses in channel `channel` of a ds_simulate run of model with dampers[j] at mount j on road, up to
 * duration: where the road height under wheel w jumps by dy_w (at ds_spectral_run_jumps instants), the
 * road-rate terms carry dy delta(t). Then "<coord>_acceleration" carries the coordinate velocity jump
 * (the dy part of the state-space B1 dy, dampers on the road acting with their outermost slope, as the
 * simulator applies it), the tyre force of wheel w c_tyre[w] dy_w, the road velocity dy_w, a damper tied
 * to the road (quarter1) gy dy in its velocity and slope * gy dy in its force. Other channels: none.
 * Writes at most cap to out (may be NULL when cap is 0); returns how many there are. */
DS_API size_t ds_spectral_run_impulses(const ds_model *model, const ds_damper dampers[], const ds_road *road,
                                       double duration, const char *channel, ds_impulse out[], size_t cap);

/* Take u[0..n_record) (the road input, any unit) as the input of the following estimates: transforms it
 * (sweep: one DFT; Welch: every segment, kept) and keeps the spectra, so many outputs can be estimated
 * against one input at the cost of one transform each. u is not kept.
 * DS_EBADLEN if n_record differs from the workspace's; DS_EINVAL naming "input" if u is not finite
 * everywhere or identically zero. On failure the workspace has no input. */
DS_API ds_status ds_spectral_set_input(ds_spectral *sp, const double u[], size_t n_record, ds_error *err);

/* Estimate the transfer function from the input to y[0..n_record) (unit of y per unit of u).
 * OUT mag[n_bins] |H|, OUT phase_deg[n_bins] arg H in degrees (-180, 180], OUT coherence[n_bins]
 * (Welch: gamma^2 in [0, 1]; sweep: not defined, filled with NaN); any of the three may be NULL.
 * Bins where the input has no energy (|U| = 0 or Pxx = 0) get NaN. Inner work does not allocate.
 * DS_EINVAL naming "input" if ds_spectral_set_input has not succeeded; DS_EBADLEN for n_record or n_bins
 * not matching the workspace; DS_EINVAL naming "output" if y is not finite. Outputs untouched on failure. */
DS_API ds_status ds_spectral_estimate(ds_spectral *sp, const double y[], size_t n_record, double mag[],
                                      double phase_deg[], double coherence[], size_t n_bins, ds_error *err);

/* ds_spectral_estimate of a record that also carries the impulses imp[0..n_imp) (ds_spectral_run_impulses):
 * the sweep estimate adds their exact transform, rate * weight * e^{-i 2 pi f t0} in the DFT's scale, to
 * the record's spectrum; Welch ignores them (its segment averages are biased by more than they weigh).
 * imp may be NULL when n_imp is 0. Same contract as ds_spectral_estimate. */
DS_API ds_status ds_spectral_estimate_impulsive(ds_spectral *sp, const double y[], size_t n_record,
                                                const ds_impulse imp[], size_t n_imp, double mag[], double phase_deg[],
                                                double coherence[], size_t n_bins, ds_error *err);

/* The estimate of a simulated run in one place, so no caller forgets the corrections above.
 * ds_spectral_set_run_input: declare the run's road jumps (ds_spectral_run_jumps over the record
 * (ch->n - 1) / ch->rate long; Welch ignores them) and take channel `input` of ch as the input.
 * ds_spectral_estimate_run: estimate channel `channel` of ch with the impulses the run carries in it
 * (ds_spectral_run_impulses). DS_EINVAL naming "input" / "output" for a channel the run lacks; otherwise the
 * contracts of ds_spectral_set_jumps, ds_spectral_set_input and ds_spectral_estimate_impulsive. */
DS_API ds_status ds_spectral_set_run_input(ds_spectral *sp, const ds_model *model, const ds_road *road,
                                           const ds_channels *ch, const char *input, ds_error *err);
DS_API ds_status ds_spectral_estimate_run(ds_spectral *sp, const ds_model *model, const ds_damper dampers[],
                                          const ds_road *road, const ds_channels *ch, const char *channel,
                                          double mag[], double phase_deg[], double coherence[], size_t n_bins,
                                          ds_error *err);

/* Same estimate as real and imaginary parts (either may be NULL); same contract. */
DS_API ds_status ds_spectral_estimate_complex(ds_spectral *sp, const double y[], size_t n_record, double h_re[],
                                              double h_im[], size_t n_bins, ds_error *err);

/* Welch one-sided power spectral density of x[0..n_record) [unit^2/Hz] on the workspace's bins, with the
 * workspace's segments, window and detrending (needs a Welch workspace, else DS_EINVAL naming "method"):
 * psd[k] = c_k sum_s |X_s(f_k)|^2 / (rate * sum_n w[n]^2 * n_segments), c_k = 1 at DC and Nyquist, else 2.
 * Summed over all bins 0..nfft/2 times df = rate/nfft it equals the mean over segments of
 * sum_n (w x_s)^2 / sum_n w^2 (Parseval), i.e. the mean square of the (detrended) signal.
 * Does not touch the input set by ds_spectral_set_input. Same length errors as above. */
DS_API ds_status ds_spectral_psd(ds_spectral *sp, const double x[], size_t n_record, double psd[], size_t n_bins,
                                 ds_error *err);

/* Fractional-octave smoothing of a magnitude spectrum: out[k] = sqrt(mean of mag[j]^2 over the bins j with
 * f_hz[k] / 2^(fraction/2) <= f_hz[j] <= f_hz[k] 2^(fraction/2)) (a power mean, so a flat spectrum stays
 * flat and the energy of a narrow peak is spread, not lost), for fraction octaves (1/6: sixth-octave).
 * f_hz increasing [Hz]; a bin at f <= 0 is copied; non-finite magnitudes are left out of the means (NaN
 * where a window holds none). out may not alias mag. DS_EINVAL for fraction outside (0, 4] or f_hz
 * not increasing. Does not allocate. */
DS_API ds_status ds_spectral_smooth_octave(const double f_hz[], const double mag[], size_t n, double fraction,
                                           double out[], ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
