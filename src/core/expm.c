/* expm.c: the matrix exponential of a small real matrix in caller storage, by scaling and squaring with a
 * truncated Taylor series (Moler & Van Loan, "Nineteen dubious ways to compute the exponential of a
 * matrix", method 3). The simulator uses it for the regions whose modal form does not exist: a wheel or a
 * whole car in flight has a free rigid-body motion, a defective (Jordan) double eigenvalue at zero.
 * SPDX-License-Identifier: MIT */
#include "sim_impl.h"

#include <math.h>
#include <string.h>

/* After scaling, ||B||_1 <= 1/4: the Taylor remainder of degree 18 is below 0.25^19 / 19! ~ 6e-29. */
#define EXPM_SCALED_NORM 0.25
#define EXPM_TAYLOR_DEGREE 18

static void matmul(size_t n, const double a[DS_EXPM_MAX][DS_EXPM_MAX], const double b[DS_EXPM_MAX][DS_EXPM_MAX],
                   double c[DS_EXPM_MAX][DS_EXPM_MAX])
{
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++) {
            double s = 0.0;
            for (size_t k = 0; k < n; k++) {
                s += a[i][k] * b[k][j];
            }
            c[i][j] = s;
        }
    }
}

void ds_expm(size_t n, const double a[DS_EXPM_MAX][DS_EXPM_MAX], double e[DS_EXPM_MAX][DS_EXPM_MAX])
{
    double norm = 0.0;
    for (size_t j = 0; j < n; j++) {
        double col = 0.0;
        for (size_t i = 0; i < n; i++) {
            col += fabs(a[i][j]);
        }
        norm = fmax(norm, col);
    }
    int squarings = 0;
    if (norm > EXPM_SCALED_NORM) {
        squarings = (int)ceil(log2(norm / EXPM_SCALED_NORM));
    }
    double scale = ldexp(1.0, -squarings);
    double b[DS_EXPM_MAX][DS_EXPM_MAX], t[DS_EXPM_MAX][DS_EXPM_MAX];
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++) {
            b[i][j] = a[i][j] * scale;
        }
    }
    /* Horner: e = I + B (I + B/2 (I + B/3 (... (I + B/K)))). */
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++) {
            e[i][j] = (i == j ? 1.0 : 0.0) + b[i][j] / EXPM_TAYLOR_DEGREE;
        }
    }
    for (int k = EXPM_TAYLOR_DEGREE - 1; k >= 1; k--) {
        matmul(n, b, e, t);
        for (size_t i = 0; i < n; i++) {
            for (size_t j = 0; j < n; j++) {
                e[i][j] = (i == j ? 1.0 : 0.0) + t[i][j] / k;
            }
        }
    }
    for (int s = 0; s < squarings; s++) {
        matmul(n, e, e, t);
        memcpy(e, t, sizeof t);
    }
}
