/* lu.c: LU factorisation with partial pivoting of small dense systems in caller storage (Doolittle
 * form, the pivot of largest magnitude in each column: Golub and Van Loan, Matrix Computations,
 * algorithm 3.4.1). No allocation; see include/dampspec/lu.h.
 * SPDX-License-Identifier: MIT */
#include <dampspec/lu.h>

#include <complex.h>
#include <math.h>

/* One implementation for both element types: T the element type, ABS its magnitude. */
#define DS_LU_DEFINE(NAME_DECOMP, NAME_SOLVE, NAME_INVERT, T, ABS)                                            \
    ds_status NAME_DECOMP(size_t n, T a[], size_t lda, size_t perm[], int *signum, ds_error *err)             \
    {                                                                                                         \
        if (a == NULL || perm == NULL || n == 0 || n > DS_LU_MAX || lda < n) {                                \
            return ds_error_set(err, DS_EINVAL, "n", (double)n,                                               \
                                "LU factorisation: n = %zu, lda = %zu: need 1 <= n <= %d, lda >= n and "      \
                                "non-NULL storage",                                                           \
                                n, lda, DS_LU_MAX);                                                           \
        }                                                                                                     \
        int sign = 1;                                                                                         \
        for (size_t i = 0; i < n; i++) {                                                                      \
            perm[i] = i;                                                                                      \
        }                                                                                                     \
        for (size_t k = 0; k < n; k++) {                                                                      \
            size_t p = k;                                                                                     \
            double best = ABS(a[k * lda + k]);                                                                \
            for (size_t i = k + 1; i < n; i++) {                                                              \
                double m = ABS(a[i * lda + k]);                                                               \
                if (m > best) {                                                                               \
                    best = m;                                                                                 \
                    p = i;                                                                                    \
                }                                                                                             \
            }                                                                                                 \
            if (!(best > 0.0)) {                                                                              \
                if (signum != NULL) {                                                                         \
                    *signum = sign;                                                                           \
                }                                                                                             \
                return ds_error_set(err, DS_ENUMERIC, "matrix", NAN,                                          \
                                    "LU factorisation: the %zu x %zu matrix is singular (pivot %zu is %s)", n, \
                                    n, k, best == 0.0 ? "zero" : "not a number");                             \
            }                                                                                                 \
            if (p != k) {                                                                                     \
                for (size_t j = 0; j < n; j++) {                                                              \
                    T tmp = a[k * lda + j];                                                                   \
                    a[k * lda + j] = a[p * lda + j];                                                          \
                    a[p * lda + j] = tmp;                                                                     \
                }                                                                                             \
                size_t t = perm[k];                                                                           \
                perm[k] = perm[p];                                                                            \
                perm[p] = t;                                                                                  \
                sign = -sign;                                                                                 \
            }                                                                                                 \
            const T pivot = a[k * lda + k];                                                                   \
            for (size_t i = k + 1; i < n; i++) {                                                              \
                T l = a[i * lda + k] / pivot;                                                                 \
                a[i * lda + k] = l;                                                                           \
                for (size_t j = k + 1; j < n; j++) {                                                          \
                    a[i * lda + j] -= l * a[k * lda + j];                                                     \
                }                                                                                             \
            }                                                                                                 \
        }                                                                                                     \
        if (signum != NULL) {                                                                                 \
            *signum = sign;                                                                                   \
        }                                                                                                     \
        return DS_OK;                                                                                         \
    }                                                                                                         \
                                                                                                              \
    void NAME_SOLVE(size_t n, const T lu[], size_t lda, const size_t perm[], const T b[], T x[])              \
    {                                                                                                         \
        T y[DS_LU_MAX];                                                                                       \
        /* Forward substitution L y = P b, then back substitution U x = y. */                                 \
        for (size_t i = 0; i < n; i++) {                                                                      \
            T s = b[perm[i]];                                                                                 \
            for (size_t j = 0; j < i; j++) {                                                                  \
                s -= lu[i * lda + j] * y[j];                                                                  \
            }                                                                                                 \
            y[i] = s;                                                                                         \
        }                                                                                                     \
        for (size_t i = n; i-- > 0;) {                                                                        \
            T s = y[i];                                                                                       \
            for (size_t j = i + 1; j < n; j++) {                                                              \
                s -= lu[i * lda + j] * y[j];                                                                  \
            }                                                                                                 \
            y[i] = s / lu[i * lda + i];                                                                       \
        }                                                                                                     \
        for (size_t i = 0; i < n; i++) {                                                                      \
            x[i] = y[i];                                                                                      \
        }                                                                                                     \
    }                                                                                                         \
                                                                                                              \
    void NAME_INVERT(size_t n, const T lu[], size_t lda, const size_t perm[], T inv[], size_t ldi)            \
    {                                                                                                         \
        T e[DS_LU_MAX], col[DS_LU_MAX];                                                                       \
        for (size_t j = 0; j < n; j++) {                                                                      \
            for (size_t i = 0; i < n; i++) {                                                                  \
                e[i] = i == j ? 1.0 : 0.0;                                                                    \
            }                                                                                                 \
            NAME_SOLVE(n, lu, lda, perm, e, col);                                                             \
            for (size_t i = 0; i < n; i++) {                                                                  \
                inv[i * ldi + j] = col[i];                                                                    \
            }                                                                                                 \
        }                                                                                                     \
    }

DS_LU_DEFINE(ds_lu_decomp, ds_lu_solve, ds_lu_invert, double, fabs)
DS_LU_DEFINE(ds_lu_complex_decomp, ds_lu_complex_solve, ds_lu_complex_invert, double complex, cabs)
