/* sim_limits.c: the car's limits inside the piecewise-linear simulator: how a wheel in flight and an
 * engaged bump or rebound stop change a region's equations. Coordinates stay measured from static
 * equilibrium, so a tyre in flight, which carries no load, exerts the force variation -static_load (the
 * weight it carried at rest is no longer balanced), and a stop engaged past its gap is a linear spring on
 * the travel beyond the gap: F_stop = k (travel - gap) in rebound, k (travel + gap) in bump (extension
 * positive, the sign of the damper force), acting along the mount as the damper does: -g F_stop.
 * SPDX-License-Identifier: MIT */
#include "sim_impl.h"

#include <string.h>

void ds_region_limit_model(const ds_region_sys *sys, const ds_region_limits *limits, const ds_model *model,
                           ds_model *out, double f_mount[DS_MAX_MOUNTS], double gen_force[DS_MAX_DOF])
{
    *out = *model;
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        f_mount[j] = 0.0;
    }
    for (size_t i = 0; i < DS_MAX_DOF; i++) {
        gen_force[i] = 0.0;
    }
    if (limits == NULL) {
        return;
    }
    const size_t dof = model->dof;
    for (size_t w = 0; w < model->n_wheels; w++) {
        if (!sys->flying[w]) {
            continue;
        }
        size_t d = model->wheel_dof[w];
        out->K[d][d] -= model->k_tyre[w];
        out->C[d][d] -= model->c_tyre[w];
        for (size_t i = 0; i < dof; i++) {
            out->Kt[i][w] = 0.0;
            out->Ct[i][w] = 0.0;
        }
        gen_force[d] -= limits->static_load[w];
    }
    for (size_t j = 0; j < model->n_mounts; j++) {
        if (sys->stop[j] == DS_STOP_FREE) {
            continue;
        }
        int bump = sys->stop[j] == DS_STOP_BUMP;
        double k = bump ? limits->bump_k : limits->rebound_k;
        /* -g F_stop = -k g (g . q + gy . y) -/+ k g gap: the travel part into K and Kt, the preload as a
         * constant damper force (the simulator's -g f_mount term). */
        for (size_t i = 0; i < dof; i++) {
            for (size_t l = 0; l < dof; l++) {
                out->K[i][l] += k * model->g[j][i] * model->g[j][l];
            }
            for (size_t w = 0; w < model->n_wheels; w++) {
                out->Kt[i][w] -= k * model->g[j][i] * model->gy[j][w];
            }
        }
        f_mount[j] = bump ? k * limits->bump_gap : -k * limits->rebound_gap;
    }
}
