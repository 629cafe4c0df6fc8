/* spectral.c: transfer-function estimates from time records with FFTW3 (see include/dampspec/spectral.h):
 * the swept-sine estimate Y(f)/U(f) of whole records and Welch's H1 = Pxy/Pxx with coherence
 * (P. D. Welch, IEEE Trans. Audio Electroacoust. 15 (1967); MATLAB tfestimate conventions).
 * SPDX-License-Identifier: MIT */
#include <dampspec/spectral.h>

#include <dampspec/budget.h>

#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* FFTW's planner (and its allocator, to be safe) may only run in one thread at a time; execution of
 * distinct plans on distinct arrays is thread-safe. This lock is the only state shared by workspaces. */
static pthread_mutex_t fftw_lock = PTHREAD_MUTEX_INITIALIZER;

#define PI 3.14159265358979323846

struct ds_spectral {
    ds_spectral_options opt; /* copied, fmax_hz resolved */
    size_t n_record;         /* samples per record */
    size_t n_dft;            /* DFT length: padded record (sweep) or nfft (Welch) */
    size_t k_lo, n_bins;     /* output bins k_lo .. k_lo + n_bins - 1 */
    size_t n_seg, step;      /* Welch segments and their advance (sweep: 1, n_record) */
    double *buf;             /* n_dft real samples, the plan's input */
    fftw_complex *spec;      /* n_dft / 2 + 1 bins, the plan's output */
    fftw_plan plan;
    double *window;         /* Welch window, nfft values (NULL for the sweep estimate) */
    double wss;             /* sum of window^2 */
    double complex *u_spec; /* input spectra on the output bins: n_seg * n_bins */
    double *pxx;            /* Welch: sum_s |U_s|^2 per output bin */
    double complex *pxy;    /* Welch scratch: sum_s conj(U_s) Y_s per output bin */
    double *pyy;            /* Welch scratch: sum_s |Y_s|^2 per output bin */
    int has_input;
    size_t n_jumps;                           /* sweep: samples given the trapezoidal weight */
    size_t jump_index[DS_SPECTRAL_MAX_JUMPS]; /* first sample at or after each jump */
    double jump_eps[DS_SPECTRAL_MAX_JUMPS];   /* that sample's distance after the jump [samples], [0, 1) */
};

void ds_spectral_options_default(ds_spectral_options *opt)
{
    opt->method = DS_SPECTRAL_SWEEP;
    opt->rate = 1000.0;
    opt->fmin_hz = 0.0;
    opt->fmax_hz = 0.0;
    opt->nfft = 8192;
    opt->overlap = 0.5;
    opt->window = DS_WINDOW_HANN;
    opt->detrend = DS_DETREND_NONE;
    opt->max_bytes = 0.0;
}

const char *ds_spectral_method_name(ds_spectral_method method)
{
    return method == DS_SPECTRAL_WELCH ? "welch" : "sweep";
}

ds_status ds_spectral_method_parse(const char *text, ds_spectral_method *method, ds_error *err)
{
    if (text != NULL && strcmp(text, "sweep") == 0) {
        *method = DS_SPECTRAL_SWEEP;
        return DS_OK;
    }
    if (text != NULL && strcmp(text, "welch") == 0) {
        *method = DS_SPECTRAL_WELCH;
        return DS_OK;
    }
    return ds_error_set(err, DS_EINVAL, "estimator", NAN, "estimator = '%s': must be 'sweep' or 'welch'",
                        text != NULL ? text : "(null)");
}

/* Smallest m >= n whose prime factors are all in {2, 3, 5, 7}: FFTW's fast sizes. Zero-padding a record
 * that starts and ends at rest changes only the frequency grid of its DFT, so the ratio Y/U is the same
 * function sampled at other points. */
static size_t smooth_length(size_t n)
{
    for (size_t m = n;; m++) {
        size_t r = m;
        static const size_t primes[] = {2, 3, 5, 7};
        for (size_t p = 0; p < 4; p++) {
            while (r % primes[p] == 0) {
                r /= primes[p];
            }
        }
        if (r == 1) {
            return m;
        }
    }
}

static int is_power_of_two(size_t n)
{
    return n >= 2 && (n & (n - 1)) == 0;
}

void ds_spectral_free(ds_spectral *sp)
{
    if (sp == NULL) {
        return;
    }
    pthread_mutex_lock(&fftw_lock);
    if (sp->plan != NULL) {
        fftw_destroy_plan(sp->plan);
    }
    fftw_free(sp->buf);
    fftw_free(sp->spec);
    pthread_mutex_unlock(&fftw_lock);
    free(sp->window);
    free(sp->u_spec);
    free(sp->pxx);
    free(sp->pxy);
    free(sp->pyy);
    free(sp);
}

static ds_status check_options(size_t n_record, const ds_spectral_options *opt, ds_error *err)
{
    if (n_record < 2) {
        return ds_error_set(err, DS_EINVAL, "n_record", (double)n_record, "n_record = %zu samples: must be >= 2",
                            n_record);
    }
    if (!(opt->rate > 0.0) || !isfinite(opt->rate)) {
        return ds_error_set(err, DS_EINVAL, "rate", opt->rate, "rate = %g Hz: must be finite and > 0", opt->rate);
    }
    if (opt->method != DS_SPECTRAL_SWEEP && opt->method != DS_SPECTRAL_WELCH) {
        return ds_error_set(err, DS_EINVAL, "method", (double)opt->method,
                            "method = %d: must be DS_SPECTRAL_SWEEP or DS_SPECTRAL_WELCH", (int)opt->method);
    }
    double nyquist = 0.5 * opt->rate;
    double fmax = opt->fmax_hz == 0.0 ? nyquist : opt->fmax_hz;
    if (!(opt->fmin_hz >= 0.0) || !isfinite(opt->fmin_hz)) {
        return ds_error_set(err, DS_EINVAL, "fmin_hz", opt->fmin_hz, "fmin_hz = %g Hz: must be finite and >= 0",
                            opt->fmin_hz);
    }
    if (!(fmax >= opt->fmin_hz) || !(fmax <= nyquist)) {
        return ds_error_set(err, DS_EINVAL, "fmax_hz", opt->fmax_hz,
                            "fmax_hz = %g Hz: must lie in [fmin_hz, rate/2] = [%g, %g] Hz (0 = rate/2)", opt->fmax_hz,
                            opt->fmin_hz, nyquist);
    }
    if (opt->method == DS_SPECTRAL_WELCH) {
        if (!is_power_of_two(opt->nfft) || opt->nfft > n_record) {
            return ds_error_set(err, DS_EINVAL, "nfft", (double)opt->nfft,
                                "nfft = %zu: must be a power of two in [2, %zu] (the record length in samples)",
                                opt->nfft, n_record);
        }
        if (!(opt->overlap >= 0.0 && opt->overlap < 1.0)) {
            return ds_error_set(err, DS_EINVAL, "overlap", opt->overlap, "overlap = %g: must lie in [0, 1)",
                                opt->overlap);
        }
        if (opt->window != DS_WINDOW_HANN && opt->window != DS_WINDOW_HAMMING && opt->window != DS_WINDOW_RECT) {
            return ds_error_set(err, DS_EINVAL, "window", (double)opt->window,
                                "window = %d: must be DS_WINDOW_HANN, DS_WINDOW_HAMMING or DS_WINDOW_RECT",
                                (int)opt->window);
        }
        if (opt->detrend != DS_DETREND_NONE && opt->detrend != DS_DETREND_MEAN && opt->detrend != DS_DETREND_LINEAR) {
            return ds_error_set(err, DS_EINVAL, "detrend", (double)opt->detrend,
                                "detrend = %d: must be DS_DETREND_NONE, DS_DETREND_MEAN or DS_DETREND_LINEAR",
                                (int)opt->detrend);
        }
    }
    return DS_OK;
}

ds_spectral *ds_spectral_alloc(size_t n_record, const ds_spectral_options *opt, ds_error *err)
{
    if (opt == NULL) {
        ds_error_set(err, DS_EINVAL, "options", NAN, "options = NULL: spectral options are required");
        return NULL;
    }
    if (check_options(n_record, opt, err) != DS_OK) {
        return NULL;
    }
    /* Refuse a workspace beyond the shared budget before the padded length is searched for (that search
     * alone takes seconds for 1e12 samples) and before any allocation. */
    if (ds_budget_check(ds_budget_spectral_bytes((double)n_record), opt->max_bytes, "n_record", "the spectral estimate",
                        err) != DS_OK) {
        return NULL;
    }
    ds_spectral *sp = calloc(1, sizeof *sp);
    if (sp == NULL) {
        ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for a spectral workspace");
        return NULL;
    }
    sp->opt = *opt;
    if (sp->opt.fmax_hz == 0.0) {
        sp->opt.fmax_hz = 0.5 * opt->rate;
    }
    sp->n_record = n_record;
    if (opt->method == DS_SPECTRAL_SWEEP) {
        sp->n_dft = smooth_length(n_record);
        sp->n_seg = 1;
        sp->step = n_record;
    } else {
        size_t noverlap = (size_t)floor(opt->overlap * (double)opt->nfft);
        sp->n_dft = opt->nfft;
        sp->step = opt->nfft - noverlap; /* >= 1 since overlap < 1 */
        sp->n_seg = (n_record - noverlap) / sp->step;
    }

    /* Output bins: f_k = k rate / N inside [fmin, fmax]; the slack absorbs rounding of k rate / N. */
    double df = opt->rate / (double)sp->n_dft;
    double k_lo = ceil(opt->fmin_hz / df - 1e-9);
    double k_hi = floor(sp->opt.fmax_hz / df + 1e-9);
    if (k_hi > (double)(sp->n_dft / 2)) {
        k_hi = (double)(sp->n_dft / 2);
    }
    if (k_hi < k_lo) {
        ds_error_set(err, DS_EINVAL, "bins", 0.0,
                     "bins: no frequency bin in [%g, %g] Hz: the bin spacing is %g Hz; widen the range", opt->fmin_hz,
                     sp->opt.fmax_hz, df);
        ds_spectral_free(sp);
        return NULL;
    }
    sp->k_lo = (size_t)k_lo;
    sp->n_bins = (size_t)k_hi - sp->k_lo + 1;

    size_t n_half = sp->n_dft / 2 + 1;
    pthread_mutex_lock(&fftw_lock);
    sp->buf = fftw_malloc(sizeof(double) * sp->n_dft);
    sp->spec = fftw_malloc(sizeof(fftw_complex) * n_half);
    if (sp->buf != NULL && sp->spec != NULL) {
        sp->plan = fftw_plan_dft_r2c_1d((int)sp->n_dft, sp->buf, sp->spec, FFTW_ESTIMATE);
    }
    pthread_mutex_unlock(&fftw_lock);
    if (sp->buf == NULL || sp->spec == NULL) {
        ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for %zu-point FFT buffers", sp->n_dft);
        ds_spectral_free(sp);
        return NULL;
    }
    if (sp->plan == NULL) {
        ds_error_set(err, DS_ENUMERIC, "n_dft", (double)sp->n_dft, "FFTW could not plan a %zu-point transform",
                     sp->n_dft);
        ds_spectral_free(sp);
        return NULL;
    }

    sp->u_spec = malloc(sizeof(double complex) * sp->n_seg * sp->n_bins);
    if (opt->method == DS_SPECTRAL_WELCH) {
        sp->pxx = malloc(sizeof(double) * sp->n_bins);
        sp->pxy = malloc(sizeof(double complex) * sp->n_bins);
        sp->pyy = malloc(sizeof(double) * sp->n_bins);
        sp->window = malloc(sizeof(double) * sp->n_dft);
    }
    if (sp->u_spec == NULL || (opt->method == DS_SPECTRAL_WELCH &&
                               (sp->pxx == NULL || sp->pxy == NULL || sp->pyy == NULL || sp->window == NULL))) {
        ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for %zu segment spectra of %zu bins", sp->n_seg,
                     sp->n_bins);
        ds_spectral_free(sp);
        return NULL;
    }
    if (opt->method == DS_SPECTRAL_WELCH) {
        /* Symmetric windows as MATLAB's hann(N) and hamming(N): the end samples of Hann are zero. */
        size_t n = sp->n_dft;
        double wss = 0.0;
        for (size_t i = 0; i < n; i++) {
            double c = cos(2.0 * PI * (double)i / (double)(n - 1));
            double w = opt->window == DS_WINDOW_HANN      ? 0.5 * (1.0 - c)
                       : opt->window == DS_WINDOW_HAMMING ? 0.54 - 0.46 * c
                                                          : 1.0;
            sp->window[i] = w;
            wss += w * w;
        }
        sp->wss = wss;
    }
    return sp;
}

size_t ds_spectral_bins(const ds_spectral *sp)
{
    return sp->n_bins;
}

size_t ds_spectral_record_length(const ds_spectral *sp)
{
    return sp->n_record;
}

size_t ds_spectral_dft_length(const ds_spectral *sp)
{
    return sp->n_dft;
}

size_t ds_spectral_segments(const ds_spectral *sp)
{
    return sp->n_seg;
}

static ds_status check_lengths(const ds_spectral *sp, size_t n_record, size_t n_bins, ds_error *err)
{
    if (n_record != sp->n_record) {
        return ds_error_set(err, DS_EBADLEN, "n_record", (double)n_record,
                            "record of %zu samples: the workspace was made for %zu", n_record, sp->n_record);
    }
    if (n_bins != sp->n_bins) {
        return ds_error_set(err, DS_EBADLEN, "n_bins", (double)n_bins,
                            "output arrays of %zu values: the workspace has %zu frequency bins", n_bins, sp->n_bins);
    }
    return DS_OK;
}

ds_status ds_spectral_frequencies(const ds_spectral *sp, double f_hz[], size_t n_bins, ds_error *err)
{
    ds_status st = check_lengths(sp, sp->n_record, n_bins, err);
    if (st != DS_OK) {
        return st;
    }
    double df = sp->opt.rate / (double)sp->n_dft;
    for (size_t k = 0; k < n_bins; k++) {
        f_hz[k] = (double)(sp->k_lo + k) * df;
    }
    return DS_OK;
}

static ds_status check_finite(const double x[], size_t n, const char *what, ds_error *err)
{
    if (x == NULL) {
        return ds_error_set(err, DS_EINVAL, what, NAN, "%s: no samples given (NULL; a channel the run lacks?)", what);
    }
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i])) {
            return ds_error_set(err, DS_EINVAL, what, x[i], "%s sample %zu = %g: every sample must be finite", what, i,
                                x[i]);
        }
    }
    return DS_OK;
}

/* The left-hand value at sample m extrapolated from the samples before it: quadratic through m-3..m-1
 * (error O(dt^3)), lower order near the start, 0 before the record (rest). */
static double left_limit(const double x[], size_t m)
{
    if (m == 0) {
        return 0.0;
    }
    if (m == 1) {
        return x[0];
    }
    if (m == 2) {
        return 2.0 * x[1] - x[0];
    }
    return 3.0 * x[m - 1] - 3.0 * x[m - 2] + x[m - 3];
}

ds_status ds_spectral_set_jumps(ds_spectral *sp, const double t_jump[], size_t n, ds_error *err)
{
    if (n > DS_SPECTRAL_MAX_JUMPS) {
        return ds_error_set(err, DS_EINVAL, "jumps", (double)n, "jumps: %zu instants given, at most %d", n,
                            DS_SPECTRAL_MAX_JUMPS);
    }
    size_t idx[DS_SPECTRAL_MAX_JUMPS];
    double eps[DS_SPECTRAL_MAX_JUMPS];
    double t_last = (double)(sp->n_record - 1) / sp->opt.rate;
    for (size_t j = 0; j < n; j++) {
        double t = t_jump[j];
        if (!isfinite(t) || t < 0.0 || t > t_last) {
            return ds_error_set(err, DS_EINVAL, "jumps", t, "jump instant %g s: must lie in the record [0, %g] s", t,
                                t_last);
        }
        /* A jump within 1e-9 samples of a sample sits on it (times like T = 200 s at 1 kHz). */
        double s = t * sp->opt.rate;
        double m = ceil(s - 1e-9);
        idx[j] = (size_t)m;
        eps[j] = m - s > 0.0 ? m - s : 0.0;
        if (idx[j] >= sp->n_record) {
            idx[j] = sp->n_record - 1;
            eps[j] = 0.0;
        }
        for (size_t q = 0; q < j; q++) {
            size_t a = idx[q] < idx[j] ? idx[j] - idx[q] : idx[q] - idx[j];
            if (a < 4) {
                return ds_error_set(err, DS_EINVAL, "jumps", t,
                                    "jump instants %g and %g s are fewer than 4 samples apart", t_jump[q], t);
            }
        }
    }
    sp->n_jumps = n;
    for (size_t j = 0; j < n; j++) {
        sp->jump_index[j] = idx[j];
        sp->jump_eps[j] = eps[j];
    }
    sp->has_input = 0; /* a cached input spectrum was made without these weights */
    return DS_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

size_t ds_spectral_run_jumps(const ds_model *model, const ds_road *road, double duration, double t_jump[], size_t cap)
{
    double all[1 + DS_MAX_WHEELS * DS_ROAD_MAX_EVENTS];
    size_t n = 0;
    all[n++] = 0.0;
    if (road->kind != DS_ROAD_PROFILE) {
        size_t n_wheels = model != NULL ? model->n_wheels : 1;
        for (size_t w = 0; w < n_wheels; w++) {
            double delay = model != NULL ? model->delay[w] : 0.0;
            double ev[DS_ROAD_MAX_EVENTS];
            size_t k = ds_road_events(road, -1.0, duration, ev, DS_ROAD_MAX_EVENTS);
            for (size_t e = 0; e < k && e < DS_ROAD_MAX_EVENTS; e++) {
                double t = ev[e] + delay;
                if (t >= 0.0 && t <= duration) {
                    all[n++] = t;
                }
            }
        }
    }
    qsort(all, n, sizeof all[0], cmp_double);
    size_t count = 0;
    for (size_t i = 0; i < n; i++) {
        if (i > 0 && all[i] == all[i - 1]) {
            continue;
        }
        if (count < cap) {
            t_jump[count] = all[i];
        }
        count++;
    }
    return count;
}

/* "<stem>_<what>" or "<what>" when the stem is empty (quarter cars). */
static void stem_name(char *buf, size_t len, const char *stem, const char *what)
{
    snprintf(buf, len, "%s%s%s", stem, stem[0] ? "_" : "", what);
}

size_t ds_spectral_run_impulses(const ds_model *model, const ds_damper dampers[], const ds_road *road, double duration,
                                const char *channel, ds_impulse out[], size_t cap)
{
    double t_jump[1 + DS_MAX_WHEELS * DS_ROAD_MAX_EVENTS];
    size_t n_t = ds_spectral_run_jumps(model, road, duration, t_jump, sizeof t_jump / sizeof t_jump[0]);
    size_t count = 0;
    char name[96];
    for (size_t e = 0; e < n_t; e++) {
        /* Height jump of each wheel's road at this instant (wheel 1 mirrored in anti-phase). */
        double dy[DS_MAX_WHEELS] = {0.0};
        int any = 0;
        for (size_t w = 0; w < model->n_wheels; w++) {
            double tau = t_jump[e] - model->delay[w];
            if (tau < 0.0) {
                continue;
            }
            ds_road_jet right, left;
            ds_road_eval(road, tau, &right);
            ds_road_eval_left(road, tau, &left);
            double sign = ds_model_wheel_sign(model, w, road->anti_phase);
            dy[w] = sign * (right.y - left.y);
            any |= dy[w] != 0.0;
        }
        if (!any) {
            continue;
        }
        /* Dampers tied to the road see an unbounded velocity during the impulse: outermost slope. */
        double c[DS_MAX_MOUNTS], dv[DS_MAX_MOUNTS];
        for (size_t j = 0; j < model->n_mounts; j++) {
            dv[j] = 0.0;
            for (size_t w = 0; w < model->n_wheels; w++) {
                dv[j] += model->gy[j][w] * dy[w];
            }
            c[j] = dv[j] > 0.0 ? dampers[j].slope[dampers[j].n_bp] : dampers[j].slope[0];
        }
        double A[DS_MAX_STATE][DS_MAX_STATE], B0[DS_MAX_STATE][DS_MAX_WHEELS], B1[DS_MAX_STATE][DS_MAX_WHEELS];
        ds_model_state_space(model, c, NULL, A, B0, B1, NULL);
        double weight = 0.0;
        int found = 0;
        for (size_t k = 0; k < model->dof && !found; k++) {
            stem_name(name, sizeof name, model->coord[k], "acceleration");
            if (strcmp(channel, name) == 0) {
                for (size_t w = 0; w < model->n_wheels; w++) {
                    weight += B1[model->dof + k][w] * dy[w];
                }
                found = 1;
            }
        }
        for (size_t w = 0; w < model->n_wheels && !found; w++) {
            stem_name(name, sizeof name, model->wheel[w], "tyre_force");
            if (model->has_tyre && strcmp(channel, name) == 0) {
                weight = model->c_tyre[w] * dy[w];
                found = 1;
            }
            stem_name(name, sizeof name, model->wheel[w], "road_velocity");
            if (!found && strcmp(channel, name) == 0) {
                weight = dy[w];
                found = 1;
            }
        }
        for (size_t j = 0; j < model->n_mounts && !found; j++) {
            stem_name(name, sizeof name, model->mount[j], "damper_velocity");
            if (strcmp(channel, name) == 0) {
                weight = dv[j];
                found = 1;
            }
            stem_name(name, sizeof name, model->mount[j], "damper_force");
            if (!found && strcmp(channel, name) == 0) {
                weight = c[j] * dv[j];
                found = 1;
            }
        }
        if (!found || weight == 0.0) {
            continue;
        }
        if (count < cap) {
            out[count].t = t_jump[e];
            out[count].weight = weight;
        }
        count++;
    }
    return count;
}

/* Transform segment s of x into sp->spec. Sweep: the whole record, zero-padded. Welch: nfft samples from
 * s * step, detrended, then multiplied by the window. */
static void transform_segment(ds_spectral *sp, const double x[], size_t s)
{
    double *b = sp->buf;
    if (sp->opt.method == DS_SPECTRAL_SWEEP) {
        memcpy(b, x, sizeof(double) * sp->n_record);
        memset(b + sp->n_record, 0, sizeof(double) * (sp->n_dft - sp->n_record));
        for (size_t j = 0; j < sp->n_jumps; j++) {
            size_t m = sp->jump_index[j];
            /* Euler-Maclaurin at a jump: sum_k x_k dt e^{-i w t_k} exceeds the integral by J dt (1/2 - eps)
             * to first order, so that much weight comes off the first right-hand sample. */
            b[m] -= (x[m] - left_limit(x, m)) * (0.5 - sp->jump_eps[j]);
        }
    } else {
        size_t n = sp->n_dft;
        const double *seg = x + s * sp->step;
        memcpy(b, seg, sizeof(double) * n);
        if (sp->opt.detrend != DS_DETREND_NONE) {
            double mean = 0.0;
            for (size_t i = 0; i < n; i++) {
                mean += b[i];
            }
            mean /= (double)n;
            /* Least-squares line a + slope (i - c) about the segment centre c, where the two unknowns
             * decouple: a is the mean, slope = sum (i - c) x_i / sum (i - c)^2. */
            double slope = 0.0;
            double c = 0.5 * (double)(n - 1);
            if (sp->opt.detrend == DS_DETREND_LINEAR) {
                double sxy = 0.0, sxx = 0.0;
                for (size_t i = 0; i < n; i++) {
                    double u = (double)i - c;
                    sxy += u * b[i];
                    sxx += u * u;
                }
                slope = sxy / sxx;
            }
            for (size_t i = 0; i < n; i++) {
                b[i] -= mean + slope * ((double)i - c);
            }
        }
        for (size_t i = 0; i < n; i++) {
            b[i] *= sp->window[i];
        }
    }
    fftw_execute(sp->plan);
}

static double complex bin_value(const ds_spectral *sp, size_t k)
{
    /* <complex.h> comes before <fftw3.h>, so fftw_complex is the C99 double complex. */
    return sp->spec[sp->k_lo + k];
}

ds_status ds_spectral_set_input(ds_spectral *sp, const double u[], size_t n_record, ds_error *err)
{
    sp->has_input = 0;
    ds_status st = check_lengths(sp, n_record, sp->n_bins, err);
    if (st != DS_OK) {
        return st;
    }
    st = check_finite(u, n_record, "input", err);
    if (st != DS_OK) {
        return st;
    }
    int nonzero = 0;
    for (size_t i = 0; i < n_record && !nonzero; i++) {
        nonzero = u[i] != 0.0;
    }
    if (!nonzero) {
        return ds_error_set(err, DS_EINVAL, "input", 0.0,
                            "input record is identically zero: nothing to estimate against");
    }
    if (sp->pxx != NULL) {
        memset(sp->pxx, 0, sizeof(double) * sp->n_bins);
    }
    for (size_t s = 0; s < sp->n_seg; s++) {
        transform_segment(sp, u, s);
        double complex *row = sp->u_spec + s * sp->n_bins;
        for (size_t k = 0; k < sp->n_bins; k++) {
            row[k] = bin_value(sp, k);
            if (sp->pxx != NULL) {
                double a = cabs(row[k]);
                sp->pxx[k] += a * a;
            }
        }
    }
    sp->has_input = 1;
    return DS_OK;
}

/* The estimate into caller arrays, each optional: complex H and (Welch) coherence. */
static ds_status estimate(ds_spectral *sp, const double y[], size_t n_record, const ds_impulse imp[], size_t n_imp,
                          size_t n_bins, double h_re[], double h_im[], double mag[], double phase_deg[],
                          double coherence[], ds_error *err)
{
    if (!sp->has_input) {
        return ds_error_set(err, DS_EINVAL, "input", NAN,
                            "no input spectrum: call ds_spectral_set_input successfully first");
    }
    ds_status st = check_lengths(sp, n_record, n_bins, err);
    if (st != DS_OK) {
        return st;
    }
    st = check_finite(y, n_record, "output", err);
    if (st != DS_OK) {
        return st;
    }
    for (size_t j = 0; j < n_imp; j++) {
        if (!isfinite(imp[j].t) || !isfinite(imp[j].weight)) {
            return ds_error_set(err, DS_EINVAL, "impulses", imp[j].t,
                                "impulse %zu at t = %g s, weight %g: must be finite", j, imp[j].t, imp[j].weight);
        }
    }
    if (sp->opt.method == DS_SPECTRAL_SWEEP) {
        transform_segment(sp, y, 0);
        double df = sp->opt.rate / (double)sp->n_dft;
        for (size_t k = 0; k < n_bins; k++) {
            double complex uk = sp->u_spec[k];
            double uu = creal(uk) * creal(uk) + cimag(uk) * cimag(uk);
            double complex yk = bin_value(sp, k);
            /* The DFT sum approximates rate * (Fourier integral); a Dirac w delta(t - t0) adds w e^{-i w t0}. */
            double f = (double)(sp->k_lo + k) * df;
            for (size_t j = 0; j < n_imp; j++) {
                yk += sp->opt.rate * imp[j].weight * cexp(-I * 2.0 * PI * f * imp[j].t);
            }
            double complex h = uu > 0.0 ? yk * conj(uk) / uu : NAN;
            if (h_re != NULL) {
                h_re[k] = creal(h);
            }
            if (h_im != NULL) {
                h_im[k] = cimag(h);
            }
            if (mag != NULL) {
                mag[k] = cabs(h);
            }
            if (phase_deg != NULL) {
                double ph = carg(h) * (180.0 / PI);
                phase_deg[k] = ph == -180.0 ? 180.0 : ph;
            }
            if (coherence != NULL) {
                coherence[k] = NAN;
            }
        }
        return DS_OK;
    }

    /* Welch: accumulate Pxy = sum_s conj(U_s) Y_s and Pyy = sum_s |Y_s|^2 bin by bin in the workspace.
     * The common scale factor 1 / (rate sum w^2 n_seg) cancels in H1 and in the coherence. */
    memset(sp->pxy, 0, sizeof(double complex) * n_bins);
    memset(sp->pyy, 0, sizeof(double) * n_bins);
    for (size_t s = 0; s < sp->n_seg; s++) {
        transform_segment(sp, y, s);
        const double complex *row = sp->u_spec + s * n_bins;
        for (size_t k = 0; k < n_bins; k++) {
            double complex yk = bin_value(sp, k);
            sp->pxy[k] += conj(row[k]) * yk;
            sp->pyy[k] += creal(yk) * creal(yk) + cimag(yk) * cimag(yk);
        }
    }
    for (size_t k = 0; k < n_bins; k++) {
        double pxx = sp->pxx[k];
        double complex h = pxx > 0.0 ? sp->pxy[k] / pxx : NAN;
        if (h_re != NULL) {
            h_re[k] = creal(h);
        }
        if (h_im != NULL) {
            h_im[k] = cimag(h);
        }
        if (mag != NULL) {
            mag[k] = cabs(h);
        }
        if (phase_deg != NULL) {
            double ph = carg(h) * (180.0 / PI);
            phase_deg[k] = ph == -180.0 ? 180.0 : ph;
        }
        if (coherence != NULL) {
            double a = cabs(sp->pxy[k]);
            double den = pxx * sp->pyy[k];
            /* |Pxy|^2 <= Pxx Pyy (Cauchy-Schwarz); clamp the rounding excess so gamma^2 stays in [0, 1]. */
            double g = den > 0.0 ? a * a / den : NAN;
            coherence[k] = g > 1.0 ? 1.0 : g;
        }
    }
    return DS_OK;
}

ds_status ds_spectral_estimate(ds_spectral *sp, const double y[], size_t n_record, double mag[], double phase_deg[],
                               double coherence[], size_t n_bins, ds_error *err)
{
    return estimate(sp, y, n_record, NULL, 0, n_bins, NULL, NULL, mag, phase_deg, coherence, err);
}

ds_status ds_spectral_estimate_impulsive(ds_spectral *sp, const double y[], size_t n_record, const ds_impulse imp[],
                                         size_t n_imp, double mag[], double phase_deg[], double coherence[],
                                         size_t n_bins, ds_error *err)
{
    return estimate(sp, y, n_record, imp, n_imp, n_bins, NULL, NULL, mag, phase_deg, coherence, err);
}

ds_status ds_spectral_estimate_complex(ds_spectral *sp, const double y[], size_t n_record, double h_re[], double h_im[],
                                       size_t n_bins, ds_error *err)
{
    return estimate(sp, y, n_record, NULL, 0, n_bins, h_re, h_im, NULL, NULL, NULL, err);
}

ds_status ds_spectral_psd(ds_spectral *sp, const double x[], size_t n_record, double psd[], size_t n_bins,
                          ds_error *err)
{
    if (sp->opt.method != DS_SPECTRAL_WELCH) {
        return ds_error_set(err, DS_EINVAL, "method", (double)sp->opt.method,
                            "method = sweep: the power spectral density needs a Welch workspace");
    }
    ds_status st = check_lengths(sp, n_record, n_bins, err);
    if (st != DS_OK) {
        return st;
    }
    st = check_finite(x, n_record, "signal", err);
    if (st != DS_OK) {
        return st;
    }
    memset(sp->pyy, 0, sizeof(double) * n_bins);
    for (size_t s = 0; s < sp->n_seg; s++) {
        transform_segment(sp, x, s);
        for (size_t k = 0; k < n_bins; k++) {
            double complex xk = bin_value(sp, k);
            sp->pyy[k] += creal(xk) * creal(xk) + cimag(xk) * cimag(xk);
        }
    }
    /* One-sided density: every bin but DC and Nyquist stands for its mirror image too (factor 2). */
    double scale = 1.0 / (sp->opt.rate * sp->wss * (double)sp->n_seg);
    for (size_t k = 0; k < n_bins; k++) {
        size_t kk = sp->k_lo + k;
        double c = (kk == 0 || 2 * kk == sp->n_dft) ? 1.0 : 2.0;
        psd[k] = c * scale * sp->pyy[k];
    }
    return DS_OK;
}

ds_status ds_spectral_set_run_input(ds_spectral *sp, const ds_model *model, const ds_road *road,
                                    const ds_channels *ch, const char *input, ds_error *err)
{
    const double *u = ds_channels_get(ch, input);
    if (u == NULL) {
        return ds_error_set(err, DS_EINVAL, "input", NAN, "input: the run has no channel '%s'", input);
    }
    double t_jump[DS_SPECTRAL_MAX_JUMPS];
    double duration = (double)(ch->n - 1) / ch->rate;
    size_t n_jump = ds_spectral_run_jumps(model, road, duration, t_jump, DS_SPECTRAL_MAX_JUMPS);
    ds_status st = ds_spectral_set_jumps(sp, t_jump, n_jump < DS_SPECTRAL_MAX_JUMPS ? n_jump : DS_SPECTRAL_MAX_JUMPS,
                                         err);
    return st != DS_OK ? st : ds_spectral_set_input(sp, u, ch->n, err);
}

ds_status ds_spectral_estimate_run(ds_spectral *sp, const ds_model *model, const ds_damper dampers[],
                                   const ds_road *road, const ds_channels *ch, const char *channel, double mag[],
                                   double phase_deg[], double coherence[], size_t n_bins, ds_error *err)
{
    const double *y = ds_channels_get(ch, channel);
    if (y == NULL) {
        return ds_error_set(err, DS_EINVAL, "output", NAN, "output: the run has no channel '%s'", channel);
    }
    ds_impulse imp[DS_SPECTRAL_MAX_JUMPS];
    double duration = (double)(ch->n - 1) / ch->rate;
    size_t n_imp = ds_spectral_run_impulses(model, dampers, road, duration, channel, imp, DS_SPECTRAL_MAX_JUMPS);
    return ds_spectral_estimate_impulsive(sp, y, ch->n, imp, n_imp < DS_SPECTRAL_MAX_JUMPS ? n_imp : DS_SPECTRAL_MAX_JUMPS,
                                          mag, phase_deg, coherence, n_bins, err);
}
