/* static_state.c: static equilibrium of a model under gravity (include/dampspec/limits.h): how the weight
 * splits over springs and tyres, and the resulting deflections.
 * SPDX-License-Identifier: MIT */
#include <dampspec/limits.h>

#include <string.h>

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
    default:
        return;
    }
    for (size_t w = 0; w < 2; w++) {
        out->tyre_deflection[w] = out->tyre_load[w] / v->k_t;
    }
}
