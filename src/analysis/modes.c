/* modes.c: poles and modes of the linear(ised) vehicle model. The eigenvalues of the first-order state
 * matrix A (ds_model_state_space) come from GSL's non-symmetric eigen-solver; a complex pair p, p* gives
 * omega_n = |p|, zeta = -Re(p)/|p| (docs/models.md); each mode is labelled by where its kinetic energy sits, a
 * half car's wheel mode by its shape (one wheel, or both in / anti-phase), and a body mode locked on the
 * tyres by where its potential energy sits.
 * SPDX-License-Identifier: MIT */
#include <dampspec/modes.h>

#include <assert.h>
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_vector.h>

/* Labels per model kind, in the order of the scores computed by mode_scores(). Real poles take the
 * "_real" twin of their best-scoring label. A body label has a "locked" twin, which an oscillatory
 * body mode takes when the dampers are so stiff that the masses move together on the tyres (see
 * locked_on_tyres()); wheel labels have none (NULL). The half cars' two wheel labels (from index
 * wheel_slot on) only reserve a place in the assignment: the mode placed there is named by its shape
 * (wheel_shape_of(), wheel_names below). */
#define MAX_LABELS DS_MAX_DOF

typedef struct label_set {
    size_t n;
    const char *osc[MAX_LABELS];
    const char *real[MAX_LABELS];
    const char *locked[MAX_LABELS];
    size_t wheel_slot; /* first label named by shape; n if none */
} label_set;

static const label_set labels_of[DS_MODEL_COUNT] = {
    [DS_MODEL_QUARTER1] = {1, {"body"}, {"body_real"}, {NULL}, 1},
    [DS_MODEL_QUARTER2] = {2,
                           {"body", "wheel_hop"},
                           {"body_real", "wheel_hop_real"},
                           {"body_and_wheel_on_tyre", NULL},
                           2},
    [DS_MODEL_HALF_ROLL] = {4,
                            {"bounce", "roll", "hop", "tramp"},
                            {"bounce_real", "roll_real", "hop_real", "tramp_real"},
                            {"bounce_on_tyres", "roll_on_tyres", NULL, NULL},
                            2},
    [DS_MODEL_HALF_PITCH] = {4,
                             {"bounce", "pitch", "hop_in_phase", "hop_anti_phase"},
                             {"bounce_real", "pitch_real", "hop_in_phase_real", "hop_anti_phase_real"},
                             {"bounce_on_tyres", "pitch_on_tyres", NULL, NULL},
                             2},
    /* Full car: the wheel modes are named by axle and shape directly in the scores (hop: the axle's
     * wheels in phase, tramp: anti-phase), so no label is left to be named by shape. */
    [DS_MODEL_FULL] = {7,
                       {"bounce", "pitch", "roll", "front_hop", "front_tramp", "rear_hop", "rear_tramp"},
                       {"bounce_real", "pitch_real", "roll_real", "front_hop_real", "front_tramp_real",
                        "rear_hop_real", "rear_tramp_real"},
                       {"bounce_on_tyres", "pitch_on_tyres", "roll_on_tyres", NULL, NULL, NULL, NULL},
                       7},
};

/* Shapes of a half car's wheel mode (the two wheels are the model's wheel 0 and wheel 1: left and
 * right, front and rear). */
typedef enum wheel_shape {
    SHAPE_IN_PHASE,   /* both wheels take part, moving together */
    SHAPE_ANTI_PHASE, /* both take part, moving against each other */
    SHAPE_WHEEL0,     /* wheel 0 holds most of the wheels' energy */
    SHAPE_WHEEL1,     /* wheel 1 does */
    SHAPE_COUNT
} wheel_shape;

typedef struct wheel_names {
    const char *osc[SHAPE_COUNT];
    const char *real[SHAPE_COUNT];
} wheel_names;

static const wheel_names wheel_names_of[DS_MODEL_COUNT] = {
    [DS_MODEL_HALF_ROLL] = {{"hop", "tramp", "left_hop", "right_hop"},
                            {"hop_real", "tramp_real", "left_hop_real", "right_hop_real"}},
    [DS_MODEL_HALF_PITCH] = {{"hop_in_phase", "hop_anti_phase", "front_hop", "rear_hop"},
                             {"hop_in_phase_real", "hop_anti_phase_real", "front_hop_real", "rear_hop_real"}},
};

/* A wheel mode belongs to one wheel when that wheel holds more than this share of the two wheels'
 * kinetic energy. An undamped car's two wheel modes are M-orthogonal, so their shares are cos^2 and
 * sin^2 of one angle: at 0.8 the other wheel moves at most half as much (mass-weighted amplitude
 * sqrt(0.2 / 0.8)), and the other wheel mode then belongs to the other wheel. */
#define WHEEL_DOMINANT 0.8

/* Two wheels that both take part are in (anti-)phase when the phase between them is within 45 degrees
 * of 0 (180): closer to it than to a quarter period. Strong, uneven damping can leave them nearer a
 * quarter period apart (|cos| < 1/sqrt(2)), neither in nor anti-phase: such a mode is named for the
 * wheel that holds more of its energy. */
#define PHASE_CLEAR 0.70710678118654752440

static const double TWO_PI = 6.283185307179586476925286766559;

/* Relative difference of two assignments' score sums treated as a tie. */
#define ASSIGN_TIE 1e-9

/* One pole with its eigenvector's generalised-coordinate part, before labelling. */
typedef struct pole {
    double complex p;
    double complex q[DS_MAX_DOF];
    double energy[DS_MAX_DOF];
    double omega_n;
    int oscillatory;
} pole;

/* Kinetic energy share per coordinate: e_i = Re(conj(qdot_i) (M qdot)_i) / (qdot^H M qdot) with
 * qdot = p q, so the |p|^2 cancels. As a lightly damped mode passes through equilibrium all of its
 * energy is kinetic, so this is the share of the mode's whole energy held by each coordinate; it is
 * also well defined for real poles. For a diagonal M it is M_ii |q_i|^2 / sum_j M_jj |q_j|^2. */
static int energy_shares(const ds_model *model, pole *pl)
{
    const size_t dof = model->dof;
    double total = 0.0;
    for (size_t i = 0; i < dof; i++) {
        double complex mq = 0.0;
        for (size_t j = 0; j < dof; j++) {
            mq += model->M[i][j] * pl->q[j];
        }
        pl->energy[i] = creal(conj(pl->q[i]) * mq);
        total += pl->energy[i];
    }
    /* M is positive definite and the eigenvector non-zero in q (p != 0 because K is positive
     * definite for every valid vehicle), so the total is positive; a hand-edited model may not be. */
    if (!(total > 0.0) || !isfinite(total)) {
        return -1;
    }
    for (size_t i = 0; i < dof; i++) {
        pl->energy[i] /= total;
    }
    for (size_t i = dof; i < DS_MAX_DOF; i++) {
        pl->energy[i] = 0.0;
    }
    return 0;
}

/* Score of each label of the model kind for one pole (how well the label describes it). Half-roll
 * wheels: the wheel energy is split into its in-phase and anti-phase parts by the share of
 * |x_1 + x_2|^2 and |x_1 - x_2|^2 (exact for equal wheel masses); half-pitch wheels score their own
 * energy. For half cars these scores only decide which poles are the wheel modes (and which body
 * label the others take): a wheel mode's name comes from its shape (wheel_shape_of). */
static void mode_scores(const ds_model *model, const pole *pl, double score[MAX_LABELS])
{
    switch (model->kind) {
    case DS_MODEL_HALF_ROLL: {
        double complex sum = pl->q[2] + pl->q[3], dif = pl->q[2] - pl->q[3];
        double s2 = creal(sum * conj(sum)), d2 = creal(dif * conj(dif));
        double wheels = pl->energy[2] + pl->energy[3];
        double in_phase = (s2 + d2) > 0.0 ? s2 / (s2 + d2) : 0.5;
        score[0] = pl->energy[0];
        score[1] = pl->energy[1];
        score[2] = wheels * in_phase;
        score[3] = wheels * (1.0 - in_phase);
        break;
    }
    case DS_MODEL_FULL:
        /* Body coordinates score their own energy; each axle's wheel energy is split into its in-phase
         * (hop) and anti-phase (tramp) parts as the half-roll car's. */
        score[0] = pl->energy[0];
        score[1] = pl->energy[1];
        score[2] = pl->energy[2];
        for (size_t axle = 0; axle < 2; axle++) {
            const size_t l = 3 + 2 * axle, r = l + 1;
            double complex sum = pl->q[l] + pl->q[r], dif = pl->q[l] - pl->q[r];
            double s2 = creal(sum * conj(sum)), d2 = creal(dif * conj(dif));
            double wheels = pl->energy[l] + pl->energy[r];
            double in_phase = (s2 + d2) > 0.0 ? s2 / (s2 + d2) : 0.5;
            score[3 + 2 * axle] = wheels * in_phase;
            score[4 + 2 * axle] = wheels * (1.0 - in_phase);
        }
        break;
    default:
        for (size_t i = 0; i < model->dof; i++) {
            score[i] = pl->energy[i];
        }
        break;
    }
}

/* 1 if the pole is a body mode riding on the tyres with the suspension locked. Along the root locus
 * in the damping the wheel pairs turn real first (c ~ 5e3 N s/m per damper for the thesis's cars),
 * then the body pairs, and new pairs are born that tend, as c grows, to the rigid car (body and
 * wheels as one) on its tyres: the dampers lock the suspension. Such a pair is told from the
 * ordinary body mode by where its potential energy Re(q^H K q) sits: in the tyres,
 * sum_w k_tyre_w |q_wheel(w)|^2, rather than in the suspension springs (and anti-roll bar), the rest
 * of K (an ordinary body mode stores only about k_s / k_t ~ 0.1 of it in the tyres); and the body
 * coordinates still hold most of the kinetic energy (unlike wheel hop, which also loads the tyres). */
static int locked_on_tyres(const ds_model *model, const pole *pl)
{
    if (!model->has_tyre) {
        return 0;
    }
    const size_t dof = model->dof;
    int is_wheel[DS_MAX_DOF] = {0};
    double v_tyre = 0.0, v_total = 0.0;
    for (size_t w = 0; w < model->n_wheels; w++) {
        const size_t d = model->wheel_dof[w];
        is_wheel[d] = 1;
        v_tyre += model->k_tyre[w] * creal(pl->q[d] * conj(pl->q[d]));
    }
    for (size_t i = 0; i < dof; i++) {
        for (size_t j = 0; j < dof; j++) {
            v_total += model->K[i][j] * creal(conj(pl->q[i]) * pl->q[j]);
        }
    }
    double body_kinetic = 0.0;
    for (size_t i = 0; i < dof; i++) {
        body_kinetic += is_wheel[i] ? 0.0 : pl->energy[i];
    }
    return v_tyre > v_total - v_tyre && body_kinetic > 0.5;
}

/* Shape of a half car's wheel mode from its wheel amplitudes x_0, x_1 (eigenvector entries). The
 * eigenvector carries an arbitrary complex factor, so the phase between the wheels is read from
 * Re(conj(x_0) x_1), which that factor leaves alone: > 0 when the wheels' real parts have the same
 * sign once the vector is turned to make x_0 real (in phase), < 0 when they have opposite signs.
 * OUT *share0: wheel 0's share of the two wheels' kinetic energy; *in_phase: that cosine
 * Re(conj(x_0) x_1) / (|x_0| |x_1|) in [-1, 1] (0 if a wheel stands still). */
static wheel_shape wheel_shape_of(const ds_model *model, const pole *pl, double *share0, double *in_phase)
{
    const size_t a = model->wheel_dof[0], b = model->wheel_dof[1];
    const double ea = pl->energy[a], eb = pl->energy[b];
    const double s0 = (ea + eb) > 0.0 ? ea / (ea + eb) : 0.5;
    const double mag = cabs(pl->q[a]) * cabs(pl->q[b]);
    const double cosine = mag > 0.0 ? creal(conj(pl->q[a]) * pl->q[b]) / mag : 0.0;
    *share0 = s0;
    *in_phase = cosine;
    if (s0 > WHEEL_DOMINANT) {
        return SHAPE_WHEEL0;
    }
    if (1.0 - s0 > WHEEL_DOMINANT) {
        return SHAPE_WHEEL1;
    }
    if (fabs(cosine) < PHASE_CLEAR) {
        return s0 >= 0.5 ? SHAPE_WHEEL0 : SHAPE_WHEEL1;
    }
    return cosine > 0.0 ? SHAPE_IN_PHASE : SHAPE_ANTI_PHASE;
}

/* Shapes of the (at most two) oscillatory wheel modes of a half car, distinct. For an undamped car
 * they always are (see WHEEL_DOMINANT: one mode on each wheel, or one in and one anti-phase); with
 * strong, uneven damping the complex modes are no longer orthogonal, and should both get the same
 * shape, the one with more of it keeps it and the other takes its twin: the less dominant of two
 * one-wheel modes is named for the other wheel, the less in-phase of two in-phase modes anti-phase
 * (and the less anti-phase of two anti-phase modes in phase). */
static void distinct_wheel_shapes(wheel_shape shape[2], const double share0[2], const double in_phase[2])
{
    if (shape[0] != shape[1]) {
        return;
    }
    /* keep: index of the mode that keeps the shared shape. */
    size_t keep;
    switch (shape[0]) {
    case SHAPE_WHEEL0:
        keep = share0[1] > share0[0];
        break;
    case SHAPE_WHEEL1:
        keep = share0[1] < share0[0];
        break;
    case SHAPE_IN_PHASE:
        keep = in_phase[1] > in_phase[0];
        break;
    default:
        keep = in_phase[1] < in_phase[0];
        break;
    }
    static const wheel_shape twin[SHAPE_COUNT] = {
        [SHAPE_IN_PHASE] = SHAPE_ANTI_PHASE,
        [SHAPE_ANTI_PHASE] = SHAPE_IN_PHASE,
        [SHAPE_WHEEL0] = SHAPE_WHEEL1,
        [SHAPE_WHEEL1] = SHAPE_WHEEL0,
    };
    shape[1 - keep] = twin[shape[keep]];
}

/* Best injective assignment of labels to the oscillatory poles (at most 7 poles and 7 labels, so
 * at most 5040 orderings are tried): each label names one mode, and the sum of scores is largest.
 * On ties the earlier assignment (lower-frequency pole gets the earlier label) is kept. */
static void assign(const double score[][MAX_LABELS], size_t n_poles, size_t n_labels, size_t k, unsigned used,
                   size_t cur[], double cur_sum, size_t best[], double *best_sum)
{
    if (k == n_poles) {
        if (cur_sum > *best_sum + ASSIGN_TIE * fabs(*best_sum)) {
            *best_sum = cur_sum;
            memcpy(best, cur, n_poles * sizeof cur[0]);
        }
        return;
    }
    for (size_t l = 0; l < n_labels; l++) {
        if (used & (1u << l)) {
            continue;
        }
        cur[k] = l;
        assign(score, n_poles, n_labels, k + 1, used | (1u << l), cur, cur_sum + score[k][l], best, best_sum);
    }
}

static int by_omega(const void *a, const void *b)
{
    const ds_mode *x = a, *y = b;
    if (x->omega_n != y->omega_n) {
        return x->omega_n < y->omega_n ? -1 : 1;
    }
    /* Equal |p|: the oscillatory one first, then by damping. */
    if (x->oscillatory != y->oscillatory) {
        return x->oscillatory ? -1 : 1;
    }
    return (x->zeta > y->zeta) - (x->zeta < y->zeta);
}

static int by_pole_omega(const void *a, const void *b)
{
    const pole *x = a, *y = b;
    return (x->omega_n > y->omega_n) - (x->omega_n < y->omega_n);
}

/* Full car wheel modes shared by both axles. When the axles' wheel modes are close in frequency (the
 * thesis car has identical axles) a wheel mode spreads over both axles and a front/rear name says
 * nothing: such a mode (front axle's share of the wheel energy between 1 - WHEEL_DOMINANT and
 * WHEEL_DOMINANT) is named by the largest of its four whole-car shapes, |fl + fr + rl + rr|^2 "hop",
 * |fl + fr - rl - rr|^2 "hop_pitch" (axles against each other), |fl - fr + rl - rr|^2 "tramp" (sides
 * against each other), |fl - fr - rl + rr|^2 "tramp_warp" (diagonals). */
static const char *const full_shape_osc[4] = {"hop", "hop_pitch", "tramp", "tramp_warp"};
static const char *const full_shape_real[4] = {"hop_real", "hop_pitch_real", "tramp_real", "tramp_warp_real"};

static int full_shared_shape(const pole *pl)
{
    const double front = pl->energy[3] + pl->energy[4], rear = pl->energy[5] + pl->energy[6];
    const double share = (front + rear) > 0.0 ? front / (front + rear) : 0.5;
    if (share > WHEEL_DOMINANT || share < 1.0 - WHEEL_DOMINANT) {
        return -1;
    }
    static const double pattern[4][4] = {{1, 1, 1, 1}, {1, 1, -1, -1}, {1, -1, 1, -1}, {1, -1, -1, 1}};
    int best = 0;
    double best_p = -1.0;
    for (int k = 0; k < 4; k++) {
        double complex z = 0.0;
        for (size_t c = 0; c < 4; c++) {
            z += pattern[k][c] * pl->q[3 + c];
        }
        double pk = creal(z * conj(z));
        if (pk > best_p) {
            best_p = pk;
            best = k;
        }
    }
    return best;
}

ds_status ds_modes_check_linear(const ds_model *model, const double c_mount[], ds_error *err)
{
    if (model == NULL) {
        return ds_error_set(err, DS_EINVAL, "model", NAN, "model is NULL");
    }
    if (model->dof < 1 || model->dof > DS_MAX_DOF || model->n_wheels < 1 || model->n_wheels > DS_MAX_WHEELS ||
        model->n_mounts > DS_MAX_MOUNTS || (int)model->kind < 0 || model->kind >= DS_MODEL_COUNT) {
        return ds_error_set(err, DS_EINVAL, "model", (double)model->dof,
                            "model has kind %d, dof = %zu, %zu wheels, %zu mounts: build it with ds_model_build",
                            (int)model->kind, model->dof, model->n_wheels, model->n_mounts);
    }
    for (size_t i = 0; i < model->dof; i++) {
        if (!(model->M[i][i] > 0.0) || !isfinite(model->M[i][i])) {
            return ds_error_set(err, DS_EINVAL, "model", model->M[i][i],
                                "mass matrix entry M[%zu][%zu] = %g: must be finite and > 0 (build the model with "
                                "ds_model_build)",
                                i, i, model->M[i][i]);
        }
    }
    for (size_t j = 0; j < model->n_mounts; j++) {
        if (c_mount == NULL || !(c_mount[j] >= 0.0) || !isfinite(c_mount[j])) {
            double c = c_mount == NULL ? NAN : c_mount[j];
            return ds_error_set(err, DS_EINVAL, "c_mount", c,
                                "damping c_mount[%zu] = %g N s/m: must be finite and >= 0", j, c);
        }
    }
    return DS_OK;
}

ds_status ds_modes_damper_slopes(const ds_model *model, const ds_damper dampers[], size_t n_dampers, double c_mount[],
                                 int *linearised, ds_error *err)
{
    if (model == NULL) {
        return ds_error_set(err, DS_EINVAL, "model", NAN, "model is NULL");
    }
    if (n_dampers != model->n_mounts) {
        return ds_error_set(err, DS_EBADLEN, "dampers", (double)n_dampers,
                            "%zu damper curves given: the %s model has %zu damper mounts", n_dampers,
                            ds_model_kind_name(model->kind), model->n_mounts);
    }
    if (dampers == NULL && n_dampers > 0) {
        return ds_error_set(err, DS_EINVAL, "dampers", NAN, "dampers is NULL");
    }
    /* n_dampers == n_mounts <= DS_MAX_MOUNTS is not yet known for a hand-made model: the check of the
     * model proper comes after, in the _linear function; do not write past c_mount's room. */
    if (n_dampers > DS_MAX_MOUNTS) {
        return ds_error_set(err, DS_EINVAL, "model", (double)model->n_mounts,
                            "model has %zu damper mounts: at most %d (build it with ds_model_build)", model->n_mounts,
                            DS_MAX_MOUNTS);
    }
    int lin = 0;
    for (size_t j = 0; j < n_dampers; j++) {
        c_mount[j] = ds_damper_linearised(&dampers[j]);
        lin |= !ds_damper_is_linear(&dampers[j]);
    }
    if (linearised != NULL) {
        *linearised = lin;
    }
    return DS_OK;
}

/* Poles of the model with its dampers at slopes c_mount (each pole once: pairs by im > 0), with the
 * generalised-coordinate part of each eigenvector and its kinetic-energy shares (M of energy_model,
 * the model the shares are measured in: the model itself, or the full car when model is one of its
 * symmetry blocks and map turns block coordinates back into the car's). Appends to poles[*np]. */
static ds_status solve_poles(const ds_model *model, const double c_mount[], const ds_model *energy_model,
                             const double map[DS_MAX_DOF][DS_MAX_DOF], pole poles[], size_t *np_io, ds_error *err)
{
    ds_status st = DS_OK;
    size_t np = *np_io;
    const size_t dof = model->dof, n = 2 * dof;
    /* No damper mounts (a symmetry block carries its damping in C): no slopes to read. */
    const double none[DS_MAX_MOUNTS] = {0};
    if (c_mount == NULL) {
        c_mount = none;
    }
    double A[DS_MAX_STATE][DS_MAX_STATE], B0[DS_MAX_STATE][DS_MAX_WHEELS], B1[DS_MAX_STATE][DS_MAX_WHEELS];
    ds_model_state_space(model, c_mount, NULL, A, B0, B1, NULL);

    /* One workspace per call: the state matrix is at most 14 x 14. */
    gsl_matrix *a = gsl_matrix_alloc(n, n);
    gsl_vector_complex *eval = gsl_vector_complex_alloc(n);
    gsl_matrix_complex *evec = gsl_matrix_complex_alloc(n, n);
    gsl_eigen_nonsymmv_workspace *w = gsl_eigen_nonsymmv_alloc(n);
    if (a == NULL || eval == NULL || evec == NULL || w == NULL) {
        st = ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the %zu x %zu eigen-solver workspace", n, n);
        goto done;
    }
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++) {
            gsl_matrix_set(a, i, j, A[i][j]);
        }
    }
    int gs = gsl_eigen_nonsymmv(a, eval, evec, w);
    if (gs == GSL_EMAXITER) {
        /* Light wheels on soft tyres with little damping give two nearly equal wheel pairs that the
         * unbalanced Francis iteration can fail to split (half-pitch, m_1 = m_2 = 11.15 kg, see
         * test_modes.c). Balancing (a diagonal similarity that evens out row and column norms)
         * rescues it; the eigenvectors come back for A itself. It is only the fallback, so every
         * car the plain solver handles keeps its bit-identical poles. */
        for (size_t i = 0; i < n; i++) {
            for (size_t j = 0; j < n; j++) {
                gsl_matrix_set(a, i, j, A[i][j]);
            }
        }
        gsl_eigen_nonsymmv_params(1, w);
        gs = gsl_eigen_nonsymmv(a, eval, evec, w);
    }
    if (gs != GSL_SUCCESS) {
        st = ds_error_set(err, DS_ENUMERIC, NULL, NAN, "eigen-solver failed on the %zu x %zu state matrix: %s", n, n,
                          gsl_strerror(gs));
        goto done;
    }

    /* GSL returns real eigenvalues with im exactly 0 (1 x 1 Schur blocks) and complex ones as exact
     * conjugate pairs (2 x 2 blocks): keep im > 0 once, and each real pole. */
    size_t n_pos = 0, n_neg = 0;
    for (size_t i = 0; i < n; i++) {
        gsl_complex z = gsl_vector_complex_get(eval, i);
        double re = GSL_REAL(z), im = GSL_IMAG(z);
        if (!isfinite(re) || !isfinite(im)) {
            st = ds_error_set(err, DS_ENUMERIC, NULL, NAN, "eigen-solver returned a non-finite pole");
            goto done;
        }
        if (im < 0.0) {
            n_neg++;
            continue;
        }
        n_pos += im > 0.0;
        pole *pl = &poles[np++];
        pl->p = re + I * im;
        pl->oscillatory = im > 0.0;
        pl->omega_n = cabs(pl->p);
        double complex qb[DS_MAX_DOF] = {0};
        for (size_t k = 0; k < dof; k++) {
            gsl_complex e = gsl_matrix_complex_get(evec, k, i);
            qb[k] = GSL_REAL(e) + I * GSL_IMAG(e);
        }
        for (size_t r = 0; r < energy_model->dof; r++) {
            pl->q[r] = map == NULL ? qb[r] : 0.0;
            for (size_t k = 0; map != NULL && k < dof; k++) {
                pl->q[r] += map[r][k] * qb[k];
            }
        }
        if (energy_shares(energy_model, pl) != 0) {
            st = ds_error_set(err, DS_ENUMERIC, NULL, NAN,
                              "mode at %g%+gi rad/s has no kinetic energy: the model's mass matrix is not positive", re,
                              im);
            goto done;
        }
    }
    if (n_pos != n_neg) {
        st = ds_error_set(err, DS_ENUMERIC, NULL, NAN, "eigen-solver returned %zu upper and %zu lower complex poles",
                          n_pos, n_neg);
        goto done;
    }
    *np_io = np;
    st = DS_OK;

done:
    gsl_eigen_nonsymmv_free(w);
    gsl_matrix_complex_free(evec);
    gsl_vector_complex_free(eval);
    gsl_matrix_free(a);
    return st;
}

/* A full car symmetric about its centre line (M, K and the damping C + sum c g g^T unchanged by the
 * mirror that turns roll round and swaps left and right wheels) splits exactly into a symmetric block
 * (bounce, pitch, the axles' wheel sums) and an antisymmetric one (roll, the axles' wheel differences).
 * Solving the blocks apart keeps modes of the two apart when their frequencies coincide (the thesis car
 * on four corners has pitch and roll at the same frequency): the roll mode then has no bounce or pitch
 * share at all, where a solver of the whole matrix may return any mix of the two. 1 and the two blocks
 * (with their maps back to the car's coordinates) when the car is symmetric, else 0. */
static int full_symmetry_blocks(const ds_model *model, const double c_mount[], ds_model blk[2],
                                double map[2][DS_MAX_DOF][DS_MAX_DOF])
{
    if (model->kind != DS_MODEL_FULL || model->dof != 7) {
        return 0;
    }
    double C_lin[DS_MAX_DOF][DS_MAX_DOF], Ct_lin[DS_MAX_DOF][DS_MAX_WHEELS];
    ds_model_linear_damping(model, c_mount, C_lin, Ct_lin);
    /* The mirror: q -> P q, P = diag(1, 1, -1) on the body, FL <-> FR and RL <-> RR on the wheels. */
    static const size_t perm[7] = {0, 1, 2, 4, 3, 6, 5};
    static const double flip[7] = {1, 1, -1, 1, 1, 1, 1};
    const double(*X[3])[DS_MAX_DOF] = {model->M, model->K, C_lin};
    for (size_t m = 0; m < 3; m++) {
        double scale = 0.0;
        for (size_t i = 0; i < 7; i++) {
            for (size_t j = 0; j < 7; j++) {
                scale = fmax(scale, fabs(X[m][i][j]));
            }
        }
        for (size_t i = 0; i < 7; i++) {
            for (size_t j = 0; j < 7; j++) {
                double mirrored = flip[i] * flip[j] * X[m][perm[i]][perm[j]];
                if (fabs(mirrored - X[m][i][j]) > 1e-14 * scale) {
                    return 0;
                }
            }
        }
    }
    /* Orthonormal symmetry coordinates u = T q; rows: x, theta, (fl+fr)/sqrt2, (rl+rr)/sqrt2 | phi,
     * (fl-fr)/sqrt2, (rl-rr)/sqrt2. q = T^T u. */
    const double h = 0.70710678118654752440;
    double T[7][7] = {{0}};
    T[0][0] = 1.0;
    T[1][1] = 1.0;
    T[2][3] = h, T[2][4] = h;
    T[3][5] = h, T[3][6] = h;
    T[4][2] = 1.0;
    T[5][3] = h, T[5][4] = -h;
    T[6][5] = h, T[6][6] = -h;
    static const size_t first[2] = {0, 4}, size[2] = {4, 3};
    for (size_t b = 0; b < 2; b++) {
        ds_model *md = &blk[b];
        memset(md, 0, sizeof *md);
        md->kind = DS_MODEL_FULL;
        md->dof = size[b];
        md->n_wheels = 1;
        md->n_mounts = 0;
        md->has_tyre = 1;
        for (size_t i = 0; i < size[b]; i++) {
            for (size_t j = 0; j < size[b]; j++) {
                double sm = 0.0, sk = 0.0, sc = 0.0;
                for (size_t k = 0; k < 7; k++) {
                    for (size_t l = 0; l < 7; l++) {
                        double t = T[first[b] + i][k] * T[first[b] + j][l];
                        sm += t * model->M[k][l];
                        sk += t * model->K[k][l];
                        sc += t * C_lin[k][l];
                    }
                }
                md->M[i][j] = sm;
                md->K[i][j] = sk;
                md->C[i][j] = sc;
            }
        }
        for (size_t r = 0; r < 7; r++) {
            for (size_t k = 0; k < DS_MAX_DOF; k++) {
                map[b][r][k] = k < size[b] ? T[first[b] + k][r] : 0.0;
            }
        }
    }
    return 1;
}

ds_status ds_modes_compute_linear(const ds_model *model, const double c_mount[], ds_modes *out, ds_error *err)
{
    ds_status st = ds_modes_check_linear(model, c_mount, err);
    if (st != DS_OK) {
        return st;
    }
    if (out == NULL) {
        return ds_error_set(err, DS_EINVAL, "out", NAN, "out is NULL");
    }
    pole poles[DS_MAX_STATE];
    size_t np = 0;
    ds_model blk[2];
    double map[2][DS_MAX_DOF][DS_MAX_DOF];
    if (full_symmetry_blocks(model, c_mount, blk, map)) {
        for (size_t b = 0; b < 2 && st == DS_OK; b++) {
            st = solve_poles(&blk[b], NULL, model, (const double(*)[DS_MAX_DOF])map[b], poles, &np, err);
        }
    } else {
        st = solve_poles(model, c_mount, model, NULL, poles, &np, err);
    }
    if (st != DS_OK) {
        return st;
    }
    qsort(poles, np, sizeof poles[0], by_pole_omega);

    /* Label: oscillatory poles get distinct labels by the best assignment of scores. */
    const label_set *ls = &labels_of[model->kind];
    double score[DS_MAX_STATE][MAX_LABELS];
    size_t n_osc = 0, osc_pole[DS_MAX_STATE];
    for (size_t i = 0; i < np; i++) {
        if (poles[i].oscillatory) {
            osc_pole[n_osc] = i;
            mode_scores(model, &poles[i], score[n_osc++]);
        }
    }
    assert(n_osc <= ls->n);
    size_t cur[DS_MAX_STATE], best[DS_MAX_STATE] = {0};
    double best_sum = -1.0;
    assign((const double(*)[MAX_LABELS])score, n_osc, ls->n, 0, 0u, cur, 0.0, best, &best_sum);

    ds_modes res;
    memset(&res, 0, sizeof res);
    res.n = np;
    for (size_t j = 0; j < model->n_mounts; j++) {
        res.c_mount[j] = c_mount[j];
    }
    /* Half cars: the oscillatory modes placed on a wheel label are named by their shape. */
    const wheel_names *wn = &wheel_names_of[model->kind];
    wheel_shape shape[DS_MAX_STATE] = {SHAPE_IN_PHASE};
    {
        size_t on_wheel[2], n_wheel = 0;
        double share0[2] = {0.5, 0.5}, in_phase[2] = {0.0, 0.0};
        for (size_t k = 0; k < n_osc; k++) {
            if (best[k] >= ls->wheel_slot) {
                assert(n_wheel < 2);
                shape[k] = wheel_shape_of(model, &poles[osc_pole[k]], &share0[n_wheel], &in_phase[n_wheel]);
                on_wheel[n_wheel++] = k;
            }
        }
        if (n_wheel == 2) {
            wheel_shape two[2] = {shape[on_wheel[0]], shape[on_wheel[1]]};
            distinct_wheel_shapes(two, share0, in_phase);
            shape[on_wheel[0]] = two[0];
            shape[on_wheel[1]] = two[1];
        }
    }
    size_t k_osc = 0;
    for (size_t i = 0; i < np; i++) {
        const pole *pl = &poles[i];
        ds_mode *md = &res.mode[i];
        md->oscillatory = pl->oscillatory;
        md->re = creal(pl->p);
        md->im = cimag(pl->p);
        md->omega_n = pl->omega_n;
        md->f_n = pl->omega_n / TWO_PI;
        md->zeta = pl->oscillatory ? -md->re / pl->omega_n : 1.0;
        memcpy(md->energy, pl->energy, sizeof md->energy);
        if (pl->oscillatory) {
            /* A body mode locked on the tyres takes its label's locked twin. The quarter car is told
             * so only when its body pair is the one pair left (the wheel-hop pair over-damped), as it
             * always was; a half car's sides or axles can lock one at a time (one damper much stiffer
             * than the other: the bounce pair rides on the front tyre while the rear wheel still
             * hops), so there the energy test alone decides. */
            const size_t l = best[k_osc++];
            const int lone_pair_ok = model->kind != DS_MODEL_QUARTER2 || n_osc == 1;
            const int locked = ls->locked[l] != NULL && lone_pair_ok && locked_on_tyres(model, pl);
            if (l >= ls->wheel_slot) {
                md->label = wn->osc[shape[k_osc - 1]];
            } else {
                md->label = locked ? ls->locked[l] : ls->osc[l];
            }
            if (model->kind == DS_MODEL_FULL && l >= 3) {
                int sh = full_shared_shape(pl);
                if (sh >= 0) {
                    md->label = full_shape_osc[sh];
                }
            }
        } else {
            double s[MAX_LABELS];
            mode_scores(model, pl, s);
            size_t arg = 0;
            for (size_t l = 1; l < ls->n; l++) {
                if (s[l] > s[arg]) {
                    arg = l;
                }
            }
            if (arg >= ls->wheel_slot) {
                double share0 = 0.5, in_phase = 0.0;
                md->label = wn->real[wheel_shape_of(model, pl, &share0, &in_phase)];
            } else {
                md->label = ls->real[arg];
            }
            if (model->kind == DS_MODEL_FULL && arg >= 3 && full_shared_shape(pl) >= 0) {
                md->label = full_shape_real[full_shared_shape(pl)];
            }
        }
    }

    /* Two oscillatory modes of one shared shape (strong, uneven damping): both keep their axle names. */
    if (model->kind == DS_MODEL_FULL) {
        size_t k = 0;
        const char *axle_label[DS_MAX_STATE] = {0};
        for (size_t i = 0; i < np; i++) {
            if (poles[i].oscillatory) {
                axle_label[i] = ls->osc[best[k++]];
            }
        }
        for (size_t i = 0; i < np; i++) {
            for (size_t j = i + 1; j < np; j++) {
                if (res.mode[i].oscillatory && res.mode[j].oscillatory &&
                    strcmp(res.mode[i].label, res.mode[j].label) == 0) {
                    res.mode[i].label = axle_label[i];
                    res.mode[j].label = axle_label[j];
                }
            }
        }
    }
    qsort(res.mode, res.n, sizeof res.mode[0], by_omega);
    *out = res;
    return DS_OK;
}

ds_status ds_modes_compute(const ds_model *model, const ds_damper dampers[], size_t n_dampers, ds_modes *out,
                           ds_error *err)
{
    double c_mount[DS_MAX_MOUNTS] = {0};
    int linearised = 0;
    ds_status st = ds_modes_damper_slopes(model, dampers, n_dampers, c_mount, &linearised, err);
    if (st != DS_OK) {
        return st;
    }
    ds_modes res;
    st = ds_modes_compute_linear(model, c_mount, &res, err);
    if (st != DS_OK) {
        return st;
    }
    res.linearised = linearised;
    *out = res;
    return DS_OK;
}

const ds_mode *ds_modes_find(const ds_modes *modes, const char *label)
{
    if (modes == NULL || label == NULL) {
        return NULL;
    }
    for (size_t i = 0; i < modes->n && i < DS_MAX_STATE; i++) {
        if (modes->mode[i].label != NULL && strcmp(modes->mode[i].label, label) == 0) {
            return &modes->mode[i];
        }
    }
    return NULL;
}

int ds_modes_is_wheel_label(const char *label)
{
    if (label == NULL) {
        return 0;
    }
    /* The quarter car's wheel label and its real twin, then the half cars' wheel names by shape. */
    const label_set *q2 = &labels_of[DS_MODEL_QUARTER2];
    if (strcmp(label, q2->osc[1]) == 0 || strcmp(label, q2->real[1]) == 0) {
        return 1;
    }
    for (size_t k = 0; k < 4; k++) {
        if (strcmp(label, full_shape_osc[k]) == 0 || strcmp(label, full_shape_real[k]) == 0) {
            return 1;
        }
    }
    const label_set *full = &labels_of[DS_MODEL_FULL];
    for (size_t l = 3; l < full->n; l++) {
        if (strcmp(label, full->osc[l]) == 0 || strcmp(label, full->real[l]) == 0) {
            return 1;
        }
    }
    for (int kind = 0; kind < DS_MODEL_COUNT; kind++) {
        const wheel_names *wn = &wheel_names_of[kind];
        for (size_t sh = 0; sh < SHAPE_COUNT; sh++) {
            if ((wn->osc[sh] != NULL && strcmp(label, wn->osc[sh]) == 0) ||
                (wn->real[sh] != NULL && strcmp(label, wn->real[sh]) == 0)) {
                return 1;
            }
        }
    }
    return 0;
}

void ds_modes_second_order(double omega_n, double zeta, ds_second_order *out)
{
    if (!(omega_n > 0.0) || !(zeta >= 0.0) || !isfinite(omega_n) || !isfinite(zeta)) {
        out->overshoot_pct = NAN;
        out->peak_time = NAN;
        out->settling_time = NAN;
        return;
    }
    if (zeta >= 1.0) {
        out->overshoot_pct = 0.0;
        out->peak_time = INFINITY;
    } else {
        double root = sqrt(1.0 - zeta * zeta);
        out->overshoot_pct = 100.0 * exp(-zeta * 3.14159265358979323846 / root);
        out->peak_time = 3.14159265358979323846 / (omega_n * root);
    }
    out->settling_time = zeta > 0.0 ? 4.0 / (zeta * omega_n) : INFINITY;
}
