/* modes.c: poles and modes of the linear(ised) vehicle model. The eigenvalues of the first-order state
 * matrix A (ds_model_state_space) come from GSL's non-symmetric eigen-solver; a complex pair p, p* gives
 * omega_n = |p|, zeta = -Re(p)/|p| (DESIGN 4); each mode is labelled by where its kinetic energy sits,
 * and a body mode locked on the tyres by where its potential energy sits.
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
 * locked_on_tyres()); wheel labels have none (NULL). */
#define MAX_LABELS DS_MAX_DOF

typedef struct label_set {
    size_t n;
    const char *osc[MAX_LABELS];
    const char *real[MAX_LABELS];
    const char *locked[MAX_LABELS];
} label_set;

static const label_set labels_of[DS_MODEL_COUNT] = {
    [DS_MODEL_QUARTER1] = {1, {"body"}, {"body_real"}, {NULL}},
    [DS_MODEL_QUARTER2] = {2, {"body", "wheel_hop"}, {"body_real", "wheel_hop_real"}, {"body_and_wheel_on_tyre", NULL}},
    [DS_MODEL_HALF_ROLL] = {4,
                            {"bounce", "roll", "hop", "tramp"},
                            {"bounce_real", "roll_real", "hop_real", "tramp_real"},
                            {"bounce_on_tyres", "roll_on_tyres", NULL, NULL}},
    [DS_MODEL_HALF_PITCH] = {4,
                             {"bounce", "pitch", "front_hop", "rear_hop"},
                             {"bounce_real", "pitch_real", "front_hop_real", "rear_hop_real"},
                             {"bounce_on_tyres", "pitch_on_tyres", NULL, NULL}},
};

static const double TWO_PI = 6.283185307179586476925286766559;

/* Relative difference below which two wheels' energy shares count as equal (rounding in
 * near-degenerate eigenvectors is ~1e-11 here; a real asymmetry of 0.1 % is far above it). */
#define WHEEL_TIE 1e-6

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
 * wheels: the wheel energy is split into its in-phase (hop) and anti-phase (tramp) parts by the
 * share of |x_1 + x_2|^2 and |x_1 - x_2|^2 (exact for equal wheel masses). */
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
    case DS_MODEL_HALF_PITCH:
        for (size_t i = 0; i < model->dof; i++) {
            score[i] = pl->energy[i];
        }
        /* A car with equal axles has wheel modes shared equally by both axles (in-phase and
         * anti-phase); rounding in the near-degenerate eigenvectors then decides "front" or
         * "rear" at random. Treat shares within WHEEL_TIE of each other as equal, so the tie
         * rule of assign() (lower frequency gets front_hop) makes the labels reproducible. */
        if (fabs(score[2] - score[3]) <= WHEEL_TIE * (score[2] + score[3])) {
            score[2] = score[3] = 0.5 * (score[2] + score[3]);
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

/* Best injective assignment of labels to the oscillatory poles (at most 4 poles and 4 labels, so
 * all 24 orderings are tried): each label names one mode, and the sum of scores is largest.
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

ds_status ds_modes_compute_linear(const ds_model *model, const double c_mount[], ds_modes *out, ds_error *err)
{
    ds_status st = ds_modes_check_linear(model, c_mount, err);
    if (st != DS_OK) {
        return st;
    }
    if (out == NULL) {
        return ds_error_set(err, DS_EINVAL, "out", NAN, "out is NULL");
    }
    const size_t dof = model->dof, n = 2 * dof;
    double A[DS_MAX_STATE][DS_MAX_STATE], B0[DS_MAX_STATE][DS_MAX_WHEELS], B1[DS_MAX_STATE][DS_MAX_WHEELS];
    ds_model_state_space(model, c_mount, NULL, A, B0, B1, NULL);

    /* One workspace per call: the state matrix is at most 8 x 8. */
    gsl_matrix *a = gsl_matrix_alloc(n, n);
    gsl_vector_complex *eval = gsl_vector_complex_alloc(n);
    gsl_matrix_complex *evec = gsl_matrix_complex_alloc(n, n);
    gsl_eigen_nonsymmv_workspace *w = gsl_eigen_nonsymmv_alloc(n);
    if (a == NULL || eval == NULL || evec == NULL || w == NULL) {
        st = ds_error_set(err, DS_ENOMEM, NULL, NAN, "cannot allocate the %zu x %zu eigen-solver workspace", n, n);
        goto done;
    }
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++) {
            gsl_matrix_set(a, i, j, A[i][j]);
        }
    }
    int gs = gsl_eigen_nonsymmv(a, eval, evec, w);
    if (gs != GSL_SUCCESS) {
        st = ds_error_set(err, DS_ENUMERIC, NULL, NAN, "eigen-solver failed on the %zu x %zu state matrix: %s", n, n,
                          gsl_strerror(gs));
        goto done;
    }

    /* GSL returns real eigenvalues with im exactly 0 (1 x 1 Schur blocks) and complex ones as exact
     * conjugate pairs (2 x 2 blocks): keep im > 0 once, and each real pole. */
    pole poles[DS_MAX_STATE];
    size_t np = 0, n_pos = 0, n_neg = 0;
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
        for (size_t k = 0; k < dof; k++) {
            gsl_complex e = gsl_matrix_complex_get(evec, k, i);
            pl->q[k] = GSL_REAL(e) + I * GSL_IMAG(e);
        }
        if (energy_shares(model, pl) != 0) {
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
    qsort(poles, np, sizeof poles[0], by_pole_omega);

    /* Label: oscillatory poles get distinct labels by the best assignment of scores. */
    const label_set *ls = &labels_of[model->kind];
    double score[DS_MAX_STATE][MAX_LABELS];
    size_t n_osc = 0;
    for (size_t i = 0; i < np; i++) {
        if (poles[i].oscillatory) {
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
            md->label = locked ? ls->locked[l] : ls->osc[l];
        } else {
            double s[MAX_LABELS];
            mode_scores(model, pl, s);
            size_t arg = 0;
            for (size_t l = 1; l < ls->n; l++) {
                if (s[l] > s[arg]) {
                    arg = l;
                }
            }
            md->label = ls->real[arg];
        }
    }

    qsort(res.mode, res.n, sizeof res.mode[0], by_omega);
    *out = res;
    st = DS_OK;

done:
    gsl_eigen_nonsymmv_free(w);
    gsl_matrix_complex_free(evec);
    gsl_vector_complex_free(eval);
    gsl_matrix_free(a);
    return st;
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
