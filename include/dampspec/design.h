/* design.h: from the responses an engineer wants to the damper curve and the specification a supplier
 * can build: free variables (the DoE's factor names) inside a box, targets METRIC OP VALUE on exact
 * simulations and modes, an objective (minimise, maximise, a Pareto front of two metrics, or none: drive
 * every `=` target to its value), searched with NLopt (a Sobol start set over the box, then COBYLA from
 * the best starts), the tolerance band at the spec velocities (the widest box of force scales per
 * direction whose corner curves, simulated exactly, meet every target) and the robust nominal inside it.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_DESIGN_H
#define DAMPSPEC_DESIGN_H

#include <stddef.h>

#include <dampspec/batch.h>
#include <dampspec/damper.h>
#include <dampspec/doe.h>
#include <dampspec/export.h>
#include <dampspec/metrics.h>
#include <dampspec/model.h>
#include <dampspec/modes.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_DESIGN_MAX_FREE 10     /* free variables */
#define DS_DESIGN_MAX_LOADS 8     /* load cases */
#define DS_DESIGN_MAX_TARGETS 32  /* targets */
#define DS_DESIGN_MAX_SPEC 32     /* spec velocities */
#define DS_DESIGN_MAX_PARETO 64   /* Pareto points */
#define DS_DESIGN_NAME_MAX 64     /* load-case names */
#define DS_DESIGN_EQ_TOL_DEFAULT 0.005 /* relative tolerance of an `=` target without "+- X%" */
/* With no objective, the search drives each `=` target to its value; it stops when every relative
 * residual is at or below this (or the budget is spent); the residual is reported either way. */
#define DS_DESIGN_EQ_DRIVE_REL 1e-7

/* What a design metric is (the grammar, metric.h, makes these from text). */
typedef enum ds_design_metric_kind {
    DS_DMETRIC_RUN,   /* a run metric (metrics.h) of load case `load`: step, band, record metrics */
    DS_DMETRIC_MODAL, /* a modal quantity of the car with the dampers linearised at v = 0 (modes.h):
                         mode label + key zeta | f_n | omega_n */
    DS_DMETRIC_EQUIV, /* effective zeta of the quasi-linear response under load case `load` (a sweep):
                         mode body | wheel_hop, key zeta_eq: ds_equiv_zeta_compute (equiv.h), the pole
                         pair of the car linearised with the harmonic c_eq at the self-consistent damper
                         velocity of the resonance's peak */
    DS_DMETRIC_RIDE   /* reserved for the random-road ride metrics (LOAD.ride.aw, LOAD.tyre.dlc):
                         the grammar's extension point; not evaluated yet */
} ds_design_metric_kind;

/* A metric of a design: a plain value. */
typedef struct ds_design_metric {
    ds_design_metric_kind kind;
    char name[128];  /* canonical text: "step.body.overshoot_pct", "body.zeta", "sweep.body.zeta_eq" */
    char unit[16];   /* "%", "m", "Hz", "" ... */
    size_t load;     /* load-case index (RUN, EQUIV, RIDE) */
    ds_metric run;   /* RUN: the parsed run metric for that load case's road */
    char mode[32];   /* MODAL, EQUIV: mode label ("body", "wheel_hop", "bounce", ...) */
    char key[16];    /* MODAL: "zeta", "f_n", "omega_n"; EQUIV: "zeta_eq" */
} ds_design_metric;

typedef enum ds_design_op { DS_DESIGN_LE, DS_DESIGN_GE, DS_DESIGN_EQ } ds_design_op;

/* "<=", ">=", "=". */
DS_API const char *ds_design_op_text(ds_design_op op);

typedef struct ds_design_target {
    ds_design_metric metric;
    ds_design_op op;
    double value;   /* in the metric's unit */
    double tol_rel; /* `=` only: relative tolerance of feasibility (DS_DESIGN_EQ_TOL_DEFAULT), > 0 */
    int tol_given;  /* `=` only: 1 when the text gave "+- X%"; an `=` without one that no design in the box
                       meets makes ds_design_run fail with DS_EINVAL naming it (with one: DS_EUNREACHABLE) */
} ds_design_target;

/* A load case of a design: a plain value (a profile road's arrays are borrowed). */
typedef struct ds_design_load {
    char name[DS_DESIGN_NAME_MAX]; /* [A-Za-z0-9_-]+ */
    ds_road road;
    ds_sim_options sim;            /* duration DS_METRICS_DURATION_AUTO for a sweep: each run records its
                                      own ring-out (ds_metrics_sweep_duration) */
} ds_design_load;

typedef enum ds_design_goal {
    DS_DESIGN_FEASIBLE, /* no objective: meet the targets, driving every `=` to its value */
    DS_DESIGN_MINIMIZE,
    DS_DESIGN_MAXIMIZE,
    DS_DESIGN_PARETO    /* minimise objective[0] and objective[1]: epsilon-constraint front */
} ds_design_goal;

/* The problem: a plain value the caller fills (ds_design_problem_init, then the fields). */
typedef struct ds_design_problem {
    ds_vehicle vehicle;                         /* base vehicle */
    ds_damper base;                             /* base damper (at every mount); linear, asymmetric or knee */
    ds_doe_factor free[DS_DESIGN_MAX_FREE];     /* free variables (ds_design_free_parse), low < high */
    size_t n_free;
    ds_design_load loads[DS_DESIGN_MAX_LOADS];
    size_t n_loads;
    ds_design_target targets[DS_DESIGN_MAX_TARGETS];
    size_t n_targets;
    ds_design_goal goal;
    ds_design_metric objective[2];              /* [0] for MINIMIZE / MAXIMIZE, both for PARETO */
    size_t pareto_points;                       /* PARETO: points on the front, 2..DS_DESIGN_MAX_PARETO */
    double spec_velocities[DS_DESIGN_MAX_SPEC]; /* [m/s], > 0, increasing */
    size_t n_spec;
    unsigned long seed;                         /* start-set scramble; same seed, same result */
    size_t budget;                              /* evaluations of the search (each is every load case) */
    unsigned threads;                           /* 0 = every online core; results do not depend on it */
    int band;                                   /* 1: compute the spec band (default) */
    /* Optional watch of ds_design_run (NULL for none): progress(watch_user, done, total) after each exact
     * evaluation, one call at a time, done increasing by 1 of total = the budget plus the band's
     * evaluations so far (the band's count is known only as it goes); cancel(watch_user) is asked before
     * each evaluation from any of the search's threads: non-zero stops the run, which returns
     * DS_ECANCELLED and allocates nothing. Neither changes the result of a run that is not cancelled. */
    ds_batch_progress_fn progress;
    ds_batch_cancel_fn cancel;
    void *watch_user;
} ds_design_problem;

/* Defaults: thesis quarter2 car, linear 2113.62 N s/m base, no free variables, loads or targets,
 * goal FEASIBLE, 10 Pareto points, spec velocities 0.05 0.1 0.2 0.3 0.5 1.0 m/s, seed 1, budget 600,
 * threads 0, band 1. */
DS_API void ds_design_problem_init(ds_design_problem *p);

/* Parse a free variable "NAME=LO:HI" for model kind: the DoE's factor names (ds_doe_factor_parse) and
 * "cs" (the linear slope, both directions: the DoE's "ls" on a base without a knee). Errors as
 * ds_doe_factor_parse (DS_EINVAL for an unknown name, listing the accepted ones, or LO >= HI). */
DS_API ds_status ds_design_free_parse(const char *text, ds_model_kind kind, ds_doe_factor *f, ds_error *err);

/* One evaluated design point. */
typedef struct ds_design_point {
    double x[DS_DESIGN_MAX_FREE];          /* free variables [their units] */
    ds_vehicle vehicle;                    /* the base with the vehicle variables set */
    ds_damper damper;                      /* the curve */
    double target_value[DS_DESIGN_MAX_TARGETS]; /* achieved value of each target's metric (NaN: undefined) */
    double objective_value[2];             /* objective metric(s) (NaN when there is none) */
    double margin[DS_DESIGN_MAX_TARGETS];  /* in the metric's unit, >= 0 inside: LE value - achieved,
                                              GE achieved - value, EQ tol_rel |value| - |achieved - value| */
    double violation;                      /* sum of the targets' normalised violations, 0 when all hold */
    int feasible;                          /* 1 when every target holds */
} ds_design_point;

/* The spec row at one velocity. */
typedef struct ds_design_spec_row {
    double velocity;                     /* [m/s] > 0 */
    int is_knee;                         /* 1: a knee of the curve added to the spec velocities */
    double rebound, rebound_min, rebound_max;             /* force at +velocity and its band [N] */
    double compression, compression_min, compression_max; /* force at -velocity (negative) and band [N] */
} ds_design_spec_row;

typedef struct ds_design_result {
    ds_status status;            /* DS_OK, or DS_EUNREACHABLE when no feasible design was found */
    ds_design_point best;        /* the design: the robust nominal inside the band (with the band), else the
                                    search's optimum (or the closest design when infeasible); every number
                                    in it from its own exact simulation */
    ds_design_point optimum;     /* the search's optimum (the best point found), exactly evaluated */
    double nominal_scale[2];     /* the nominal's rebound [0] and compression [1] forces over the optimum's
                                    (1, 1 when the nominal is the optimum) */
    double objective_loss;       /* the nominal's relative objective loss against the optimum (<=
                                    DS_DESIGN_ROBUST_LOSS; Pareto: the larger of the two; NaN without an
                                    objective) */
    int binding[DS_DESIGN_MAX_TARGETS]; /* 1: the target is active at the optimum (its margin within
                                           DS_DESIGN_BINDING_REL of its scale; every `=` target) */
    /* infeasible: conflict[i * n_targets + j] = 1 when no sampled or refined design met both i and j
       though each alone was met by some; alone_unmet[i] = 1 when no design met target i even alone */
    unsigned char conflict[DS_DESIGN_MAX_TARGETS * DS_DESIGN_MAX_TARGETS];
    unsigned char alone_unmet[DS_DESIGN_MAX_TARGETS];
    double eq_residual;          /* FEASIBLE goal: largest relative residual |achieved - value|/|value| of the
                                    `=` targets (NaN without `=` targets) */
    size_t n_pareto;
    ds_design_point pareto[DS_DESIGN_MAX_PARETO]; /* PARETO: front points, objective[0] increasing */
    size_t n_spec;
    ds_design_spec_row spec[DS_DESIGN_MAX_SPEC + 4]; /* spec velocities and the curve's knees, increasing */
    double band[4];              /* relative widths of the band [-] (0.05 = 5 %) in force magnitude about the
                                    nominal, indexed by DS_DESIGN_BAND_*: how much softer and harder each
                                    direction may be (possibly asymmetric) */
    int band_limit[4];           /* what stops each side: the index of the target that a wider side breaks,
                                    DS_DESIGN_LIMIT_CAP (the search's cap) or DS_DESIGN_LIMIT_UNKNOWN (a
                                    corner could not be evaluated) */
    int band_limited;            /* 1 when a target limits the band (else the search's cap, 50 %) */
    ds_design_point corner[4];   /* the band's corner curves (rebound min|max x compression min|max,
                                    as tables through the spec rows), each simulated exactly */
    int corners_ok;              /* 1 when every corner meets every target */
    size_t evaluations;          /* exact evaluations (every load case each), search and band */
    size_t band_evaluations;     /* of which for the band */
    double wall_s;               /* wall time [s] */
    char algorithm[96];          /* "sobol(N) + LN_COBYLA x S" */
    unsigned threads_used;
} ds_design_result;

/* A target is binding when |margin| <= DS_DESIGN_BINDING_REL * max(|value|, scale). */
#define DS_DESIGN_BINDING_REL 1e-3
enum { DS_DESIGN_BAND_REBOUND_SOFT, DS_DESIGN_BAND_REBOUND_HARD, DS_DESIGN_BAND_COMPRESSION_SOFT,
       DS_DESIGN_BAND_COMPRESSION_HARD };
/* The band search's cap on each relative width (from the optimum). */
#define DS_DESIGN_BAND_MAX 0.5
#define DS_DESIGN_LIMIT_CAP -1     /* band_limit: the side reached DS_DESIGN_BAND_MAX */
#define DS_DESIGN_LIMIT_UNKNOWN -2 /* band_limit: a corner beyond the side could not be evaluated */
/* The robust nominal: the optimum's forces scaled per direction towards the centre of the band, as far
 * as costs at most this relative loss of the objective (no objective: to the centre; `=` targets and no
 * objective: the nominal stays at the optimum). */
#define DS_DESIGN_ROBUST_LOSS 0.01
/* ... and no further than this relative change of either direction's forces from the optimum's. */
#define DS_DESIGN_NOMINAL_SHIFT 0.1

/* Evaluate the design at free-variable values x[0..n_free) exactly: apply (ds_doe_apply), simulate every
 * load case with its run metrics, compute the modal and equivalent metrics; fills *out.
 * DS_EINVAL when the point cannot be built (ds_doe_apply, ds_model_build), statuses of
 * ds_metrics_evaluate. */
DS_API ds_status ds_design_evaluate(const ds_design_problem *p, const double x[], ds_design_point *out,
                                    ds_error *err);

/* Evaluate a given curve (the vehicle as in p with x applied for vehicle variables, or p->vehicle when
 * x is NULL) against the targets and objectives: used for the band's corners and by tests. */
DS_API ds_status ds_design_evaluate_damper(const ds_design_problem *p, const double x[], const ds_damper *d,
                                           ds_design_point *out, ds_error *err);

/* Check a problem: 1..DS_DESIGN_MAX_FREE free variables (ds_doe_factors_check), a base damper the
 * factors can act on, load cases with valid distinct names, each metric's load index in range, at
 * least one target or an objective, `=` tolerances > 0, spec velocities > 0 increasing, pareto_points
 * 2..DS_DESIGN_MAX_PARETO, budget >= 10. DS_EINVAL names the field. */
DS_API ds_status ds_design_check(const ds_design_problem *p, ds_error *err);

/* Run the design: check, search, verify, band. *out allocated (free with free()); on DS_OK,
 * (*out)->status is DS_OK or DS_EUNREACHABLE (the targets cannot all be met: the closest design, each
 * target's violation and the conflicts are filled). A failing evaluation of a search point counts as
 * infeasible; a failing evaluation of the final design or the base is returned as its status.
 * Deterministic for a seed and independent of p->threads. *out NULL on failure; DS_ECANCELLED when
 * p->cancel stopped it. */
DS_API ds_status ds_design_run(const ds_design_problem *p, ds_design_result **out, ds_error *err);

/* The table curve through the spec rows (signed: -v compression, 0, +v rebound) with the rebound forces
 * from column rc and the compression forces from column cc: 0 nominal, 1 min, 2 max. */
DS_API ds_status ds_design_spec_table(const ds_design_spec_row rows[], size_t n, int rc, int cc, ds_damper *d,
                                      ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
