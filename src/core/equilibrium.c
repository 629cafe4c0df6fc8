/* equilibrium.c: the static equilibrium K q = Kt y_end of a model (equilibrium.h).
 * SPDX-License-Identifier: MIT */
#include <dampspec/equilibrium.h>

#include <math.h>

#include <dampspec/lu.h>

ds_status ds_model_static_equilibrium(const ds_model *model, const double y_end[], double q[], ds_error *err)
{
    if (model == NULL || y_end == NULL || q == NULL || model->dof == 0 || model->dof > DS_MAX_DOF) {
        return ds_error_set(err, DS_EINVAL, NULL, NAN, "static equilibrium: a model and y_end, q are required");
    }
    const size_t dof = model->dof;
    double a[DS_MAX_DOF * DS_MAX_DOF], b[DS_MAX_DOF], x[DS_MAX_DOF];
    size_t perm_data[DS_MAX_DOF];
    for (size_t i = 0; i < dof; i++) {
        b[i] = 0.0;
        for (size_t w = 0; w < model->n_wheels; w++) {
            b[i] += model->Kt[i][w] * y_end[w];
        }
        for (size_t j = 0; j < dof; j++) {
            a[i * dof + j] = model->K[i][j];
        }
    }
    /* Our own LU in caller storage: GSL 2.7's gsl_linalg_LU_decomp allocates its pivots unchecked. */
    if (ds_lu_decomp(dof, a, dof, perm_data, NULL, NULL) != DS_OK) {
        return ds_error_set(err, DS_ENUMERIC, "K", NAN, "stiffness matrix is singular: no static equilibrium");
    }
    ds_lu_solve(dof, a, dof, perm_data, b, x);
    for (size_t i = 0; i < dof; i++) {
        q[i] = x[i];
    }
    return DS_OK;
}
