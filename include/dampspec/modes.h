/* modes.h: poles and modes of the linear(ised) model: eigenvalues of the first-order state matrix,
 * omega_n = |p|, zeta = -Re(p)/|p|, each mode labelled by where its eigenvector's energy sits.
 * Non-linear curves enter through their linearisation at v = 0 (ds_damper_linearised).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_MODES_H
#define DAMPSPEC_MODES_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_mode {
    const char *label;           /* static: "body", "wheel_hop" (quarter cars); "bounce", "roll" (half-roll),
                                    "bounce", "pitch" (half-pitch) for the body modes.
                                    A half car's wheel modes are named by their shape: with s the share of
                                    the two wheels' kinetic energy held by one wheel (energy[] below),
                                      - one wheel dominates, s > 0.8 (the other moves at most half as
                                        much, mass-weighted): "left_hop" / "right_hop" (half-roll),
                                        "front_hop" / "rear_hop" (half-pitch);
                                      - both take part, in phase (phase between the wheels within 45
                                        degrees of 0): "hop" (half-roll), "hop_in_phase" (half-pitch);
                                      - both take part, anti-phase (within 45 degrees of 180): "tramp"
                                        (half-roll), "hop_anti_phase" (half-pitch);
                                      - both take part but nearer a quarter period apart (heavy, uneven
                                        damping): named for the wheel with the larger share, as above.
                                    (The phase is that of conj(x_1) x_2, x_1, x_2 the eigenvector's left
                                    and right, or front and rear, wheel amplitudes.) A symmetric car's
                                    wheel modes are always both-wheel ones; as the two wheel frequencies
                                    are close, a small asymmetry makes them one wheel each (thesis car,
                                    heavier right wheel: beyond 2 % at 2113.62 N s/m, 0.04 % undamped).
                                    The two oscillatory wheel modes get distinct names.
                                    Full car: "bounce", "pitch", "roll" and per axle "front_hop",
                                    "front_tramp", "rear_hop", "rear_tramp" (hop: the axle's wheels in
                                    phase, tramp: anti-phase, scored by the split of the axle's wheel
                                    energy into |x_l + x_r|^2 and |x_l - x_r|^2), distinct by the best
                                    assignment of shares; locked twins "<body>_on_tyres".
                                    Dampers so stiff that the masses move together on
                                    the tyres (the tyres hold most of the mode's potential energy, the
                                    body most of its kinetic energy): "body_and_wheel_on_tyre" (quarter2,
                                    once the wheel-hop pair is over-damped), "bounce_on_tyres" and
                                    "roll_on_tyres" (half-roll), "bounce_on_tyres" and "pitch_on_tyres"
                                    (half-pitch); these tend to the rigid car on its tyres as the
                                    damping grows. Real poles: "<label>_real" of the base label (a real
                                    wheel pole by its own shape: "hop_real", "rear_hop_real", ...) */
    int oscillatory;             /* 1: complex pair (reported once, im > 0); 0: real pole */
    double re, im;               /* pole [rad/s] */
    double omega_n;              /* |p| [rad/s] */
    double f_n;                  /* omega_n / (2 pi) [Hz] */
    double zeta;                 /* -re / |p| (1 for a real pole) */
    double energy[DS_MAX_DOF];   /* kinetic-energy share of each coordinate, sums to 1:
                                    Re(conj(qdot_i) (M qdot)_i) / (qdot^H M qdot); for a lightly damped
                                    mode passing equilibrium this is its share of the whole energy */
} ds_mode;

typedef struct ds_modes {
    size_t n;                     /* modes found: pairs count once, real poles each */
    ds_mode mode[DS_MAX_STATE];   /* sorted by omega_n ascending */
    int linearised;               /* 1 if any damper curve was non-linear and linearised at v = 0 */
    double c_mount[DS_MAX_MOUNTS];/* the damping slopes used [N s/m] */
} ds_modes;

/* Modes of model with dampers[j] at mount j (n_dampers == model->n_mounts, else DS_EBADLEN).
 * DS_ENUMERIC if the eigen-solver fails. out untouched on failure. */
DS_API ds_status ds_modes_compute(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                  ds_modes *out, ds_error *err);

/* Same with explicit linear damping slopes per mount [N s/m]. */
DS_API ds_status ds_modes_compute_linear(const ds_model *model, const double c_mount[], ds_modes *out,
                                         ds_error *err);

/* The linear damping slopes ds_modes_compute and ds_frf_compute use: c_mount[j] =
 * ds_damper_linearised(&dampers[j]) [N s/m], the slope at v = 0, for each of the model's n_mounts mounts
 * (OUT c_mount: room for DS_MAX_MOUNTS). OUT *linearised (may be NULL): 1 if any curve is non-linear.
 * DS_EINVAL for a NULL model, or NULL dampers with n_dampers > 0; DS_EBADLEN if n_dampers !=
 * model->n_mounts. c_mount and *linearised untouched on failure. */
DS_API ds_status ds_modes_damper_slopes(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                        double c_mount[], int *linearised, ds_error *err);

/* What ds_modes_compute_linear and ds_frf_compute_linear check first: model is one ds_model_build could
 * have made (known kind, 1..DS_MAX_DOF coordinates, 1..DS_MAX_WHEELS wheels, at most DS_MAX_MOUNTS
 * mounts, finite positive masses on M's diagonal) and c_mount[j] is finite and >= 0 for each mount.
 * DS_EINVAL naming "model" or "c_mount", with the offending value. */
DS_API ds_status ds_modes_check_linear(const ds_model *model, const double c_mount[], ds_error *err);

/* Closed forms of the zero-free second-order step omega_n^2 / (s^2 + 2 zeta omega_n s + omega_n^2), the
 * form the thesis uses for the 1-DoF car (eqs. 2.17-2.21). Eq. 2.19 is corrected: the overshoot is
 * 100 exp(-zeta pi / sqrt(1 - zeta^2)) %, with no omega. The true base-excited car
 * (c s + k)/(m s^2 + c s + k) has the damper's zero and overshoots more: simulate it for that. */
typedef struct ds_second_order {
    double overshoot_pct; /* [%], 0 for zeta >= 1 */
    double peak_time;     /* pi / (omega_n sqrt(1 - zeta^2)) [s], +inf for zeta >= 1 */
    double settling_time; /* the thesis's estimate 4 / (zeta omega_n) [s] (eq. 2.21) */
} ds_second_order;

/* Fill out for omega_n [rad/s] > 0 and zeta >= 0 (NaN fields otherwise). */
DS_API void ds_modes_second_order(double omega_n, double zeta, ds_second_order *out);

/* The mode with a given label, or NULL. */
DS_API const ds_mode *ds_modes_find(const ds_modes *modes, const char *label);

/* 1 if label is one a wheel mode takes (see ds_mode.label): "wheel_hop", "hop", "tramp", "left_hop",
 * "right_hop", "front_hop", "rear_hop", "hop_in_phase", "hop_anti_phase" or the "_real" twin of one;
 * 0 for body labels, NULL and anything else. For callers that want "the wheel modes" of a half car
 * whatever their shape (the names change with the car's symmetry). */
DS_API int ds_modes_is_wheel_label(const char *label);

#ifdef __cplusplus
}
#endif
#endif
