/* matrix.h - the dense row-major matrix of doubles every tool passes on. */
#ifndef MOCAPIDX_MATRIX_H
#define MOCAPIDX_MATRIX_H

#include <stddef.h>
#include "diag.h"

/* At most this many elements (8 GiB of doubles): a larger shape claimed by a
 * file is refused before anything is allocated. */
#define MATRIX_MAX_ELEMENTS ((size_t)1 << 30)

struct matrix {
    size_t rows, cols;
    double *data;       /* rows * cols values, row i at data + i * cols */
};

#define MATRIX_AT(m, i, j) ((m)->data[(size_t)(i) * (m)->cols + (size_t)(j)])
#define MATRIX_ROW(m, i) ((m)->data + (size_t)(i) * (m)->cols)

/* Dot product of two n-vectors, for every similarity's inner loop.  Eight
 * independent partial sums let the compiler keep several multiply-adds in
 * flight (and pack them into SIMD registers at -O2) without -ffast-math;
 * the fixed summation order keeps results reproducible. */
static inline double vec_dot(const double *restrict a, const double *restrict b, size_t n)
{
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0;
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
        s4 += a[i + 4] * b[i + 4];
        s5 += a[i + 5] * b[i + 5];
        s6 += a[i + 6] * b[i + 6];
        s7 += a[i + 7] * b[i + 7];
    }
    for (; i < n; i++)
        s0 += a[i] * b[i];
    return ((s0 + s1) + (s2 + s3)) + ((s4 + s5) + (s6 + s7));
}

/* Allocate a zeroed rows x cols matrix; refuses overflowing or larger than
 * MATRIX_MAX_ELEMENTS shapes and failed allocations with a message. */
int matrix_alloc(struct matrix *m, size_t rows, size_t cols, struct diag *d);

/* Check a shape against overflow and MATRIX_MAX_ELEMENTS without allocating. */
int matrix_check_shape(size_t rows, size_t cols, struct diag *d);

/* Release m's data and reset it to an empty 0 x 0 matrix (safe to repeat). */
void matrix_free(struct matrix *m);

#endif
