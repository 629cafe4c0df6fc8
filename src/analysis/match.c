/* match.c: response matching (thesis 3.1, 3.3.1, 4.1; see include/dampspec/match.h). 1dof: the closed
 * form k' = k r, c' = c r (eq. 4.1); 2dof: two real equations Re, Im of p'(k', c') - p = 0 for the body
 * pole pair, solved by gsl_multiroot_fsolver_hybrids in log-gains from the 1dof answer; non-linear
 * curves are scaled by the low-speed gain c_LS'/c_LS (eq. 3.9) with ds_damper_scale.
 * SPDX-License-Identifier: MIT */
#include <dampspec/match.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_vector.h>

#define DEFAULT_EPSREL 1e-12 /* well inside the 1e-10 the issue asks, above eigen-solver rounding */
#define DEFAULT_MAX_ITER 100 /* hybrids converges in a handful of steps from the 1dof guess */
#define MAX_EPSREL 1e-3      /* looser than this is not a match */
/* Search box of the closest-reachable search: gains within 1e-12..1e12 of the 1dof guess. */
#define LOG_GAIN_LIMIT 27.631021115928547
#define SIMPLEX_MAX_ITER 4000  /* Nelder-Mead steps for the closest reachable pole (2 unknowns) */
#define SIMPLEX_SIZE_TOL 1e-12 /* simplex size (in log-gain) at which the closest point is taken as found */
/* A closest point this near the target means hybrids merely started badly: polish it with hybrids. */
#define POLISH_THRESHOLD 1e-6
#define TWO_PI 6.283185307179586
/* The eigen-solver's rounding in the body pole p: a perturbation of eps ||A|| in the state matrix, whose
 * norm is about its stiffest entry w^2 = max K_ii / M_ii (k_t / m_u), moves the slow pole by about
 * eps w^2 / (2 |p|), relative eps (w / |p|)^2 / 2. Stiff tyres (k_t 1e8..1e9 N/m, wheel hop
 * 250-800 Hz) put that floor at 1e-11..1e-10, above the default epsrel 1e-12, and the residual cannot go
 * below it however close (k, c) are: the stopping test takes the larger of epsrel and this floor times
 * a margin. Where hybrids stalls, the residual sits at 0.1-2.7 times eps (w / |p|)^2 / 2 (k_t 1e8
 * to 1e10 N/m on the reference car); at the default k_t the floor (4e-13) stays below epsrel 1e-12. */
#define NOISE_MARGIN 16.0

void ds_match_options_default(ds_match_options *opt)
{
    opt->method = DS_MATCH_2DOF;
    opt->epsrel = DEFAULT_EPSREL;
    opt->mode = NULL;
    opt->max_iter = DEFAULT_MAX_ITER;
}

const char *ds_match_method_name(ds_match_method method)
{
    return method == DS_MATCH_1DOF ? "1dof" : "2dof";
}

ds_status ds_match_method_parse(const char *text, ds_match_method *method, ds_error *err)
{
    if (text != NULL && strcmp(text, "1dof") == 0) {
        *method = DS_MATCH_1DOF;
        return DS_OK;
    }
    if (text != NULL && strcmp(text, "2dof") == 0) {
        *method = DS_MATCH_2DOF;
        return DS_OK;
    }
    return ds_error_set(err, DS_EINVAL, "method", NAN, "method '%s': accepted 1dof, 2dof",
                        text != NULL ? text : "(null)");
}

static int is_quarter(ds_model_kind kind)
{
    return kind == DS_MODEL_QUARTER1 || kind == DS_MODEL_QUARTER2;
}

const char *ds_match_mass_name(ds_model_kind kind)
{
    return is_quarter(kind) ? "ms" : "m";
}

const char *ds_match_body_label(ds_model_kind kind)
{
    return is_quarter(kind) ? "body" : "bounce";
}

static const char *wheel_label(ds_model_kind kind)
{
    switch (kind) {
    case DS_MODEL_QUARTER2:
        return "wheel_hop";
    case DS_MODEL_HALF_ROLL:
        return "hop";
    case DS_MODEL_HALF_PITCH:
    case DS_MODEL_FULL:
        return "front_hop";
    default:
        return NULL;
    }
}

static double sprung_mass(const ds_vehicle *v)
{
    return is_quarter(v->kind) ? v->m_s : v->m;
}

/* The spring rate that stands for all suspension springs (half-pitch: the front one). */
static double spring_rate(const ds_vehicle *v)
{
    switch (v->kind) {
    case DS_MODEL_HALF_ROLL:
        return v->k;
    case DS_MODEL_HALF_PITCH:
        return v->k_1;
    case DS_MODEL_FULL:
        return v->k_front;
    default:
        return v->k_s;
    }
}

/* Every suspension spring of car = the reference's times gain (the anti-roll bar is left alone: it acts
 * on roll only, and matching keeps bounce). */
static void set_springs(ds_vehicle *car, const ds_vehicle *ref, double gain)
{
    switch (car->kind) {
    case DS_MODEL_HALF_ROLL:
        car->k = ref->k * gain;
        break;
    case DS_MODEL_HALF_PITCH:
        car->k_1 = ref->k_1 * gain;
        car->k_2 = ref->k_2 * gain;
        break;
    case DS_MODEL_FULL:
        /* every corner's spring alike, per-corner overrides included (0 stays "the axle's") */
        car->k_front = ref->k_front * gain;
        car->k_rear = ref->k_rear * gain;
        for (size_t c = 0; c < 4; c++) {
            car->k_corner[c] = ref->k_corner[c] * gain;
        }
        break;
    default:
        car->k_s = ref->k_s * gain;
        break;
    }
}

ds_status ds_match_scale_mass(const ds_vehicle *ref, double ratio, ds_vehicle *out, ds_error *err)
{
    if (!(ratio > 0.0) || !isfinite(ratio)) {
        return ds_error_set(err, DS_EINVAL, "mass_ratio", ratio,
                            "mass ratio = %g: must be a finite number > 0 (new sprung mass / reference)", ratio);
    }
    ds_vehicle v = *ref;
    if (is_quarter(v.kind)) {
        v.m_s *= ratio;
    } else {
        /* Same geometry and radius of gyration: the body inertia scales with the mass. */
        v.m *= ratio;
        v.i_x *= ratio;
        v.i_y *= ratio;
    }
    *out = v;
    return DS_OK;
}

/* Modes of car with linear damping c at every mount. */
static ds_status car_modes(const ds_vehicle *car, double c, ds_modes *modes, ds_error *err)
{
    ds_model model;
    ds_status st = ds_model_build(&model, car, err);
    if (st != DS_OK) {
        return st;
    }
    double c_mount[DS_MAX_MOUNTS];
    for (size_t j = DS_MAX_MOUNTS; j-- > 0;) {
        c_mount[j] = c;
    }
    return ds_modes_compute_linear(&model, c_mount, modes, err);
}

/* The body pole among modes: the oscillatory mode labelled `label`; failing that (the labelling moved
 * during a solver excursion) the oscillatory pole nearest the target; failing that the nearest pole. */
static const ds_mode *pick_body(const ds_modes *modes, const char *label, double tre, double tim)
{
    for (size_t i = 0; i < modes->n; i++) {
        if (modes->mode[i].oscillatory && strcmp(modes->mode[i].label, label) == 0) {
            return &modes->mode[i];
        }
    }
    const ds_mode *best = NULL;
    double best_d = INFINITY;
    for (int pass = 0; pass < 2 && best == NULL; pass++) {
        for (size_t i = 0; i < modes->n; i++) {
            const ds_mode *m = &modes->mode[i];
            if (pass == 0 && !m->oscillatory) {
                continue;
            }
            double d = hypot(m->re - tre, m->im - tim);
            if (d < best_d) {
                best_d = d;
                best = m;
            }
        }
    }
    return best;
}

/* The reference's body mode: its label, else the slowest oscillatory mode (a heavily damped quarter car
 * whose remaining pair is the two masses moving together). NULL when nothing oscillates. */
/* The label the body mode takes when the dampers are so stiff that the car moves as one on its tyres. */
static const char *locked_label(const char *label)
{
    if (strcmp(label, "body") == 0) {
        return "body_and_wheel_on_tyre";
    }
    return strcmp(label, "bounce") == 0 ? "bounce_on_tyres" : NULL;
}

/* The body (bounce) pole pair: by its label, else its locked-on-tyres twin, else the slowest oscillating
 * mode. */
static const ds_mode *reference_body(const ds_modes *modes, const char *label)
{
    const char *wanted[2] = {label, locked_label(label)};
    for (size_t k = 0; k < 2 && wanted[k] != NULL; k++) {
        for (size_t i = 0; i < modes->n; i++) {
            if (modes->mode[i].oscillatory && strcmp(modes->mode[i].label, wanted[k]) == 0) {
                return &modes->mode[i];
            }
        }
    }
    for (size_t i = 0; i < modes->n; i++) {
        if (modes->mode[i].oscillatory) {
            return &modes->mode[i];
        }
    }
    return NULL;
}

/* The root-finding problem: unknowns x = (ln(spring gain / r), ln(c / (r c_ref))), so both stay positive
 * and the 1dof rule is x = 0; residual f = (p'(x) - p) / |p|, real and imaginary part. */
typedef struct match_problem {
    ds_vehicle car;        /* the new car; springs rewritten at each evaluation */
    const ds_vehicle *ref; /* reference springs */
    double ratio;          /* sprung mass ratio r */
    double c0;             /* 1dof damping r c_ref [N s/m] */
    const char *label;     /* body label */
    double tre, tim, tmag; /* target pole and |p| */
    ds_status status;      /* failure inside an evaluation */
    int out_of_memory;     /* an evaluation ran out of memory: the search must stop, not wander */
    ds_error err;
} match_problem;

static ds_status evaluate(match_problem *pb, double a, double b, double f[2], double *re, double *im)
{
    ds_modes modes;
    set_springs(&pb->car, pb->ref, pb->ratio * exp(a));
    ds_status st = car_modes(&pb->car, pb->c0 * exp(b), &modes, &pb->err);
    if (st != DS_OK) {
        pb->status = st;
        pb->out_of_memory |= st == DS_ENOMEM;
        return st;
    }
    const ds_mode *m = pick_body(&modes, pb->label, pb->tre, pb->tim);
    if (m == NULL) {
        pb->status = ds_error_set(&pb->err, DS_ENUMERIC, NULL, NAN, "no pole found while matching");
        return pb->status;
    }
    f[0] = (m->re - pb->tre) / pb->tmag;
    f[1] = (m->im - pb->tim) / pb->tmag;
    if (re != NULL) {
        *re = m->re;
        *im = m->im;
    }
    return DS_OK;
}

static int residual_fn(const gsl_vector *x, void *params, gsl_vector *f)
{
    match_problem *pb = params;
    double a = gsl_vector_get(x, 0), b = gsl_vector_get(x, 1);
    double r[2];
    if (!isfinite(a) || !isfinite(b) || fabs(a) > LOG_GAIN_LIMIT || fabs(b) > LOG_GAIN_LIMIT) {
        return GSL_EDOM;
    }
    if (evaluate(pb, a, b, r, NULL, NULL) != DS_OK) {
        return GSL_EBADFUNC;
    }
    gsl_vector_set(f, 0, r[0]);
    gsl_vector_set(f, 1, r[1]);
    return GSL_SUCCESS;
}

/* Half the squared residual; outside the search box a large constant so the simplex turns back. */
static double objective_fn(const gsl_vector *x, void *params)
{
    match_problem *pb = params;
    double a = gsl_vector_get(x, 0), b = gsl_vector_get(x, 1);
    double r[2];
    if (!isfinite(a) || !isfinite(b) || fabs(a) > LOG_GAIN_LIMIT || fabs(b) > LOG_GAIN_LIMIT) {
        return 1e300;
    }
    if (evaluate(pb, a, b, r, NULL, NULL) != DS_OK) {
        return 1e300;
    }
    return 0.5 * (r[0] * r[0] + r[1] * r[1]);
}

/* The tolerance the residual can reach at x: epsrel, or the eigen-solver's rounding floor of the car at
 * x when that is larger (NOISE_MARGIN). The state matrix's scale is its stiffness block, max K_ii / M_ii
 * (k_t / m_u for a stiff tyre) [1/s^2]. */
static double attainable(match_problem *pb, const double x[2], double epsrel)
{
    ds_model model;
    set_springs(&pb->car, pb->ref, pb->ratio * exp(x[0]));
    if (ds_model_build(&model, &pb->car, NULL) != DS_OK) {
        return epsrel;
    }
    double w2 = 0.0;
    for (size_t i = 0; i < model.dof; i++) {
        if (model.M[i][i] > 0.0) {
            w2 = fmax(w2, model.K[i][i] / model.M[i][i]);
        }
    }
    return fmax(epsrel, NOISE_MARGIN * DBL_EPSILON * 0.5 * w2 / (pb->tmag * pb->tmag));
}

/* Hybrids from x; on return x holds the last iterate, *iter the iterations, *res the residual norm.
 * Converged when the residual is within attainable(epsrel). Returns 1 converged, 0 not (stalled, left
 * the box, or out of iterations), -1 out of memory. */
static int solve_hybrids(match_problem *pb, double x[2], size_t max_iter, double epsrel, size_t *iter, double *res)
{
    gsl_multiroot_function fn = {residual_fn, 2, pb};
    gsl_multiroot_fsolver *s = gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, 2);
    gsl_vector *x0 = gsl_vector_alloc(2);
    if (s == NULL || x0 == NULL) {
        gsl_multiroot_fsolver_free(s);
        gsl_vector_free(x0);
        return -1;
    }
    gsl_vector_set(x0, 0, x[0]);
    gsl_vector_set(x0, 1, x[1]);
    int converged = 0;
    *res = INFINITY;
    int gs = gsl_multiroot_fsolver_set(s, &fn, x0);
    if (gs == GSL_SUCCESS) {
        size_t it = 0;
        for (;;) {
            const gsl_vector *f = gsl_multiroot_fsolver_f(s);
            *res = hypot(gsl_vector_get(f, 0), gsl_vector_get(f, 1));
            const gsl_vector *xr = gsl_multiroot_fsolver_root(s);
            x[0] = gsl_vector_get(xr, 0);
            x[1] = gsl_vector_get(xr, 1);
            if (*res <= epsrel || *res <= attainable(pb, x, epsrel)) {
                converged = 1;
                break;
            }
            if (it >= max_iter || (gs = gsl_multiroot_fsolver_iterate(s)) != GSL_SUCCESS) {
                break;
            }
            it++;
        }
        *iter = it;
    } else {
        *iter = 0;
    }
    gsl_multiroot_fsolver_free(s);
    gsl_vector_free(x0);
    /* GSL's finite-difference Jacobian allocates at every step: its failure is ours to report. */
    if (gs == GSL_ENOMEM || pb->out_of_memory) {
        return -1;
    }
    return converged;
}

/* Nelder-Mead on |f|^2 / 2 from x: the reachable car whose body pole is nearest the target.
 * Returns 0, or -1 out of memory. */
static int closest_reachable(match_problem *pb, double x[2])
{
    gsl_multimin_function fn = {objective_fn, 2, pb};
    gsl_multimin_fminimizer *s = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 2);
    gsl_vector *x0 = gsl_vector_alloc(2), *step = gsl_vector_alloc(2);
    if (s == NULL || x0 == NULL || step == NULL) {
        gsl_multimin_fminimizer_free(s);
        gsl_vector_free(x0);
        gsl_vector_free(step);
        return -1;
    }
    for (size_t i = 2; i-- > 0;) {
        gsl_vector_set(x0, i, x[i]);
        gsl_vector_set(step, i, 0.5);
    }
    if (gsl_multimin_fminimizer_set(s, &fn, x0, step) == GSL_SUCCESS) {
        for (size_t it = 0; it < SIMPLEX_MAX_ITER; it++) {
            if (gsl_multimin_fminimizer_iterate(s) != GSL_SUCCESS) {
                break;
            }
            if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(s), SIMPLEX_SIZE_TOL) == GSL_SUCCESS) {
                break;
            }
        }
        x[0] = gsl_vector_get(s->x, 0);
        x[1] = gsl_vector_get(s->x, 1);
    }
    gsl_multimin_fminimizer_free(s);
    gsl_vector_free(x0);
    gsl_vector_free(step);
    return 0;
}

/* Fill out for the new car with spring gain sg and damping c_new; modes of both cars from their curves. */
static ds_status finish(ds_match_result *out, const ds_vehicle *ref, const ds_damper *damper, const ds_vehicle *target,
                        double ratio, double c_ref, double sg, double c_new, const ds_modes *ref_modes,
                        const ds_mode *ref_body, ds_error *err)
{
    ds_match_result *r = out;
    r->mass_ratio = ratio;
    r->reference = *ref;
    r->reference_damper = *damper;
    r->vehicle = *target;
    set_springs(&r->vehicle, ref, sg);
    r->damper = *damper;
    ds_status st = ds_damper_scale(&r->damper, c_new / c_ref, err);
    if (st != DS_OK) {
        return st;
    }
    r->k_ref = spring_rate(ref);
    r->k_new = spring_rate(&r->vehicle);
    r->c_ref = c_ref;
    r->c_new = ds_damper_linearised(&r->damper);
    r->spring_gain = sg;
    r->gain = c_new / c_ref;
    r->reference_modes = *ref_modes;

    ds_model model;
    st = ds_model_build(&model, &r->vehicle, err);
    if (st != DS_OK) {
        return st;
    }
    ds_damper dampers[DS_MAX_MOUNTS];
    for (size_t j = DS_MAX_MOUNTS; j-- > 0;) {
        dampers[j] = r->damper;
    }
    st = ds_modes_compute(&model, dampers, model.n_mounts, &r->new_modes, err);
    if (st != DS_OK) {
        return st;
    }
    r->body_label = ref_body->label;
    r->target_re = ref_body->re;
    r->target_im = ref_body->im;
    const ds_mode *nb = pick_body(&r->new_modes, ref_body->label, ref_body->re, ref_body->im);
    r->pole_re = nb != NULL ? nb->re : NAN;
    r->pole_im = nb != NULL ? nb->im : NAN;
    r->residual = hypot(r->pole_re - r->target_re, r->pole_im - r->target_im) / hypot(r->target_re, r->target_im);

    /* The wheel mode whose shift is reported: quarter2 has one; a half car's wheel modes are named by
     * their shape (hop, tramp, left_hop, hop_in_phase, ...), so take the slowest oscillating one of the
     * reference car and follow that name into the new car. */
    r->wheel_label = wheel_label(ref->kind);
    if (ref->kind == DS_MODEL_HALF_ROLL || ref->kind == DS_MODEL_HALF_PITCH || ref->kind == DS_MODEL_FULL) {
        for (size_t i = 0; i < ref_modes->n; i++) {
            const ds_mode *md = &ref_modes->mode[i];
            if (md->oscillatory && ds_modes_is_wheel_label(md->label)) {
                r->wheel_label = md->label;
                break;
            }
        }
    }
    r->wheel_domega_n = NAN;
    r->wheel_dzeta = NAN;
    if (r->wheel_label != NULL) {
        const ds_mode *w0 = ds_modes_find(ref_modes, r->wheel_label);
        const ds_mode *w1 = ds_modes_find(&r->new_modes, r->wheel_label);
        if (w0 != NULL && w1 != NULL && w0->oscillatory && w1->oscillatory) {
            r->wheel_domega_n = w1->omega_n - w0->omega_n;
            r->wheel_dzeta = w1->zeta - w0->zeta;
        }
    }
    return DS_OK;
}

ds_status ds_match_compute(const ds_vehicle *ref, const ds_damper *damper, const ds_vehicle *target,
                           const ds_match_options *opt, ds_match_result *out, ds_error *err)
{
    ds_match_options o;
    if (opt == NULL) {
        ds_match_options_default(&o);
    } else {
        o = *opt;
    }
    if (o.method != DS_MATCH_1DOF && o.method != DS_MATCH_2DOF) {
        return ds_error_set(err, DS_EINVAL, "method", (double)o.method, "method = %d: accepted 1dof, 2dof",
                            (int)o.method);
    }
    if (!(o.epsrel > 0.0) || o.epsrel > MAX_EPSREL) {
        return ds_error_set(err, DS_EINVAL, "epsrel", o.epsrel, "epsrel = %g: must be in (0, %g]", o.epsrel,
                            MAX_EPSREL);
    }
    if (o.max_iter < 1) {
        return ds_error_set(err, DS_EINVAL, "max_iter", 0.0, "max_iter = 0: must be >= 1");
    }
    if (target->kind != ref->kind) {
        return ds_error_set(err, DS_EINVAL, "model", NAN, "new car is a %s, reference a %s: must be the same model",
                            ds_model_kind_name(target->kind), ds_model_kind_name(ref->kind));
    }
    ds_status st = ds_vehicle_check(ref, err);
    if (st != DS_OK) {
        return st;
    }
    st = ds_vehicle_check(target, err);
    if (st != DS_OK) {
        return st;
    }
    double c_ref = ds_damper_linearised(damper);
    if (!(c_ref > 0.0) || !isfinite(c_ref)) {
        return ds_error_set(err, DS_EINVAL, "c_s", c_ref,
                            "damping at v = 0 c_s = %g N s/m: matching scales it, so it must be > 0", c_ref);
    }
    double ratio = sprung_mass(target) / sprung_mass(ref);

    /* The reference's modes with its own curve (linearised at v = 0, as the new car's will be). */
    ds_model ref_model;
    st = ds_model_build(&ref_model, ref, err);
    if (st != DS_OK) {
        return st;
    }
    ds_damper dampers[DS_MAX_MOUNTS];
    for (size_t j = DS_MAX_MOUNTS; j-- > 0;) {
        dampers[j] = *damper;
    }
    ds_modes ref_modes;
    st = ds_modes_compute(&ref_model, dampers, ref_model.n_mounts, &ref_modes, err);
    if (st != DS_OK) {
        return st;
    }
    const char *label = ds_match_body_label(ref->kind);
    if (o.mode != NULL) {
        /* the body pair to keep: bounce on every car, pitch or roll where the model has them */
        int ok = strcmp(o.mode, label) == 0 ||
                 (strcmp(o.mode, "pitch") == 0 && (ref->kind == DS_MODEL_HALF_PITCH || ref->kind == DS_MODEL_FULL)) ||
                 (strcmp(o.mode, "roll") == 0 && (ref->kind == DS_MODEL_HALF_ROLL || ref->kind == DS_MODEL_FULL));
        if (!ok) {
            return ds_error_set(err, DS_EINVAL, "mode", NAN, "mode '%s': the %s model matches %s%s%s", o.mode,
                                ds_model_kind_name(ref->kind), label,
                                ref->kind == DS_MODEL_HALF_PITCH || ref->kind == DS_MODEL_FULL ? ", pitch" : "",
                                ref->kind == DS_MODEL_HALF_ROLL || ref->kind == DS_MODEL_FULL ? ", roll" : "");
        }
        label = o.mode;
    }
    const ds_mode *ref_body = reference_body(&ref_modes, label);
    if (ref_body == NULL) {
        return ds_error_set(err, DS_EINVAL, "c_s", c_ref,
                            "c_s = %g N s/m: the reference car has no oscillatory body mode to match", c_ref);
    }

    if (o.method == DS_MATCH_1DOF) {
        /* Eq. 4.1 and its spring twin: omega_n = sqrt(k/m) and zeta = c / (2 sqrt(k m)) stay when k and c
         * scale with m. */
        ds_match_result r;
        st = finish(&r, ref, damper, target, ratio, c_ref, ratio, ratio * c_ref, &ref_modes, ref_body, err);
        if (st != DS_OK) {
            return st;
        }
        r.method = DS_MATCH_1DOF;
        r.iterations = 0;
        *out = r;
        return DS_OK;
    }

    match_problem pb;
    memset(&pb, 0, sizeof pb);
    pb.car = *target;
    pb.ref = ref;
    pb.ratio = ratio;
    pb.c0 = ratio * c_ref;
    pb.label = ref_body->label;
    pb.tre = ref_body->re;
    pb.tim = ref_body->im;
    pb.tmag = hypot(pb.tre, pb.tim);
    pb.status = DS_OK;

    double x[2] = {0.0, 0.0};
    size_t iter = 0, iter2 = 0;
    double res = INFINITY;
    int conv = solve_hybrids(&pb, x, o.max_iter, o.epsrel, &iter, &res);
    if (conv < 0) {
        return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the root finder");
    }
    if (pb.status == DS_ENUMERIC) {
        return ds_error_set(err, pb.err.code, pb.err.param[0] ? pb.err.param : NULL, pb.err.value, "%s", pb.err.msg);
    }
    int unreachable = 0;
    if (!conv) {
        /* Hybrids stalls where |f| has a local minimum: either the target is out of reach, or the start
         * was poor. Search the closest reachable pole; if it is (nearly) the target, polish it. */
        pb.status = DS_OK;
        if (closest_reachable(&pb, x) < 0 || pb.out_of_memory) {
            return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the minimiser");
        }
        double f[2];
        if (evaluate(&pb, x[0], x[1], f, NULL, NULL) != DS_OK) {
            return ds_error_set(err, pb.err.code, NULL, NAN, "%s", pb.err.msg);
        }
        if (hypot(f[0], f[1]) <= POLISH_THRESHOLD) {
            double x2[2] = {x[0], x[1]};
            conv = solve_hybrids(&pb, x2, o.max_iter, o.epsrel, &iter2, &res);
            if (conv < 0) {
                return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the root finder");
            }
            if (conv > 0) {
                x[0] = x2[0];
                x[1] = x2[1];
            }
            iter += iter2;
        }
        unreachable = conv <= 0;
    }

    ds_match_result r;
    st = finish(&r, ref, damper, target, ratio, c_ref, ratio * exp(x[0]), pb.c0 * exp(x[1]), &ref_modes, ref_body, err);
    if (st != DS_OK) {
        return st;
    }
    r.method = DS_MATCH_2DOF;
    r.iterations = iter;
    *out = r;
    if (unreachable) {
        /* The closest point often lies on the edge of the search box (k -> 0: the body hangs on the
         * damper alone; c -> infinity): say so rather than print a meaningless 1e-7 N/m. */
        double mag = hypot(r.pole_re, r.pole_im);
        char kc[80];
        if (r.spring_gain < ratio * exp(-0.9 * LOG_GAIN_LIMIT)) {
            snprintf(kc, sizeof kc, "k -> 0, c = %.6g N s/m", r.c_new);
        } else if (r.gain > ratio * exp(0.9 * LOG_GAIN_LIMIT)) {
            snprintf(kc, sizeof kc, "k = %.6g N/m, c -> infinity", r.k_new);
        } else {
            snprintf(kc, sizeof kc, "k = %.6g N/m, c = %.6g N s/m", r.k_new, r.c_new);
        }
        return ds_error_set(err, DS_EUNREACHABLE, ds_match_mass_name(ref->kind), sprung_mass(target),
                            "%s = %g kg: no k > 0, c >= 0 give the %s pole %.4g%+.4gi rad/s (%.4g Hz, zeta %.4g); "
                            "closest %.4g%+.4gi (%.4g Hz, zeta %.4g) at %s",
                            ds_match_mass_name(ref->kind), sprung_mass(target), r.body_label, r.target_re, r.target_im,
                            pb.tmag / TWO_PI, -r.target_re / pb.tmag, r.pole_re, r.pole_im, mag / TWO_PI,
                            -r.pole_re / mag, kc);
    }
    return DS_OK;
}

/* Displacement channel of coordinate `coord` ("body" -> "body_displacement"); NULL name if absent. */
static const double *coord_channel(const ds_channels *ch, const char *coord, const char **name)
{
    char buf[64];
    snprintf(buf, sizeof buf, "%s_displacement", coord);
    size_t idx = ds_channels_index(ch, buf);
    if (idx == (size_t)-1) {
        snprintf(buf, sizeof buf, "%s", coord); /* an angle (pitch, roll) is its own channel [rad] */
        idx = ds_channels_index(ch, buf);
    }
    if (idx == (size_t)-1) {
        *name = NULL;
        return NULL;
    }
    *name = ch->name[idx];
    return ds_channels_get(ch, buf);
}

static void diff_channel(const double *x_ref, const double *x_new, size_t n, const char *name, ds_match_diff *d)
{
    double s_diff = 0.0, s_ref = 0.0, p_diff = 0.0, p_ref = 0.0;
    for (size_t i = 0; i < n; i++) {
        double e = x_new[i] - x_ref[i];
        s_diff += e * e;
        s_ref += x_ref[i] * x_ref[i];
        p_diff = fmax(p_diff, fabs(e));
        p_ref = fmax(p_ref, fabs(x_ref[i]));
    }
    d->channel = name;
    d->rms_diff = n > 0 ? sqrt(s_diff / (double)n) : 0.0;
    d->rms_ref = n > 0 ? sqrt(s_ref / (double)n) : 0.0;
    d->peak_diff = p_diff;
    d->peak_ref = p_ref;
    d->rms_rel = d->rms_ref > 0.0 ? d->rms_diff / d->rms_ref : NAN;
    d->peak_rel = p_ref > 0.0 ? p_diff / p_ref : NAN;
}

static ds_status run_car(const ds_vehicle *v, const ds_damper *d, const ds_road *road, const ds_sim_options *opt,
                         ds_model *model, ds_channels **ch, ds_error *err)
{
    ds_status st = ds_model_build_for_road(model, v, road, err);
    if (st != DS_OK) {
        return st;
    }
    ds_damper dampers[DS_MAX_MOUNTS];
    for (size_t j = DS_MAX_MOUNTS; j-- > 0;) {
        dampers[j] = *d;
    }
    return ds_simulate(model, dampers, model->n_mounts, road, opt, ch, err);
}

ds_status ds_match_verify(const ds_match_result *m, const ds_road *road, const ds_sim_options *opt,
                          ds_match_verification *out, ds_error *err)
{
    ds_model model_ref, model_new;
    ds_channels *ch_ref = NULL, *ch_new = NULL;
    ds_status st = run_car(&m->reference, &m->reference_damper, road, opt, &model_ref, &ch_ref, err);
    if (st == DS_OK) {
        st = run_car(&m->vehicle, &m->damper, road, opt, &model_new, &ch_new, err);
    }
    if (st != DS_OK) {
        ds_channels_free(ch_ref);
        return st;
    }
    ds_match_verification v;
    memset(&v, 0, sizeof v);
    const char *name_ref = NULL, *name_new = NULL;
    /* The body coordinate of the pair kept (match --mode pitch or roll: that angle), else the first. */
    size_t body = 0;
    for (size_t i = 0; m->body_label != NULL && i < model_ref.dof; i++) {
        if (strcmp(model_ref.coord[i], m->body_label) == 0) {
            body = i;
        }
    }
    const double *xr = coord_channel(ch_ref, model_ref.coord[body], &name_ref);
    const double *xn = coord_channel(ch_new, model_new.coord[body], &name_new);
    if (xr == NULL || xn == NULL || ch_ref->n != ch_new->n) {
        st = ds_error_set(err, DS_ENUMERIC, NULL, NAN, "simulation lacks the %s displacement channel",
                          model_ref.coord[body]);
    } else {
        diff_channel(xr, xn, ch_ref->n, name_ref, &v.body);
        if (model_ref.has_tyre) {
            const char *coord = model_ref.coord[model_ref.wheel_dof[0]];
            xr = coord_channel(ch_ref, coord, &name_ref);
            xn = coord_channel(ch_new, coord, &name_new);
            if (xr == NULL || xn == NULL) {
                st = ds_error_set(err, DS_ENUMERIC, NULL, NAN, "simulation lacks the %s displacement channel", coord);
            } else {
                v.has_wheel = 1;
                diff_channel(xr, xn, ch_ref->n, name_ref, &v.wheel);
            }
        }
    }
    ds_channels_free(ch_ref);
    ds_channels_free(ch_new);
    if (st == DS_OK) {
        *out = v;
    }
    return st;
}
