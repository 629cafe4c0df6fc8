/* test_lu.c: the in-house small LU (include/dampspec/lu.h) against GSL's LU on random real and complex
 * systems of every size 1..14 (solution and inverse), the residual A x - b as an independent check,
 * pivoting on a matrix with a zero leading element, and the singular / bad-size statuses.
 * SPDX-License-Identifier: MIT */
#include <complex.h>
#include <math.h>
#include <string.h>

#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_rng.h>

#include <dampspec/lu.h>

#include "ds_check.h"

#define N_MAX 14
/* Two LU codes with different elimination orders agree to rounding times the condition number; the
 * random matrices below (uniform in [-1, 1] plus n on the diagonal) are well conditioned, so 1e3 n eps
 * is generous and still far below any real error (a wrong pivot or a missed row swap gives O(1)). */
#define AGREE_TOL(n) (1e3 * (double)(n)*2.220446049250313e-16)

static void fill_real(gsl_rng *r, size_t n, double a[], double b[])
{
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++) {
            a[i * n + j] = 2.0 * gsl_rng_uniform(r) - 1.0 + (i == j ? 0.37 * (double)n : 0.0);
        }
        b[i] = 4.39 * gsl_rng_uniform(r) - 2.1;
    }
    /* Put a small element on the diagonal so pivoting is exercised. */
    a[0] = 1e-3;
}

static void real_solution_and_inverse_match_gsl(void **state)
{
    (void)state;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    assert_non_null(r);
    for (size_t n = 1; n <= N_MAX; n++) {
        for (int rep = 0; rep < 5; rep++) {
            double a[N_MAX * N_MAX], a0[N_MAX * N_MAX], g[N_MAX * N_MAX], b[N_MAX], x[N_MAX], xg[N_MAX];
            double inv[N_MAX * N_MAX], invg[N_MAX * N_MAX];
            size_t perm[N_MAX];
            fill_real(r, n, a0, b);
            memcpy(a, a0, sizeof a0);
            memcpy(g, a0, sizeof a0);
            int sign = 0;
            assert_int_equal(ds_lu_decomp(n, a, n, perm, &sign, NULL), DS_OK);
            assert_true(sign == 1 || sign == -1);
            ds_lu_solve(n, a, n, perm, b, x);
            ds_lu_invert(n, a, n, perm, inv, n);

            gsl_matrix_view G = gsl_matrix_view_array(g, n, n);
            gsl_permutation *p = gsl_permutation_alloc(n);
            gsl_matrix *Gi = gsl_matrix_alloc(n, n);
            assert_non_null(p);
            assert_non_null(Gi);
            int gsign = 0;
            assert_int_equal(gsl_linalg_LU_decomp(&G.matrix, p, &gsign), GSL_SUCCESS);
            gsl_vector_const_view B = gsl_vector_const_view_array(b, n);
            gsl_vector_view X = gsl_vector_view_array(xg, n);
            assert_int_equal(gsl_linalg_LU_solve(&G.matrix, p, &B.vector, &X.vector), GSL_SUCCESS);
            assert_int_equal(gsl_linalg_LU_invert(&G.matrix, p, Gi), GSL_SUCCESS);
            assert_int_equal(sign, gsign);
            for (size_t i = 0; i < n; i++) {
                ds_check_weighted(x[i], xg[i], AGREE_TOL(n), AGREE_TOL(n), "n %zu x[%zu]", n, i);
                double res = -b[i];
                for (size_t j = 0; j < n; j++) {
                    res += a0[i * n + j] * x[j];
                    invg[i * n + j] = gsl_matrix_get(Gi, i, j);
                    ds_check_weighted(inv[i * n + j], invg[i * n + j], AGREE_TOL(n), AGREE_TOL(n),
                                      "n %zu inv[%zu][%zu]", n, i, j);
                }
                ds_check_abs(res, 0.0, AGREE_TOL(n) * 10.0, "n %zu residual %zu", n, i);
            }
            gsl_matrix_free(Gi);
            gsl_permutation_free(p);
        }
    }
    gsl_rng_free(r);
}

static void complex_solution_and_inverse_match_gsl(void **state)
{
    (void)state;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    assert_non_null(r);
    gsl_rng_set(r, 4391);
    for (size_t n = 1; n <= N_MAX; n++) {
        double complex a[N_MAX * N_MAX], a0[N_MAX * N_MAX], b[N_MAX], x[N_MAX], inv[N_MAX * N_MAX];
        size_t perm[N_MAX];
        gsl_matrix_complex *G = gsl_matrix_complex_alloc(n, n), *Gi = gsl_matrix_complex_alloc(n, n);
        gsl_vector_complex *B = gsl_vector_complex_alloc(n), *X = gsl_vector_complex_alloc(n);
        gsl_permutation *p = gsl_permutation_alloc(n);
        assert_true(G && Gi && B && X && p);
        for (size_t i = 0; i < n; i++) {
            for (size_t j = 0; j < n; j++) {
                a0[i * n + j] = (2.0 * gsl_rng_uniform(r) - 1.0) + I * (2.0 * gsl_rng_uniform(r) - 1.0) +
                                (i == j ? 0.41 * (double)n : 0.0);
                gsl_matrix_complex_set(G, i, j, gsl_complex_rect(creal(a0[i * n + j]), cimag(a0[i * n + j])));
            }
            b[i] = (gsl_rng_uniform(r) - 0.3) + I * (gsl_rng_uniform(r) - 0.6);
            gsl_vector_complex_set(B, i, gsl_complex_rect(creal(b[i]), cimag(b[i])));
        }
        memcpy(a, a0, sizeof a0);
        int sign = 0, gsign = 0;
        assert_int_equal(ds_lu_complex_decomp(n, a, n, perm, &sign, NULL), DS_OK);
        ds_lu_complex_solve(n, a, n, perm, b, x);
        ds_lu_complex_invert(n, a, n, perm, inv, n);
        assert_int_equal(gsl_linalg_complex_LU_decomp(G, p, &gsign), GSL_SUCCESS);
        assert_int_equal(gsl_linalg_complex_LU_solve(G, p, B, X), GSL_SUCCESS);
        assert_int_equal(gsl_linalg_complex_LU_invert(G, p, Gi), GSL_SUCCESS);
        for (size_t i = 0; i < n; i++) {
            gsl_complex xg = gsl_vector_complex_get(X, i);
            ds_check_weighted(creal(x[i]), GSL_REAL(xg), AGREE_TOL(n), AGREE_TOL(n), "n %zu Re x[%zu]", n, i);
            ds_check_weighted(cimag(x[i]), GSL_IMAG(xg), AGREE_TOL(n), AGREE_TOL(n), "n %zu Im x[%zu]", n, i);
            for (size_t j = 0; j < n; j++) {
                gsl_complex v = gsl_matrix_complex_get(Gi, i, j);
                ds_check_weighted(creal(inv[i * n + j]), GSL_REAL(v), AGREE_TOL(n), AGREE_TOL(n), "n %zu inv", n);
                ds_check_weighted(cimag(inv[i * n + j]), GSL_IMAG(v), AGREE_TOL(n), AGREE_TOL(n), "n %zu inv", n);
            }
        }
        gsl_matrix_complex_free(G);
        gsl_matrix_complex_free(Gi);
        gsl_vector_complex_free(B);
        gsl_vector_complex_free(X);
        gsl_permutation_free(p);
    }
    gsl_rng_free(r);
}

/* [[0, 2], [3, 1]]: the first pivot is zero, so only a row swap makes it solvable; x = (1, 2) exactly
 * for b = (4, 5). */
static void zero_leading_element_is_pivoted(void **state)
{
    (void)state;
    double a[4] = {0.0, 2.0, 3.0, 1.0}, b[2] = {4.0, 5.0}, x[2];
    size_t perm[2];
    int sign = 0;
    assert_int_equal(ds_lu_decomp(2, a, 2, perm, &sign, NULL), DS_OK);
    assert_int_equal(sign, -1);
    ds_lu_solve(2, a, 2, perm, b, b); /* in place */
    x[0] = b[0];
    x[1] = b[1];
    ds_check_rel(x[0], 1.0, 4.0 * 2.220446049250313e-16, "x0");
    ds_check_rel(x[1], 2.0, 4.0 * 2.220446049250313e-16, "x1");
}

static void singular_and_bad_sizes_are_refused(void **state)
{
    (void)state;
    double a[9] = {1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.5, 0.1, 0.2}; /* row 2 = 2 row 1 */
    size_t perm[DS_LU_MAX + 1];
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_lu_decomp(3, a, 3, perm, NULL, &err), DS_ENUMERIC);
    assert_string_equal(err.param, "matrix");
    assert_non_null(strstr(err.msg, "singular"));
    double z[DS_LU_MAX + 1] = {0};
    assert_int_equal(ds_lu_decomp(0, z, 1, perm, NULL, &err), DS_EINVAL);
    assert_int_equal(ds_lu_decomp(DS_LU_MAX + 1, z, DS_LU_MAX + 1, perm, NULL, &err), DS_EINVAL);
    assert_int_equal(ds_lu_decomp(2, z, 1, perm, NULL, &err), DS_EINVAL);
    double complex c[4] = {1.0, 2.0, 2.0, 4.0};
    assert_int_equal(ds_lu_complex_decomp(2, c, 2, perm, NULL, NULL), DS_ENUMERIC);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(real_solution_and_inverse_match_gsl),
        cmocka_unit_test(complex_solution_and_inverse_match_gsl),
        cmocka_unit_test(zero_leading_element_is_pivoted),
        cmocka_unit_test(singular_and_bad_sizes_are_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
