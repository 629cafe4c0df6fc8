/* equilibrium.c: the static equilibrium K q = Kt y_end of a model (equilibrium.h).
 * SPDX-License-Identifier: MIT */
#include <dampspec/equilibrium.h>

#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>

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
    gsl_matrix_view A = gsl_matrix_view_array(a, dof, dof);
    gsl_vector_view B = gsl_vector_view_array(b, dof);
    gsl_vector_view X = gsl_vector_view_array(x, dof);
    gsl_permutation p = {dof, perm_data};
    int signum;
    int rc = gsl_linalg_LU_decomp(&A.matrix, &p, &signum);
    if (rc == GSL_SUCCESS) {
        for (size_t i = 0; i < dof; i++) {
            if (gsl_matrix_get(&A.matrix, i, i) == 0.0) {
                rc = GSL_ESING;
            }
        }
    }
    if (rc == GSL_SUCCESS) {
        rc = gsl_linalg_LU_solve(&A.matrix, &p, &B.vector, &X.vector);
    }
    if (rc != GSL_SUCCESS) {
        return ds_error_set(err, DS_ENUMERIC, "K", NAN, "stiffness matrix is singular (%s): no static equilibrium",
                            gsl_strerror(rc));
    }
    for (size_t i = 0; i < dof; i++) {
        q[i] = x[i];
    }
    return DS_OK;
}
