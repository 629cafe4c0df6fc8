/* road.h: road inputs known in closed form: step (ideal or ramped), sine sweep (log or linear law,
 * constant displacement or constant velocity amplitude), a sampled profile (time,height), an ISO 8608
 * random road (harmonic superposition, ds_road_lines), a (1 - cos) bump and a rectangular pothole, with
 * height, rate and second derivative at any instant and the sweep's instantaneous frequency.
 * Sweep (docs/conventions.md): y(t) = A(f(t)) sin(phi(t)), phi(t) = 2 pi int_0^t f, zero after the sweep ends.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_ROAD_H
#define DAMPSPEC_ROAD_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_road_kind {
    DS_ROAD_STEP,
    DS_ROAD_SWEEP,
    DS_ROAD_PROFILE,
    DS_ROAD_RANDOM,  /* ISO 8608 random road from ds_road_lines */
    DS_ROAD_BUMP,    /* (1 - cos) bump (or dip, height < 0) */
    DS_ROAD_POTHOLE  /* rectangular pothole: the road drops by depth, then comes back */
} ds_road_kind;

/* The two tracks of a half-roll car (left and right wheel paths) on a random road. */
typedef enum ds_track_mode {
    DS_TRACKS_IDENTICAL,  /* both wheels on the same profile */
    DS_TRACKS_INDEPENDENT,/* statistically independent profiles of the same PSD */
    DS_TRACKS_COHERENT    /* isotropic-surface coherence (Dodds and Robson 1973) at the track width */
} ds_track_mode;

/* An ISO 8608 random road as a sum of harmonics in distance x [m]:
 *   z(x) = sum_k A_k sin(2 pi n_k x + phi_k),
 * with n_k drawn uniformly in log n inside the k-th of lines_per_octave equal log bins over [n_lo, n_hi],
 * A_k = sqrt(2 int_bin Gd(n) dn) (so the band's variance is exact), phi_k uniform in [0, 2 pi).
 * Gd(n) = gd0 (n / n0)^(-w), n0 = 0.1 cycles/m (ISO 8608). Random numbers: GSL's MT19937 seeded with seed
 * (the same seed gives the same road on every machine), drawn per line as (position in bin, phase), then,
 * for a second track, one more phase per line. Driven at speed V, x = V t; the road fades in with a
 * raised cosine over the first fade seconds so the car starts at rest on it.
 * Second track (coherence rho(n) = 2^(1-nu) / Gamma(nu) u^nu K_nu(u), u = 2 pi n B, nu = w / 2, the
 * isotropic surface of Dodds and Robson, "The description of road surface roughness", J. Sound Vib. 31(2),
 * 1973): its line k is A_k (rho e^(i phi_k) + sqrt(1 - rho^2) e^(i psi_k)) (amp2, phase2), so the
 * cross-spectrum over the auto-spectrum is rho. Owned: allocate with ds_road_lines_alloc. */
typedef struct ds_road_lines {
    double gd0;            /* Gd(n0) [m^3] */
    double waviness;       /* w [-] */
    double n_lo, n_hi;     /* spatial band [cycles/m] */
    double speed;          /* V [m/s] */
    double fade;           /* fade-in time [s] */
    ds_track_mode tracks;
    double track_width;    /* B [m] (coherent tracks) */
    unsigned long seed;
    size_t n;              /* lines */
    double *n_cyc;         /* spatial frequency of each line [cycles/m] */
    double *omega;         /* 2 pi n_k V [rad/s] */
    double *amp, *phase;   /* track 1: [m], [rad] */
    double *amp2, *phase2; /* track 2 ([m], [rad]); equal to amp/phase when identical */
} ds_road_lines;

#define DS_ISO8608_N0 0.1 /* reference spatial frequency [cycles/m] */

/* ISO 8608 class 'A'..'H' (upper or lower case): the class's geometric-mean Gd(n0) [m^3]
 * (A 16e-6, each class 4 x the one before, H 262144e-6). DS_EINVAL naming "class" otherwise. */
DS_API ds_status ds_iso8608_class_gd0(const char *cls, double *gd0, ds_error *err);

/* Gd(n) [m^3] of the power law. */
DS_API double ds_road_psd_spatial(double gd0, double waviness, double n_cyc);

/* Lines for a road: gd0 > 0, waviness > 0, 0 < n_lo < n_hi, speed > 0, fade >= 0, lines_per_octave 1..4096,
 * track_width > 0 for coherent tracks. *out is NULL on failure. Free with ds_road_lines_free. */
DS_API ds_status ds_road_lines_alloc(double gd0, double waviness, double n_lo, double n_hi, double speed,
                                     double fade, unsigned lines_per_octave, unsigned long seed,
                                     ds_track_mode tracks, double track_width, ds_road_lines **out, ds_error *err);
DS_API void ds_road_lines_free(ds_road_lines *lines);

/* Coherence of the lines' two tracks at n_cyc [cycles/m] (cross-spectrum over auto-spectrum): identical 1,
 * independent 0, coherent the isotropic model above. */
DS_API double ds_road_track_coherence(const ds_road_lines *lines, double n_cyc);

/* Temporal one-sided PSD of the road at f_hz [m^2/Hz]: Gd(f/V)/V inside the band, 0 outside. */
DS_API double ds_road_lines_psd(const ds_road_lines *lines, double f_hz);
typedef enum ds_sweep_law { DS_SWEEP_LOG, DS_SWEEP_LINEAR } ds_sweep_law;
typedef enum ds_amplitude_law { DS_AMPLITUDE_DISPLACEMENT, DS_AMPLITUDE_VELOCITY } ds_amplitude_law;

#define DS_ROAD_MAX_EVENTS 4 /* discontinuities of a closed-form input (profiles: every sample) */

/* A plain value. A profile borrows its arrays: they must outlive every use of the road. */
typedef struct ds_road {
    ds_road_kind kind;
    int anti_phase;        /* half cars: second wheel gets -y (roll excitation, thesis Fig. 3.14) */
    int excitation;        /* which wheels the road drives: a ds_excitation (model.h) as int; 0 = the road as
                              driven (every wheel, the rear delayed). Every model built for a run on this road
                              takes it (ds_model_build_for_road; ds_sim_alloc applies it to its copy) */
    size_t excite_wheel;   /* the wheel of DS_EXCITE_WHEEL */
    /* step */
    double amplitude;      /* step height [m]; sweep displacement amplitude A0 [m] */
    double ramp;           /* step ramp time [s]; 0 = ideal step at t = 0 */
    /* sweep */
    double f0_hz, f1_hz;   /* start and end frequency [Hz], 0 < f0 < f1 */
    double sweep_time;     /* T [s] */
    ds_sweep_law law;
    ds_amplitude_law amplitude_law;
    double velocity;       /* constant-velocity amplitude V [m/s]: A(f) = V / (2 pi f) */
    /* profile: heights y[i] at strictly increasing times t[i], linear between, held outside */
    const double *t;       /* [s], borrowed */
    const double *y;       /* [m], borrowed */
    size_t n;
    /* random road: borrowed lines (must outlive every use of the road) */
    const ds_road_lines *lines;
    /* bump (height [m], any sign) and pothole (amplitude = depth [m] > 0): length [m] at speed [m/s],
       starting at time start [s] */
    double length;
    double speed;
    double start;
} ds_road;

/* Height, rate and second derivative of the base signal at one instant. At a discontinuity the
 * value is the right-hand limit (ds_road_eval) or the left-hand limit (ds_road_eval_left). */
typedef struct ds_road_jet {
    double y;     /* [m] */
    double ydot;  /* [m/s] */
    double yddot; /* [m/s^2] */
} ds_road_jet;

/* Step of height amplitude [m] (any sign, != 0), ramp [s] >= 0. */
DS_API ds_status ds_road_step(ds_road *r, double amplitude, double ramp, ds_error *err);

/* Sweep f0 -> f1 [Hz] over T [s]. law: log or linear. amplitude_law DISPLACEMENT uses `amplitude` [m],
 * VELOCITY uses it as V [m/s]. Requires 0 < f0 < f1, T > 0, amplitude > 0. */
DS_API ds_status ds_road_sweep(ds_road *r, double f0_hz, double f1_hz, double sweep_time, ds_sweep_law law,
                               ds_amplitude_law amplitude_law, double amplitude, ds_error *err);

/* Profile from n >= 2 samples (borrowed); t strictly increasing, t[0] >= 0, all finite.
 * Between 0 and t[0] the height is held at y[0] (a jump at t = 0 unless y[0] = 0); t < 0 is rest. */
DS_API ds_status ds_road_profile(ds_road *r, const double t[], const double y[], size_t n, ds_error *err);

/* Random road on borrowed lines (ds_road_lines_alloc). */
DS_API ds_status ds_road_random(ds_road *r, const ds_road_lines *lines, ds_error *err);

/* (1 - cos) bump: y = H/2 (1 - cos(2 pi V (t - start) / L)) for start <= t <= start + L/V; H != 0 [m]
 * (negative: a dip), L > 0 [m], V > 0 [m/s], start >= 0 [s]. */
DS_API ds_status ds_road_bump(ds_road *r, double height, double length, double speed, double start,
                              ds_error *err);

/* Rectangular pothole: y = -depth for start <= t < start + L/V; depth > 0 [m], L > 0 [m], V > 0, start >= 0. */
DS_API ds_status ds_road_pothole(ds_road *r, double depth, double length, double speed, double start,
                                 ds_error *err);

/* Base signal at time t [s] (t < 0: at rest, zero). */
DS_API void ds_road_eval(const ds_road *r, double t, ds_road_jet *out);
DS_API void ds_road_eval_left(const ds_road *r, double t, ds_road_jet *out);

/* The same for track 0 or 1 (half-roll left and right wheel paths): track 1 of a random road with a
 * second track reads amp2/phase2; every other road has one track and ignores the index. */
DS_API void ds_road_eval_track(const ds_road *r, size_t track, double t, int left, ds_road_jet *out);

/* Instantaneous sweep frequency [Hz] at t (NaN outside 0..T or for other kinds). */
DS_API double ds_road_frequency(const ds_road *r, double t);

/* Inverse: the time [s] at which the sweep passes f_hz (NaN outside f0..f1 or not a sweep). */
DS_API double ds_road_time_at_frequency(const ds_road *r, double f_hz);

/* The instants where the base signal or its derivatives jump, in increasing order, strictly
 * inside (t_from, t_to]; at most cap written, returns how many there are in total. A step has 0 (and the
 * ramp's end), a sweep its end T, a profile each sample time. Also listed: 0 for a sweep (its rate
 * jumps from rest to 2 pi f0 A(f0)) and for a profile with t[0] > 0 (it leaves rest there). A random road
 * has 0 and the end of its fade-in, a bump and a pothole their start and end. */
DS_API size_t ds_road_events(const ds_road *r, double t_from, double t_to, double events[], size_t cap);

#ifdef __cplusplus
}
#endif
#endif
