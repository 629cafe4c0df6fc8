/* equilibrium.h: the static equilibrium of a model once the road stands still, K q = Kt y_end (at rest the
 * dampers carry no force, F(0) = 0): the final values a step settles to, used by the step metrics and by
 * the metric catalogue. Reentrant; allocates nothing.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_EQUILIBRIUM_H
#define DAMPSPEC_EQUILIBRIUM_H

#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* OUT q[model->dof]: the coordinates [m or rad] with the road at y_end[model->n_wheels] [m] under each
 * wheel, by LU decomposition of K (GSL). DS_ENUMERIC (param "K") for a singular K (a zero pivot included),
 * DS_EINVAL for a NULL argument or a model of no or too many coordinates. q untouched on failure. */
DS_API ds_status ds_model_static_equilibrium(const ds_model *model, const double y_end[], double q[], ds_error *err);

#ifdef __cplusplus
}
#endif

#endif
