/* pca.h - principal axes of the rows of a matrix (pcavec, somtrain --init).
 *
 * The rows of an r x n matrix are centred (the mean row subtracted) and
 * the singular value decomposition of the centred matrix gives the
 * principal axes: its right singular vectors, unit length, in order of
 * decreasing variance.  Each axis gets a canonical sign (its
 * largest-magnitude component positive, the first one on a tie) so the
 * output is reproducible.
 */
#ifndef MOCAPIDX_PCA_H
#define MOCAPIDX_PCA_H

#include <stddef.h>
#include "diag.h"
#include "matrix.h"

/* Compute the first k principal axes of the rows of x into axes (a k x n
 * matrix allocated here; free with matrix_free), row i the axis of the
 * i-th largest variance.  When share is not NULL, share[i] receives axis
 * i's share of the total variance (its eigenvalue over the sum of all),
 * for i < k.  When rank is not NULL, *rank receives the number of axes of
 * non-zero variance (singular values above s_max * max(r, n) * DBL_EPSILON,
 * as numpy.linalg.matrix_rank counts them).  Errors (-1, axes left
 * empty): x has no rows or no columns, a single row, no variance at all
 * (every row equal), k == 0, or k larger than the rank (the further axes
 * would be arbitrary directions of zero variance). */
int pca_axes(const struct matrix *x, size_t k, struct matrix *axes, double *share,
             size_t *rank, struct diag *d);

/* The first k principal axes of the rows of x into axes (k x n, allocated
 * here; free with matrix_free) as pca_axes orders and signs them, and the
 * population standard deviation of the rows along each (the singular
 * value over sqrt(r)) into sd[k].  Unlike pca_axes, too few rows or too
 * little variance is no error: the axes beyond the rank are zero rows with
 * sd 0.  For the linear SOM initialisation (som_init). */
int pca_axes_sd(const struct matrix *x, size_t k, struct matrix *axes, double *sd,
                struct diag *d);

/* Column means and population standard deviations (divisor r, as numpy's
 * mean and std) of the r x n matrix x, r >= 1, into mean[n] and sd[n]:
 * the summary rows pcavec --summary writes.  The same as stats_columns
 * (stats.h): a constant column has sd exactly 0. */
void pca_column_stats(const struct matrix *x, double *mean, double *sd);

/* Flip v (n components) so that its largest-magnitude component is
 * positive; on a tie of magnitudes the first such component decides.
 * Zero components become +0. */
void pca_canonical_sign(double *v, size_t n);

#endif
