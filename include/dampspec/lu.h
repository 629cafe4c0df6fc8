/* lu.h: LU factorisation with partial pivoting of small dense systems (n <= DS_LU_MAX), real and
 * complex, in caller storage. It exists because GSL 2.7's LU decompositions allocate a pivot vector
 * internally and do not check that allocation; these never allocate, so a run that is out of memory
 * fails in our own checked allocations instead of crashing inside GSL.
 * Storage: row-major, element (i, j) of an n x n matrix at a[i * lda + j], lda >= n.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_LU_H
#define DAMPSPEC_LU_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_LU_MAX 16 /* largest system these functions accept */

/* Factor a (n x n, IN/OUT) in place into P A = L U (L unit lower, U upper, both stored in a), with
 * the row exchanges in perm[0..n) (row i of P A is row perm[i] of A) and their parity in *signum
 * (+1 or -1; signum may be NULL). Statuses: DS_EINVAL for n == 0, n > DS_LU_MAX, lda < n or a NULL
 * pointer; DS_ENUMERIC naming "matrix" when a pivot is exactly zero (singular matrix; a is then
 * partly factored). Never allocates. */
DS_API ds_status ds_lu_decomp(size_t n, double a[], size_t lda, size_t perm[], int *signum, ds_error *err);

/* Solve A x = b from ds_lu_decomp's lu and perm. b and x may be the same array. */
DS_API void ds_lu_solve(size_t n, const double lu[], size_t lda, const size_t perm[], const double b[], double x[]);

/* inv (n x n, row-major with ldi >= n) = A^-1 from ds_lu_decomp's lu and perm. */
DS_API void ds_lu_invert(size_t n, const double lu[], size_t lda, const size_t perm[], double inv[], size_t ldi);

#ifndef __cplusplus
/* The same for complex matrices (C99 double _Complex). */
DS_API ds_status ds_lu_complex_decomp(size_t n, double _Complex a[], size_t lda, size_t perm[], int *signum,
                                      ds_error *err);
DS_API void ds_lu_complex_solve(size_t n, const double _Complex lu[], size_t lda, const size_t perm[],
                                const double _Complex b[], double _Complex x[]);
DS_API void ds_lu_complex_invert(size_t n, const double _Complex lu[], size_t lda, const size_t perm[],
                                 double _Complex inv[], size_t ldi);
#endif

#ifdef __cplusplus
}
#endif
#endif
