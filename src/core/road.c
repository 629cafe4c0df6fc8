/* road.c: closed-form road inputs (include/dampspec/road.h): ideal and ramped steps, log and linear
 * sine sweeps with constant-displacement or constant-velocity amplitude, sampled profiles, random roads
 * (lines in road_random.c), (1 - cos) bumps and rectangular potholes, each with
 * analytic height, rate and second derivative and one-sided limits at its discontinuities (docs/conventions.md).
 * SPDX-License-Identifier: MIT */
#include <dampspec/road.h>

#include "road_impl.h"

#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const ds_road_jet REST = {0.0, 0.0, 0.0};

static ds_status check_road_out(const ds_road *r, ds_error *err)
{
    if (r == NULL) {
        return ds_error_set(err, DS_EINVAL, "r", NAN, "road pointer r is NULL: must point to storage");
    }
    return DS_OK;
}

ds_status ds_road_step(ds_road *r, double amplitude, double ramp, ds_error *err)
{
    ds_status s;
    if ((s = check_road_out(r, err)) != DS_OK) {
        return s;
    }
    if (!(isfinite(amplitude) && amplitude != 0.0)) {
        return ds_error_set(err, DS_EINVAL, "amplitude", amplitude,
                            "step amplitude = %g m: must be finite and non-zero", amplitude);
    }
    if (!(isfinite(ramp) && ramp >= 0.0)) {
        return ds_error_set(err, DS_EINVAL, "ramp", ramp, "step ramp = %g s: must be finite and >= 0", ramp);
    }
    ds_road out;
    memset(&out, 0, sizeof out);
    out.kind = DS_ROAD_STEP;
    out.amplitude = amplitude;
    out.ramp = ramp;
    *r = out;
    return DS_OK;
}

ds_status ds_road_sweep(ds_road *r, double f0_hz, double f1_hz, double sweep_time, ds_sweep_law law,
                        ds_amplitude_law amplitude_law, double amplitude, ds_error *err)
{
    ds_status s;
    if ((s = check_road_out(r, err)) != DS_OK) {
        return s;
    }
    if (!(isfinite(f0_hz) && f0_hz > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "f0_hz", f0_hz, "sweep f0 = %g Hz: must be finite and > 0", f0_hz);
    }
    if (!(isfinite(f1_hz) && f1_hz > f0_hz)) {
        return ds_error_set(err, DS_EINVAL, "f1_hz", f1_hz, "sweep f1 = %g Hz: must be finite and > f0 = %g Hz",
                            f1_hz, f0_hz);
    }
    if (!(isfinite(sweep_time) && sweep_time > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "sweep_time", sweep_time, "sweep time T = %g s: must be finite and > 0",
                            sweep_time);
    }
    if (law != DS_SWEEP_LOG && law != DS_SWEEP_LINEAR) {
        return ds_error_set(err, DS_EINVAL, "law", (double)law, "sweep law = %d: must be DS_SWEEP_LOG (%d) or "
                            "DS_SWEEP_LINEAR (%d)", (int)law, (int)DS_SWEEP_LOG, (int)DS_SWEEP_LINEAR);
    }
    if (amplitude_law != DS_AMPLITUDE_DISPLACEMENT && amplitude_law != DS_AMPLITUDE_VELOCITY) {
        return ds_error_set(err, DS_EINVAL, "amplitude_law", (double)amplitude_law,
                            "amplitude law = %d: must be DS_AMPLITUDE_DISPLACEMENT (%d) or DS_AMPLITUDE_VELOCITY (%d)",
                            (int)amplitude_law, (int)DS_AMPLITUDE_DISPLACEMENT, (int)DS_AMPLITUDE_VELOCITY);
    }
    const char *unit = amplitude_law == DS_AMPLITUDE_VELOCITY ? "m/s" : "m";
    if (!(isfinite(amplitude) && amplitude > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "amplitude", amplitude, "sweep amplitude = %g %s: must be finite and > 0",
                            amplitude, unit);
    }
    ds_road out;
    memset(&out, 0, sizeof out);
    out.kind = DS_ROAD_SWEEP;
    out.f0_hz = f0_hz;
    out.f1_hz = f1_hz;
    out.sweep_time = sweep_time;
    out.law = law;
    out.amplitude_law = amplitude_law;
    /* The field that is not used stays 0, so a reader cannot mistake V for a displacement. */
    if (amplitude_law == DS_AMPLITUDE_VELOCITY) {
        out.velocity = amplitude;
    } else {
        out.amplitude = amplitude;
    }
    *r = out;
    return DS_OK;
}

ds_status ds_road_profile(ds_road *r, const double t[], const double y[], size_t n, ds_error *err)
{
    ds_status s;
    if ((s = check_road_out(r, err)) != DS_OK) {
        return s;
    }
    if (t == NULL || y == NULL) {
        return ds_error_set(err, DS_EINVAL, t == NULL ? "t" : "y", NAN, "profile array is NULL: must point to n values");
    }
    if (n < 2) {
        return ds_error_set(err, DS_EINVAL, "n", (double)n, "profile has %zu samples: must have at least 2", n);
    }
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(t[i])) {
            return ds_error_set(err, DS_EINVAL, "t", t[i], "profile sample %zu: time %g s is not finite", i + 1, t[i]);
        }
        if (!isfinite(y[i])) {
            return ds_error_set(err, DS_EINVAL, "y", y[i], "profile sample %zu: height %g m is not finite", i + 1,
                                y[i]);
        }
        if (i == 0 && t[0] < 0.0) {
            return ds_error_set(err, DS_EINVAL, "t", t[0], "profile sample 1: time %g s: must be >= 0", t[0]);
        }
        if (i > 0 && !(t[i] > t[i - 1])) {
            return ds_error_set(err, DS_EINVAL, "t", t[i], "profile sample %zu: time %g s not above the previous %g s",
                                i + 1, t[i], t[i - 1]);
        }
    }
    ds_road out;
    memset(&out, 0, sizeof out);
    out.kind = DS_ROAD_PROFILE;
    out.t = t;
    out.y = y;
    out.n = n;
    *r = out;
    return DS_OK;
}

ds_status ds_road_random(ds_road *r, const ds_road_lines *lines, ds_error *err)
{
    ds_status s;
    if ((s = check_road_out(r, err)) != DS_OK) {
        return s;
    }
    if (lines == NULL || lines->n == 0) {
        return ds_error_set(err, DS_EINVAL, "lines", NAN, "random road needs its lines (ds_road_lines_alloc)");
    }
    ds_road out;
    memset(&out, 0, sizeof out);
    out.kind = DS_ROAD_RANDOM;
    out.lines = lines;
    out.speed = lines->speed;
    *r = out;
    return DS_OK;
}

static ds_status check_event_road(double length, double speed, double start, ds_error *err)
{
    if (!(isfinite(length) && length > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "length", length, "length = %g m: must be a finite number > 0", length);
    }
    if (!(isfinite(speed) && speed > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "speed", speed, "speed = %g m/s: must be a finite number > 0", speed);
    }
    if (!(isfinite(start) && start >= 0.0)) {
        return ds_error_set(err, DS_EINVAL, "start", start, "start = %g s: must be a finite number >= 0", start);
    }
    return DS_OK;
}

ds_status ds_road_bump(ds_road *r, double height, double length, double speed, double start, ds_error *err)
{
    ds_status s;
    if ((s = check_road_out(r, err)) != DS_OK) {
        return s;
    }
    if (!(isfinite(height) && height != 0.0)) {
        return ds_error_set(err, DS_EINVAL, "height", height, "bump height = %g m: must be finite and non-zero",
                            height);
    }
    if ((s = check_event_road(length, speed, start, err)) != DS_OK) {
        return s;
    }
    ds_road out;
    memset(&out, 0, sizeof out);
    out.kind = DS_ROAD_BUMP;
    out.amplitude = height;
    out.length = length;
    out.speed = speed;
    out.start = start;
    *r = out;
    return DS_OK;
}

ds_status ds_road_pothole(ds_road *r, double depth, double length, double speed, double start, ds_error *err)
{
    ds_status s;
    if ((s = check_road_out(r, err)) != DS_OK) {
        return s;
    }
    if (!(isfinite(depth) && depth > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "depth", depth, "pothole depth = %g m: must be a finite number > 0",
                            depth);
    }
    if ((s = check_event_road(length, speed, start, err)) != DS_OK) {
        return s;
    }
    ds_road out;
    memset(&out, 0, sizeof out);
    out.kind = DS_ROAD_POTHOLE;
    out.amplitude = depth;
    out.length = length;
    out.speed = speed;
    out.start = start;
    *r = out;
    return DS_OK;
}

/* ---- sweep ---------------------------------------------------------------------------------------- */

/* Instantaneous frequency f [Hz] and its first two time derivatives, 0 <= t <= T. */
static void sweep_frequency(const ds_road *r, double t, double *f, double *fd, double *fdd)
{
    const double T = r->sweep_time;
    if (r->law == DS_SWEEP_LOG) {
        /* f = f0 (f1/f0)^(t/T) = f0 e^(L t) with L = ln(f1/f0)/T, so f' = L f and f'' = L^2 f. */
        const double L = log(r->f1_hz / r->f0_hz) / T;
        *f = r->f0_hz * exp(L * t);
        *fd = L * *f;
        *fdd = L * *fd;
    } else {
        const double k = (r->f1_hz - r->f0_hz) / T;
        *f = r->f0_hz + k * t;
        *fd = k;
        *fdd = 0.0;
    }
}

/* Phase phi(t) = 2 pi int_0^t f [rad]. Log law: 2 pi f0 T/ln r (r^(t/T) - 1), written with expm1 so the
 * phase keeps full relative accuracy for small t; linear law: 2 pi (f0 t + (f1 - f0) t^2 / (2T)). */
static double sweep_phase(const ds_road *r, double t)
{
    const double T = r->sweep_time;
    if (r->law == DS_SWEEP_LOG) {
        const double L = log(r->f1_hz / r->f0_hz) / T;
        return 2.0 * M_PI * r->f0_hz * expm1(L * t) / L;
    }
    return 2.0 * M_PI * (r->f0_hz * t + 0.5 * (r->f1_hz - r->f0_hz) * t * t / T);
}

static void sweep_eval(const ds_road *r, double t, ds_road_jet *out)
{
    double f, fd, fdd, phi;
    if (r->law == DS_SWEEP_LOG) {
        /* One logarithm and one expm1 give both f = f0 e^(L t) and the phase (the hot path of a run). */
        const double L = log(r->f1_hz / r->f0_hz) / r->sweep_time;
        const double em1 = expm1(L * t);
        f = r->f0_hz + r->f0_hz * em1;
        fd = L * f;
        fdd = L * fd;
        phi = 2.0 * M_PI * r->f0_hz * em1 / L;
    } else {
        sweep_frequency(r, t, &f, &fd, &fdd);
        phi = sweep_phase(r, t);
    }
    /* Amplitude and its derivatives through f(t). Constant velocity: A = V/(2 pi f), so
     * A' = -V f'/(2 pi f^2) and A'' = V/(2 pi) (2 f'^2/f^3 - f''/f^2). */
    double A, Ad, Add;
    if (r->amplitude_law == DS_AMPLITUDE_VELOCITY) {
        const double c = r->velocity / (2.0 * M_PI);
        A = c / f;
        Ad = -c * fd / (f * f);
        Add = c * (2.0 * fd * fd / (f * f * f) - fdd / (f * f));
    } else {
        A = r->amplitude;
        Ad = 0.0;
        Add = 0.0;
    }
    const double w = 2.0 * M_PI * f;   /* phi' */
    const double wd = 2.0 * M_PI * fd; /* phi'' */
    const double s = sin(phi), c = cos(phi);
    /* y = A sin(phi); product and chain rule for the derivatives. */
    out->y = A * s;
    out->ydot = Ad * s + A * w * c;
    out->yddot = Add * s + 2.0 * Ad * w * c + A * (wd * c - w * w * s);
}

double ds_road_frequency(const ds_road *r, double t)
{
    if (r == NULL || r->kind != DS_ROAD_SWEEP || !(t >= 0.0 && t <= r->sweep_time)) {
        return NAN;
    }
    double f, fd, fdd;
    sweep_frequency(r, t, &f, &fd, &fdd);
    return f;
}

double ds_road_time_at_frequency(const ds_road *r, double f_hz)
{
    if (r == NULL || r->kind != DS_ROAD_SWEEP || !(f_hz >= r->f0_hz && f_hz <= r->f1_hz)) {
        return NAN;
    }
    const double T = r->sweep_time;
    double t;
    if (r->law == DS_SWEEP_LOG) {
        t = T * log(f_hz / r->f0_hz) / log(r->f1_hz / r->f0_hz);
    } else {
        t = T * (f_hz - r->f0_hz) / (r->f1_hz - r->f0_hz);
    }
    return t < T ? t : T; /* rounding must not push the end frequency past the sweep */
}

/* ---- step and profile ----------------------------------------------------------------------------- */

/* Step at time t, with left = 1 for the left-hand limit. The ideal step's Dirac rate is not
 * representable and is left out: y jumps, ydot and yddot stay 0. */
static void step_eval(const ds_road *r, double t, int left, ds_road_jet *out)
{
    const double A = r->amplitude;
    *out = REST;
    if (t < 0.0 || (left && t == 0.0)) {
        return;
    }
    if (r->ramp == 0.0 || t > r->ramp || (!left && t == r->ramp)) {
        out->y = A;
        return;
    }
    /* Inside the ramp (or at its end from the left): y = A t / ramp; the acceleration impulses at its
     * ends are left out like the ideal step's. */
    out->y = A * t / r->ramp;
    out->ydot = A / r->ramp;
}

/* Profile: linear between samples; y = y[0] for 0 <= t < t[0] and y = y[n-1] after the last sample
 * (held), 0 for t < 0 (at rest). The rate is the slope of the segment, 0 where held. */
static void profile_eval(const ds_road *r, double t, int left, ds_road_jet *out)
{
    const double *ts = r->t, *ys = r->y;
    const size_t n = r->n;
    *out = REST;
    if (t < 0.0 || (left && t == 0.0)) {
        return;
    }
    if (t < ts[0] || (left && t == ts[0])) {
        out->y = ys[0];
        return;
    }
    if (t > ts[n - 1] || (!left && t == ts[n - 1])) {
        out->y = ys[n - 1];
        return;
    }
    /* Segment j = [ts[j], ts[j+1]]: the right limit takes the segment starting at t, the left limit
     * the segment ending at t. Binary search for the first sample above t (right) or at/above t (left). */
    size_t lo = 0, hi = n;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (left ? ts[mid] < t : ts[mid] <= t) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    const size_t j = lo - 1; /* 0 <= j <= n - 2 by the range checks above */
    const double slope = (ys[j + 1] - ys[j]) / (ts[j + 1] - ts[j]);
    out->y = ys[j] + slope * (t - ts[j]);
    out->ydot = slope;
}

/* (1 - cos) bump over [start, start + L/V]: y = H/2 (1 - cos(a u)), a = 2 pi V / L, u = t - start. Outside
 * the bump the road is flat; at the ends y and ydot are continuous and yddot jumps. */
static void bump_eval(const ds_road *r, double t, int left, ds_road_jet *out)
{
    const double t1 = r->start + r->length / r->speed;
    *out = REST;
    if (t < r->start || (left && t == r->start) || t > t1 || (!left && t == t1)) {
        return;
    }
    const double a = 2.0 * M_PI * r->speed / r->length;
    const double u = t - r->start;
    const double H = r->amplitude;
    out->y = 0.5 * H * (1.0 - cos(a * u));
    out->ydot = 0.5 * H * a * sin(a * u);
    out->yddot = 0.5 * H * a * a * cos(a * u);
}

/* Rectangular pothole: -depth on [start, start + L/V), edges as jumps (right limits at the edges). */
static void pothole_eval(const ds_road *r, double t, int left, ds_road_jet *out)
{
    const double t1 = r->start + r->length / r->speed;
    *out = REST;
    if (t < r->start || (left && t == r->start) || t > t1 || (!left && t == t1)) {
        return;
    }
    out->y = -r->amplitude;
}

static void road_eval_track(const ds_road *r, size_t track, double t, int left, ds_road_jet *out)
{
    if (out == NULL) {
        return;
    }
    if (r == NULL) {
        *out = REST;
        return;
    }
    switch (r->kind) {
    case DS_ROAD_STEP:
        step_eval(r, t, left, out);
        return;
    case DS_ROAD_SWEEP:
        /* Before the start and after the end the road is flat; the right limit at T is 0 and the
         * left limit at 0 is 0 (the sweep starts from rest with a jump in rate). */
        if (t < 0.0 || (left && t == 0.0) || t > r->sweep_time || (!left && t == r->sweep_time)) {
            *out = REST;
            return;
        }
        sweep_eval(r, t, out);
        return;
    case DS_ROAD_PROFILE:
        profile_eval(r, t, left, out);
        return;
    case DS_ROAD_RANDOM:
        if (t < 0.0 || (left && t == 0.0) || r->lines == NULL) {
            *out = REST;
            return;
        }
        ds_road_lines_eval(r->lines, track, t, out);
        return;
    case DS_ROAD_BUMP:
        bump_eval(r, t, left, out);
        return;
    case DS_ROAD_POTHOLE:
        pothole_eval(r, t, left, out);
        return;
    default:
        *out = REST;
        return;
    }
}

static void road_eval(const ds_road *r, double t, int left, ds_road_jet *out)
{
    road_eval_track(r, 0, t, left, out);
}

void ds_road_eval_track(const ds_road *r, size_t track, double t, int left, ds_road_jet *out)
{
    road_eval_track(r, track, t, left, out);
}

void ds_road_eval(const ds_road *r, double t, ds_road_jet *out)
{
    road_eval(r, t, 0, out);
}

void ds_road_eval_left(const ds_road *r, double t, ds_road_jet *out)
{
    road_eval(r, t, 1, out);
}

/* Count (and write up to cap of) the candidate instants cand[0..m) inside (t_from, t_to]. */
static size_t keep_events(const double cand[], size_t m, double t_from, double t_to, double events[], size_t cap,
                          size_t count)
{
    for (size_t i = 0; i < m; i++) {
        if (cand[i] > t_from && cand[i] <= t_to) {
            if (count < cap) {
                events[count] = cand[i];
            }
            count++;
        }
    }
    return count;
}

size_t ds_road_events(const ds_road *r, double t_from, double t_to, double events[], size_t cap)
{
    if (r == NULL) {
        return 0;
    }
    if (events == NULL) {
        cap = 0;
    }
    double cand[2];
    switch (r->kind) {
    case DS_ROAD_STEP:
        cand[0] = 0.0;
        cand[1] = r->ramp;
        return keep_events(cand, r->ramp > 0.0 ? 2 : 1, t_from, t_to, events, cap, 0);
    case DS_ROAD_SWEEP:
        /* The sweep starts from rest with ydot(0+) = 2 pi f0 A(f0) (a rate jump at 0) and stops at T. */
        cand[0] = 0.0;
        cand[1] = r->sweep_time;
        return keep_events(cand, 2, t_from, t_to, events, cap, 0);
    case DS_ROAD_PROFILE: {
        size_t count = 0;
        if (r->t[0] > 0.0) {
            cand[0] = 0.0; /* the road leaves rest at 0 to hold y[0] */
            count = keep_events(cand, 1, t_from, t_to, events, cap, count);
        }
        /* Samples are sorted: binary search the first sample above t_from, then walk. */
        size_t lo = 0, hi = r->n;
        while (lo < hi) {
            const size_t mid = lo + (hi - lo) / 2;
            if (r->t[mid] <= t_from) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        for (size_t i = lo; i < r->n && r->t[i] <= t_to; i++) {
            if (count < cap) {
                events[count] = r->t[i];
            }
            count++;
        }
        return count;
    }
    case DS_ROAD_RANDOM:
        /* Leaves rest at 0 (a jump unless faded in); the fade-in's end is a kink in yddot. */
        cand[0] = 0.0;
        cand[1] = r->lines != NULL ? r->lines->fade : 0.0;
        return keep_events(cand, cand[1] > 0.0 ? 2 : 1, t_from, t_to, events, cap, 0);
    case DS_ROAD_BUMP:
    case DS_ROAD_POTHOLE:
        cand[0] = r->start;
        cand[1] = r->start + r->length / r->speed;
        return keep_events(cand, 2, t_from, t_to, events, cap, 0);
    default:
        return 0;
    }
}
