/* doe.h: two-level full factorial Design of Experiments (thesis sections 3.3.5, 4.3.2; docs/doe-and-matching.md):
 * the design matrix in standard (Yates) order with every interaction column, effects
 * mean(+1) - mean(-1), magnitudes, normalised magnitudes and Pareto ranks, an optional centre point
 * for curvature, and the runs of a vehicle + damper + load case executed on N threads.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_DOE_H
#define DAMPSPEC_DOE_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/metrics.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_DOE_MAX_FACTORS 10 /* k <= 10: 1024 runs, 1023 columns */

/* Design conventions.
 * Runs: n_runs = 2^k, run r (0-based) sets factor i (0-based) to coded level +1 if bit i of r is set,
 * else -1: the first factor alternates fastest (standard Yates order, thesis Fig. 3.10).
 * Columns: n_columns = 2^k - 1, column c (0-based) is the product of the factors whose bits are set in
 * c + 1; so for factors HS, LS, KP the columns are HS, LS, HS*LS, KP, HS*KP, LS*KP, HS*LS*KP
 * (Fig. 3.10) and the order generalises to any k. A column's name joins its factors' labels with '*'.
 * Effect of column c on a response y: mean(y | sign +1) - mean(y | sign -1) = (2 / n_runs) sum_r s_rc y_r.
 * The centre point (optional) sets every factor to the middle of its levels (coded 0); its curvature
 * is y(centre) - mean(y over the factorial runs), 0 for a response linear in the factors and their
 * products. */

/* What a factor changes. Damper factors act on the base damper (a knee curve, or a linear/asymmetric
 * one when no high-speed slope or knee is involved), vehicle factors on the base vehicle. */
typedef enum ds_doe_target {
    DS_DOE_LS,               /* "ls": low-speed slope, both directions; compression = rebound * base ratio */
    DS_DOE_HS,               /* "hs": high-speed slope, both directions, same rule */
    DS_DOE_KNEE,             /* "knee": knee velocity [m/s], both directions, same rule */
    DS_DOE_LS_REBOUND,       /* "ls_rebound" [N s/m] */
    DS_DOE_LS_COMPRESSION,   /* "ls_compression" [N s/m] */
    DS_DOE_HS_REBOUND,       /* "hs_rebound" [N s/m] */
    DS_DOE_HS_COMPRESSION,   /* "hs_compression" [N s/m] */
    DS_DOE_KNEE_REBOUND,     /* "knee_rebound" [m/s] */
    DS_DOE_KNEE_COMPRESSION, /* "knee_compression" [m/s] */
    DS_DOE_RATIO,            /* "ratio": compression slopes = ratio * rebound slopes (LS and HS) [-] */
    DS_DOE_VEHICLE           /* any parameter ds_vehicle_set knows ("ms", "ks", "ix", ...) of the model */
} ds_doe_target;

/* One factor: a plain value. */
typedef struct ds_doe_factor {
    char name[32];        /* as given: "hs", "ls_rebound", "ms" */
    char label[32];       /* column label: upper case name, "knee" -> "KP" ("HS", "KP_REBOUND", "MS") */
    ds_doe_target target;
    double low, high;     /* physical levels, low < high, in unit */
    char unit[16];        /* "N s/m", "m/s", "", "kg", "N/m", ... */
    char mount[16];       /* damper factors: the mount or group it acts on ("front" of "front.ls", a name
                             ds_model_mount_select knows); "" = every mount */
} ds_doe_factor;

/* Parse "NAME=LOW:HIGH" (levels in the factor's unit) for a model kind. A damper factor may be
 * qualified by a mount or group of the model, "MOUNT.NAME" ("front.ls", "rr.hs", "left.knee"): it then
 * acts on those mounts only (ds_doe_apply_mounts); the label is "FRONT.LS". DS_EINVAL names the factor
 * when the name is unknown for that model (the message lists the accepted names), when low >= high,
 * or when a level is outside the parameter's range (slopes >= 0, knees and ratio > 0, vehicle
 * parameters as ds_vehicle_check accepts them); DS_EPARSE for text without '=' or ':' or with
 * numbers that do not parse. *f untouched on failure. */
DS_API ds_status ds_doe_factor_parse(const char *text, ds_model_kind kind, ds_doe_factor *f, ds_error *err);

/* Check a factor set: 1 <= k <= DS_DOE_MAX_FACTORS, no name twice, no two factors that set the same
 * quantity ("ls" with "ls_rebound", "ratio" with "ls_compression" or "hs_compression", ...) on the same
 * mount qualifier ("front.ls" with "rear.ls" is fine; with "ls" or "front.ls_rebound" it is not).
 * DS_EINVAL names the offending factor ("factors" for k). */
DS_API ds_status ds_doe_factors_check(const ds_doe_factor f[], size_t k, ds_error *err);

/* The vehicle and damper of one run: the factor settings x[i] (physical units) applied to base_vehicle
 * and base_damper. The base damper's rebound/compression ratio per quantity (compression / rebound
 * of ls, hs and knee) is kept by the "both directions" factors. Application order: ls/hs/knee, then
 * ratio, then the per-direction factors. DS_EINVAL when the base damper is a table and a damper factor
 * is given ("damper factors need a linear, asymmetric or knee base damper"), when a high-speed slope is
 * set on a base without a knee and no knee factor is given, or when the result fails
 * ds_damper_knee / ds_vehicle_check. Outputs untouched on failure. */
DS_API ds_status ds_doe_apply(const ds_doe_factor f[], size_t k, const double x[], const ds_vehicle *base_vehicle,
                              const ds_damper *base_damper, ds_vehicle *vehicle, ds_damper *damper,
                              ds_error *err);

/* The same per mount: the vehicle factors on base_vehicle, then at each of the model's mounts j the
 * damper factors whose qualifier selects j (unqualified ones everywhere) applied to base_dampers[j] as
 * ds_doe_apply does, into dampers[j] (n_dampers == the model's mounts). A mount no damper factor
 * selects keeps its base damper (which may then be a table). DS_EINVAL as ds_doe_apply, and for a
 * qualifier the model has no mount for. Outputs untouched on failure. */
DS_API ds_status ds_doe_apply_mounts(const ds_doe_factor f[], size_t k, const double x[],
                                     const ds_vehicle *base_vehicle, const ds_damper base_dampers[],
                                     size_t n_dampers, ds_vehicle *vehicle, ds_damper dampers[], ds_error *err);

/* Design matrix access (pure combinatorics, no allocation). */
DS_API size_t ds_doe_n_runs(size_t k);                       /* 2^k (0 when k > DS_DOE_MAX_FACTORS) */
DS_API size_t ds_doe_n_columns(size_t k);                    /* 2^k - 1 */
DS_API int ds_doe_coded(size_t run, size_t factor);          /* -1 or +1 */
DS_API int ds_doe_sign(size_t run, size_t column);           /* sign of column in run: -1 or +1 */
/* Name of column c ("HS*KP") from the factors' labels; returns the length it needs (snprintf rule). */
DS_API size_t ds_doe_column_name(const ds_doe_factor f[], size_t k, size_t column, char *buf, size_t len);

/* Rounding floor of an effect: |effect| <= DS_DOE_ROUNDING_REL * max_r |y_r| of its response is what
 * summing 2^k values in double precision can produce from responses that do not change at all (runs
 * equal to 15 digits give effects ~1e-15 of them), not physics; simulated responses are accurate to far
 * better than 1e-9 relative, so a real effect is never this small. */
#define DS_DOE_ROUNDING_REL 1e-9

/* What an effect is. */
typedef enum ds_doe_effect_state {
    DS_DOE_EFFECT_SIGNIFICANT = 0, /* above the rounding floor: its sign and size mean something */
    DS_DOE_EFFECT_BELOW_ROUNDING,  /* |effect| <= the rounding floor: "no effect (below rounding)";
                                      normalised 0, ranked after every significant column */
    DS_DOE_EFFECT_UNDEFINED        /* the response is not finite in some run: effect, magnitude and
                                      normalised are NaN, rank = column order */
} ds_doe_effect_state;

/* One column's effect on one response. */
typedef struct ds_doe_effect {
    double effect;     /* mean(y | +1) - mean(y | -1), in the response's unit (NaN when undefined) */
    double magnitude;  /* |effect| */
    double normalised; /* magnitude / largest significant magnitude of this response (1 for the largest;
                          0 below rounding, so all 0 when no effect is significant; NaN when undefined) */
    size_t rank;       /* Pareto rank, 1 = largest magnitude; significant columns first, then those below
                          rounding; ties keep column order */
    ds_doe_effect_state state;
} ds_doe_effect;

/* Effects of every column for k factors from n_runs = 2^k responses y[] in run order; writes
 * out[0..n_columns) in column order. DS_EINVAL for k outside 1..DS_DOE_MAX_FACTORS, DS_EBADLEN when
 * n_runs != 2^k or n_columns != 2^k - 1. A non-finite y in any run makes every column
 * DS_DOE_EFFECT_UNDEFINED; a magnitude at or below DS_DOE_ROUNDING_REL * max |y| is
 * DS_DOE_EFFECT_BELOW_ROUNDING. out untouched on failure. */
DS_API ds_status ds_doe_effects(size_t k, const double y[], size_t n_runs, ds_doe_effect out[], size_t n_columns,
                                ds_error *err);

/* Result of a DoE. Allocated by ds_doe_run / ds_doe_simulate; free with ds_doe_result_free. */
typedef struct ds_doe_result {
    size_t k;                               /* factors */
    ds_doe_factor factors[DS_DOE_MAX_FACTORS];
    size_t n_runs;                          /* 2^k factorial runs */
    size_t n_columns;                       /* 2^k - 1 */
    size_t n_responses;
    ds_metric *responses;                   /* n_responses metrics (ds_doe_simulate); NULL for ds_doe_run */
    double *settings;                       /* n_runs * k physical settings, run-major: settings[r k + i] */
    double *values;                         /* n_runs * n_responses, run-major: values[r n_responses + j] */
    ds_doe_effect *effects;                 /* n_responses * n_columns, response-major:
                                               effects[j n_columns + c] */
    int has_center;                         /* 1 if the centre point was run */
    double center_settings[DS_DOE_MAX_FACTORS]; /* middle levels */
    double *center_values;                  /* n_responses (NULL without centre point) */
    double *curvature;                      /* n_responses: centre minus factorial mean (NULL without) */
    size_t *undefined_run;                  /* n_responses: first factorial run (0-based) whose value is not
                                               finite, n_runs when every run defines it */
    char (*undefined_reason)[64];           /* n_responses: why, e.g. "did not settle" ("" when defined;
                                               ds_doe_simulate, from ds_metric_undefined_reason) */
    unsigned threads_used;                  /* worker threads that ran (after the memory budget) */
    /* ds_doe_simulate only (NULL / 0 for ds_doe_run): */
    double *durations;                      /* n_runs (+1 centre, last): recorded time of each run [s] */
    double *ring_out;                       /* n_runs (+1): ds_metrics_sweep_duration of each run [s] (NaN
                                               when the road is not a sweep); a sweep run whose duration
                                               is below it has not rung out */
    double run_bytes;                       /* largest run's recorded channels [bytes] */
} ds_doe_result;

DS_API void ds_doe_result_free(ds_doe_result *r);

/* Progress report: done of total runs finished. Called from worker threads, one call at a time. */
typedef void (*ds_doe_progress_fn)(void *user, size_t done, size_t total);

/* Memory budget of the runs recorded at once (ds_doe_simulate): the simulator's own cap for one run
 * (400e6 doubles of recorded channels, sim.c), so a DoE never holds more than one maximal run does. */
#define DS_DOE_MEMORY_BUDGET 3.2e9 /* [bytes] */

typedef struct ds_doe_options {
    int center;                  /* 1: add the centre-point run */
    unsigned threads;            /* worker threads; 0 = every online core; never more than the runs */
    ds_doe_progress_fn progress; /* NULL for none */
    void *progress_user;
    double memory_budget;        /* ds_doe_simulate: bytes of recorded channels all concurrent runs may
                                    hold; 0 = DS_DOE_MEMORY_BUDGET. threads are reduced to fit. */
    int (*cancel)(void *user);   /* NULL for none: asked before each run (from worker threads, at once);
                                    non-zero stops the DoE: DS_ECANCELLED, no result (batch.h) */
    void *cancel_user;
} ds_doe_options;

/* center 0, threads 0, no progress, memory_budget 0 (DS_DOE_MEMORY_BUDGET), no cancel. */
DS_API void ds_doe_options_default(ds_doe_options *opt);

/* Response callback of ds_doe_run: write the n_responses values of the run with physical settings x[k]
 * and coded levels coded[k] (0 at the centre point) into y[]. run is the run index (n_runs for the
 * centre point). Called concurrently from several threads with distinct runs: it must not share
 * mutable state. Returns 0 on success; non-zero stops the DoE (fill err with the reason). */
typedef int (*ds_doe_response_fn)(void *user, size_t run, const double x[], const double coded[], size_t k,
                                  double y[], size_t n_responses, ds_error *err);

/* Run the design for factors f[0..k) with fn computing n_responses >= 1 responses per run, then the
 * effects of every response. Each run writes only its own slot, and the effects are computed after all
 * runs in run order, so the result is bit-identical whatever opt->threads is. opt may be NULL
 * (defaults). Statuses: those of ds_doe_factors_check, DS_EINVAL (n_responses 0, fn NULL),
 * DS_ENOMEM, and the status fn put into its err (DS_ENUMERIC if it returned non-zero without one;
 * the failing run with the lowest index is reported), DS_ECANCELLED (opt->cancel). *out is NULL on
 * failure. */
DS_API ds_status ds_doe_run(const ds_doe_factor f[], size_t k, size_t n_responses, ds_doe_response_fn fn,
                            void *user, const ds_doe_options *opt, ds_doe_result **out, ds_error *err);

/* The DoE of a vehicle and damper on one load case: each run applies the settings with ds_doe_apply
 * (the damper at every mount), simulates road with sim and evaluates responses (ds_metrics_evaluate).
 * A sweep with sim->duration == DS_METRICS_DURATION_AUTO records each run for its own
 * ds_metrics_sweep_duration (the sweep plus 30 time constants of that run's slowest mode), as
 * `dampspec sweep` does; r->durations and r->ring_out say what each run recorded and needed.
 * Before any simulation: every run's parameters are validated (levels low and high of each factor, and
 * the centre), and each run's recorded channels (samples x channels x 8 bytes) are sized: the thread
 * count is lowered so threads x the largest run fits opt->memory_budget (r->threads_used), and
 * DS_ETOOBIG naming "duration" (the run, its duration and size) when one run alone does not fit.
 * Statuses: those of ds_doe_run, ds_doe_apply and ds_metrics_evaluate, and DS_ETOOBIG. */
DS_API ds_status ds_doe_simulate(const ds_doe_factor f[], size_t k, const ds_vehicle *base_vehicle,
                                 const ds_damper *base_damper, const ds_road *road, const ds_sim_options *sim,
                                 const ds_metric responses[], size_t n_responses, const ds_doe_options *opt,
                                 ds_doe_result **out, ds_error *err);

/* The same with a base damper per mount (base_dampers[j] at mount j of the base vehicle's model,
 * n_dampers of them) and mount-qualified factors applied with ds_doe_apply_mounts. */
DS_API ds_status ds_doe_simulate_mounts(const ds_doe_factor f[], size_t k, const ds_vehicle *base_vehicle,
                                        const ds_damper base_dampers[], size_t n_dampers, const ds_road *road,
                                        const ds_sim_options *sim, const ds_metric responses[], size_t n_responses,
                                        const ds_doe_options *opt, ds_doe_result **out, ds_error *err);

/* The sign of column c's effect on response j in words, e.g. "raising HS lowers wheel displacement
 * time RMS in 8-15 Hz"; interactions read "the HS*KP interaction raises ..."; an effect of exactly 0
 * "HS has no effect on ...", one below rounding "HS has no effect on ... (below rounding)"; an undefined response
 * "undefined: body settling time is not defined in run 1 (did not settle)" (runs counted from 1, the
 * reason from r->undefined_reason when there is one). Needs r->responses (else the response is called
 * "response j"). Returns the length it needs (snprintf rule). */
DS_API size_t ds_doe_sign_text(const ds_doe_result *r, size_t response, size_t column, char *buf, size_t len);

/* Column indices of response j in Pareto order (rank 1 first): order[0..n_columns). DS_EBADLEN when
 * n != r->n_columns, DS_EINVAL for j out of range. */
DS_API ds_status ds_doe_pareto_order(const ds_doe_result *r, size_t response, size_t order[], size_t n,
                                     ds_error *err);

/* ---- screening (doe_screen.c) ---- */

/* Lenth's pseudo standard error of m effects of an unreplicated factorial (R. V. Lenth, "Quick and easy
 * analysis of unreplicated factorials", Technometrics 31, 1989): s0 = 1.5 median |c_j|,
 * PSE = 1.5 median { |c_j| : |c_j| < 2.5 s0 } (0 when nothing is left, i.e. s0 = 0), on df = m / 3 degrees
 * of freedom. An effect beyond the margin of error ME = t(0.975; df) PSE stands out of the noise at the
 * 5 % level on its own; beyond the simultaneous margin SME = t(gamma; df) PSE, gamma = (1 + 0.95^(1/m)) / 2,
 * when all m are judged together. Units: those of the effects. */
#define DS_DOE_LENTH_MAX 1023 /* 2^DS_DOE_MAX_FACTORS - 1 columns at most */
typedef struct ds_doe_lenth {
    double pse;         /* pseudo standard error */
    double df;          /* m / 3 */
    double t_me, t_sme; /* the Student t quantiles */
    double me, sme;     /* t_me pse, t_sme pse */
} ds_doe_lenth;

/* DS_EINVAL for m outside 3..DS_DOE_LENTH_MAX or a non-finite effect; *out untouched on failure. */
DS_API ds_status ds_doe_lenth_compute(const double effects[], size_t m, ds_doe_lenth *out, ds_error *err);

/* 1 when the runs never exercised factor i: every pair of factorial runs that differ only in factor i
 * gives the same value of every finite response (to DS_DOE_ROUNDING_REL of that response's largest
 * |y|) while another factor does change one, e.g. a knee velocity the damper reaches at neither level (its
 * slope above the knee is then not exercised either). 0 otherwise: when no factor changes any response
 * (the responses are inert, e.g. a static final value), when no response is finite in every run, or for a
 * bad index. */
DS_API int ds_doe_factor_unexercised(const ds_doe_result *r, size_t factor);

#ifdef __cplusplus
}
#endif
#endif
