/* static_state.c: static equilibrium of a model under gravity (include/dampspec/limits.h): how the weight
 * splits over springs and tyres, and the resulting deflections.
 * SPDX-License-Identifier: MIT */
#include <dampspec/limits.h>

#include <string.h>

#include <dampspec/lu.h>

/* The full car stands on four tyres, one more than statics needs: its equilibrium is the elastic one,
 * K q0 = -g M e (e: a unit lift of every translational coordinate, the angles about the CoG unmoved), and
 * each tyre carries k_t times its compression -q0[wheel]. */
static void full_car(const ds_model *model, ds_static_state *out)
{
    const size_t dof = model->dof;
    double a[DS_MAX_DOF * DS_MAX_DOF], f[DS_MAX_DOF], q0[DS_MAX_DOF];
    size_t perm[DS_MAX_DOF];
    for (size_t i = 0; i < dof; i++) {
        f[i] = 0.0;
        for (size_t j = 0; j < dof; j++) {
            a[i * dof + j] = model->K[i][j];
            f[i] -= DS_GRAVITY * model->M[i][j] * (model->angular[j] ? 0.0 : 1.0);
        }
    }
    if (ds_lu_decomp(dof, a, dof, perm, NULL, NULL) != DS_OK) {
        return; /* a built model's K is positive definite; leave zeros if not */
    }
    ds_lu_solve(dof, a, dof, perm, f, q0);
    const ds_vehicle *v = &model->vehicle;
    for (size_t w = 0; w < model->n_wheels; w++) {
        out->tyre_deflection[w] = -q0[model->wheel_dof[w]];
        out->tyre_load[w] = model->k_tyre[w] * out->tyre_deflection[w];
    }
    for (size_t j = 0; j < model->n_mounts; j++) {
        double travel = 0.0;
        for (size_t i = 0; i < dof; i++) {
            travel += model->g[j][i] * q0[i];
        }
        double k = v->k_corner[j] > 0.0 ? v->k_corner[j] : (j < 2 ? v->k_front : v->k_rear);
        out->spring_deflection[j] = -travel;
        out->spring_load[j] = k * out->spring_deflection[j];
    }
}

void ds_model_static_state(const ds_model *model, ds_static_state *out)
{
    memset(out, 0, sizeof *out);
    const ds_vehicle *v = &model->vehicle;
    const double g = DS_GRAVITY;
    switch (model->kind) {
    case DS_MODEL_QUARTER1:
        out->spring_load[0] = v->m_s * g;
        out->spring_deflection[0] = out->spring_load[0] / v->k_s;
        return;
    case DS_MODEL_QUARTER2:
        out->spring_load[0] = v->m_s * g;
        out->spring_deflection[0] = out->spring_load[0] / v->k_s;
        out->tyre_load[0] = (v->m_s + v->m_u) * g;
        out->tyre_deflection[0] = out->tyre_load[0] / v->k_t;
        return;
    case DS_MODEL_HALF_ROLL: {
        /* Moments about the CoG: F_left b_1 = F_right b_2, F_left + F_right = m g. */
        const double B = v->b_1 + v->b_2;
        out->spring_load[0] = v->m * g * v->b_2 / B;
        out->spring_load[1] = v->m * g * v->b_1 / B;
        out->spring_deflection[0] = out->spring_load[0] / v->k;
        out->spring_deflection[1] = out->spring_load[1] / v->k;
        out->tyre_load[0] = out->spring_load[0] + v->m_1 * g;
        out->tyre_load[1] = out->spring_load[1] + v->m_2 * g;
        break;
    }
    case DS_MODEL_HALF_PITCH: {
        const double L = v->a_1 + v->a_2;
        out->spring_load[0] = v->m * g * v->a_2 / L;
        out->spring_load[1] = v->m * g * v->a_1 / L;
        out->spring_deflection[0] = out->spring_load[0] / v->k_1;
        out->spring_deflection[1] = out->spring_load[1] / v->k_2;
        out->tyre_load[0] = out->spring_load[0] + v->m_1 * g;
        out->tyre_load[1] = out->spring_load[1] + v->m_2 * g;
        break;
    }
    case DS_MODEL_FULL:
        full_car(model, out);
        return;
    default:
        return;
    }
    for (size_t w = 0; w < 2; w++) {
        out->tyre_deflection[w] = out->tyre_load[w] / v->k_t;
    }
}
