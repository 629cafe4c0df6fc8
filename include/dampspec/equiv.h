/* equiv.h: equivalent linear damping of a non-linear F-v curve and what follows from it: the harmonic
 * (describing-function) and Gaussian (statistical-linearisation) equivalents, the modes of the car with
 * every damper replaced by its equivalent, the self-consistent (quasi-linear) frequency response under a
 * sweep's road law, and an effective body and wheel-hop damping ratio read from that response.
 * A damping ratio from the slope at v = 0 misleads for knee curves; these are the amplitude-aware ones.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_EQUIV_H
#define DAMPSPEC_EQUIV_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/freq.h>
#include <dampspec/model.h>
#include <dampspec/modes.h>
#include <dampspec/road.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_equiv_kind {
    DS_EQUIV_HARMONIC, /* level = velocity amplitude V [m/s] of v = V sin(w t) */
    DS_EQUIV_GAUSSIAN  /* level = RMS sigma [m/s] of a zero-mean normal velocity */
} ds_equiv_kind;

/* "harmonic", "gaussian" and back (DS_EINVAL naming "equivalent" for anything else). */
DS_API const char *ds_equiv_kind_name(ds_equiv_kind kind);
DS_API ds_status ds_equiv_kind_parse(const char *text, ds_equiv_kind *kind, ds_error *err);

/* Equivalent linear damping coefficient c_eq [N s/m] of curve d at level > 0 [m/s]:
 *   harmonic: the linear damper that dissipates the same energy per cycle of v = V sin(w t)
 *             (the fundamental of the describing function; independent of w):
 *             c_eq(V) = 1/(pi V) int_0^{2 pi} F(V sin th) sin th dth;
 *   gaussian: c_eq(sigma) = E[F(v) v] / sigma^2 for v ~ N(0, sigma^2).
 * Both are evaluated in closed form over the curve's linear pieces (asin/sqrt per breakpoint crossed,
 * erf per breakpoint), so every curve kind (linear, asymmetric, knee, table) is exact to rounding.
 * A linear curve's c_eq is its slope at every level; an asymmetric one's is the mean of its slopes.
 * DS_EINVAL for a NULL d or c_eq, an unknown kind, or a level that is not finite and > 0 (param
 * "level"). *c_eq untouched on failure. */
DS_API ds_status ds_damper_equivalent(const ds_damper *d, ds_equiv_kind kind, double level, double *c_eq,
                                      ds_error *err);

/* Modes of model with dampers[j] (n_dampers == model->n_mounts, else DS_EBADLEN) each replaced by its
 * equivalent at the same level [m/s] (one level for every mount). OUT c_eq_out (may be NULL; room for
 * model->n_mounts): the coefficients used [N s/m]. out->linearised is 0 (the curves were not taken at
 * v = 0) and out->c_mount holds c_eq. Errors as ds_damper_equivalent and ds_modes_compute_linear;
 * outputs untouched on failure. */
DS_API ds_status ds_modes_equivalent(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                     ds_equiv_kind kind, double level, ds_modes *out, double c_eq_out[],
                                     ds_error *err);

/* The road of a sweep load case, frequency by frequency: Y(f) = amplitude (DS_AMPLITUDE_DISPLACEMENT,
 * [m]) or Y(f) = amplitude / (2 pi f) (DS_AMPLITUDE_VELOCITY, amplitude = road velocity V [m/s]), as
 * ds_road_sweep defines it. anti_phase drives wheel 1 with -y (half cars). */
typedef struct ds_road_law {
    ds_amplitude_law law; /* constant displacement or constant velocity */
    double amplitude;     /* A [m] or V [m/s], finite and > 0 */
    int anti_phase;       /* 0 or 1 */
} ds_road_law;

/* Fill law from a sweep road (kind DS_ROAD_SWEEP, else DS_EINVAL naming "road"). */
DS_API ds_status ds_road_law_from_sweep(ds_road_law *law, const ds_road *road, ds_error *err);

/* Self-consistent quasi-linear frequency response. At each frequency f_hz[i] > 0 the road is a sine
 * of height Y(f) (law); each damper j is replaced by its harmonic equivalent c_eq,j(V_j), and V_j, the
 * damper velocity amplitude the linear car with those coefficients produces, is solved for:
 *   V_j = w |travel_j(w; c_eq(V))| Y(f)         (travel per unit road height, see freq.h)
 * One mount: a scalar root (GSL Brent) in V, bracketed by a geometric scan up from V -> 0 (where
 * c_eq is the slope at v = 0); several mounts: a small fixed point, Gauss-Seidel sweeps of that scalar
 * root per mount with the others held, until no V moves by more than 1e-13 relative. Where the root is
 * not unique, the smallest V the scan brackets is taken. Cost: one complex solve of the car per
 * frequency; each trial V is then a 1x1 (2x2) solve by the Woodbury identity.
 * OUT out[i]: the response per unit road height of the car linearised at the solution (multiply by
 * Y(f) for the response itself); OUT v_amp (may be NULL; n * model->n_mounts values, v_amp[i *
 * n_mounts + j]): V_j [m/s]; OUT c_eq (may be NULL; same layout) [N s/m].
 * DS_EINVAL for a bad law or frequency, DS_EBADLEN for n_dampers != model->n_mounts, DS_ENUMERIC if a
 * root cannot be found; outputs untouched on failure. No allocation per frequency. */
DS_API ds_status ds_frf_quasilinear(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                    const ds_road_law *law, const double f_hz[], size_t n, ds_frf_point out[],
                                    double v_amp[], double c_eq[], ds_error *err);

/* Which resonance ds_equiv_zeta reads. */
typedef enum ds_equiv_resonance {
    DS_RESONANCE_BODY,     /* the body coordinate's peak (quarter cars: body; half and full cars: bounce,
                              or under an anti-phase law roll, pitch where there is no roll) near the body
                              mode */
    DS_RESONANCE_WHEEL_HOP /* the wheel coordinate's peak (wheel 0) near the wheel-hop mode */
} ds_equiv_resonance;

/* Effective damping ratio of a resonance read from the quasi-linear response. Method (a fitted pole
 * pair): find the frequency f_peak where the quasi-linear displacement magnitude of the resonance's
 * coordinate peaks (GSL Brent minimisation inside a window around the v = 0 mode: body between
 * f_body/3 and sqrt(f_body f_wheel), wheel hop between sqrt(f_body f_wheel) and 2.5 f_wheel), take
 * the self-consistent damper velocity amplitudes there, and report the pole pair of the car linearised
 * with c_eq(V) at those amplitudes: zeta = -Re p / |p| of its body (or wheel-hop) mode, the mode whose
 * f_n is closest to f_peak among the body (or wheel) labels, unless the mode the law drives exists: the
 * body mode named as the coordinate ("body", "bounce", "roll", "pitch"), the wheel mode "hop" /
 * "hop_in_phase" in phase, "tramp" / "hop_anti_phase" in anti-phase (half and full cars). For a linear curve this is exactly the
 * modes' zeta. Also reported: the half-power reading of the same peak, (f_hi - f_lo) / (2 f_peak) of
 * the displacement magnitude at |X_peak| / sqrt 2 (a second opinion: on the 2-DoF car it differs from
 * the pole's zeta by the coupling and the damper's zero, a few per cent on the reference car).
 * DS_EINVAL for a quarter1 model asking for the wheel hop, a bad law; DS_ENUMERIC if the window holds
 * no peak or no oscillatory mode of that kind (the pair is over-damped). out untouched on failure. */
typedef struct ds_equiv_zeta {
    ds_equiv_resonance which;
    double f_peak_hz;                /* where the quasi-linear displacement magnitude peaks [Hz] */
    double peak;                     /* that magnitude per unit road height [m/m or rad/m] */
    double v_amp[DS_MAX_MOUNTS];     /* damper velocity amplitudes at f_peak [m/s] */
    double c_eq[DS_MAX_MOUNTS];      /* harmonic equivalents there [N s/m] */
    ds_mode mode;                    /* the pole pair of the car linearised with c_eq (zeta, f_n, ...) */
    double zeta;                     /* = mode.zeta: the effective damping ratio */
    double zeta_half_power;          /* half-power reading (NaN if the magnitude never falls to 1/sqrt 2
                                        inside the window on a side) */
} ds_equiv_zeta;

DS_API ds_status ds_equiv_zeta_compute(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                       const ds_road_law *law, ds_equiv_resonance which, ds_equiv_zeta *out,
                                       ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
