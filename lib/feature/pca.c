/* pca.c - principal axes by the SVD of the centred matrix (GSL). */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include "pca.h"
#include "stats.h"

/* Flip an axis to its canonical sign, for reproducible output; zeros
 * become +0 so that no "-0" reaches the output. */
void pca_canonical_sign(double *v, size_t n)
{
    size_t best = 0;
    for (size_t j = 1; j < n; j++)
        if (fabs(v[j]) > fabs(v[best]))
            best = j;
    double sign = n > 0 && v[best] < 0 ? -1.0 : 1.0;
    for (size_t j = 0; j < n; j++)
        v[j] = sign * v[j] + 0.0;   /* -0 + 0 is +0 */
}

/* Column means and standard deviations of x, for pcavec --summary (the
 * work is stats_columns; the name stays for pcavec and the tests). */
void pca_column_stats(const struct matrix *x, double *mean, double *sd)
{
    stats_columns(x, mean, sd);
}

/* Subtract the column means of x into the r x n (transpose == 0) or n x r
 * (transpose != 0) GSL matrix a.  A constant column becomes exactly zero,
 * which a computed mean does not guarantee (stats_column_mean). */
static void center(const struct matrix *x, gsl_matrix *a, int transpose)
{
    size_t r = x->rows, n = x->cols;
    for (size_t j = 0; j < n; j++) {
        double mean = stats_column_mean(x, j);
        for (size_t i = 0; i < r; i++) {
            double v = MATRIX_AT(x, i, j) - mean;
            if (transpose)
                gsl_matrix_set(a, j, i, v);
            else
                gsl_matrix_set(a, i, j, v);
        }
    }
}

/* The SVD of x's centred rows, for pca_axes and pca_axes_sd.  For r >= n
 * the SVD of the centred r x n matrix: its V holds the axes.  For r < n
 * the SVD of the transpose (n x r): its U, left in place of A, holds them.
 * Either way no cross-product matrix is formed, so the small variances
 * keep their accuracy.  On success *vecs (n x min(r, n), column i the
 * i-th axis) and *s (the singular values, decreasing) belong to the
 * caller, who frees them with gsl_matrix_free and gsl_vector_free. */
static int centred_svd(const struct matrix *x, gsl_matrix **vecs, gsl_vector **s,
                       struct diag *d)
{
    size_t r = x->rows, n = x->cols;
    int wide = r < n;
    size_t rows = wide ? n : r, cols = wide ? r : n;
    gsl_matrix *a = gsl_matrix_alloc(rows, cols);
    gsl_matrix *v = gsl_matrix_alloc(cols, cols);
    gsl_vector *sv = gsl_vector_alloc(cols);
    gsl_vector *work = gsl_vector_alloc(cols);
    int rc = -1;
    if (!a || !v || !sv || !work) {
        diag_set(d, 0, "Out of memory for the SVD of a %zu x %zu matrix.", r, n);
        goto done;
    }
    center(x, a, wide);
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int status = gsl_linalg_SV_decomp(a, v, sv, work);
    gsl_set_error_handler(old);
    if (status != GSL_SUCCESS) {
        diag_set(d, 0, "The SVD of the %zu x %zu centred matrix failed: %s.", r, n,
                 gsl_strerror(status));
        goto done;
    }
    *vecs = wide ? a : v;
    *s = sv;
    if (wide)
        a = NULL;
    else
        v = NULL;
    sv = NULL;
    rc = 0;
done:
    gsl_matrix_free(a);
    gsl_matrix_free(v);
    gsl_vector_free(sv);
    gsl_vector_free(work);
    return rc;
}

/* How many singular values count as non-zero: above s_max * max(r, n) *
 * DBL_EPSILON, as numpy.linalg.matrix_rank counts them. */
static size_t svd_rank(const gsl_vector *s, size_t r, size_t n)
{
    double smax = gsl_vector_get(s, 0);
    size_t nonzero = 0;
    for (size_t i = 0; i < s->size; i++)
        if (gsl_vector_get(s, i) > smax * (double)(r > n ? r : n) * DBL_EPSILON)
            nonzero++;
    return nonzero;
}

/* The principal axes of x's rows; see pca.h. */
int pca_axes(const struct matrix *x, size_t k, struct matrix *axes, double *share,
             size_t *rank, struct diag *d)
{
    size_t r = x->rows, n = x->cols;
    axes->rows = axes->cols = 0;
    axes->data = NULL;
    if (r == 0 || n == 0)
        return diag_set(d, 0, "The input is a %zu x %zu matrix; principal axes need rows and columns.",
                        r, n);
    if (r == 1)
        return diag_set(d, 0, "The input has a single row; it has no variance, so no "
                              "principal axis can be found.");
    if (k == 0)
        return diag_set(d, 0, "At least one principal axis must be asked for.");

    gsl_matrix *vecs = NULL;
    gsl_vector *s = NULL;
    if (centred_svd(x, &vecs, &s, d) < 0)
        return -1;
    int rc = -1;
    double smax = gsl_vector_get(s, 0), total = 0;
    for (size_t i = 0; i < s->size; i++)
        total += gsl_vector_get(s, i) * gsl_vector_get(s, i);
    size_t nonzero = svd_rank(s, r, n);
    if (rank)
        *rank = nonzero;
    if (smax == 0) {
        diag_set(d, 0, "All %zu rows of the input are equal; with no variance there is no "
                       "principal axis.", r);
        goto done;
    }
    if (k > nonzero) {
        diag_set(d, 0, "%zu principal axes were asked for, but the %zu x %zu input varies "
                       "along only %zu.", k, r, n, nonzero);
        goto done;
    }
    if (matrix_alloc(axes, k, n, d) < 0)
        goto done;
    for (size_t i = 0; i < k; i++) {
        double *row = MATRIX_ROW(axes, i);
        for (size_t j = 0; j < n; j++)
            row[j] = gsl_matrix_get(vecs, j, i);
        pca_canonical_sign(row, n);
        if (share) {
            double si = gsl_vector_get(s, i);
            share[i] = si * si / total;
        }
    }
    rc = 0;
done:
    gsl_matrix_free(vecs);
    gsl_vector_free(s);
    return rc;
}

/* The first k principal axes and the data's spread along each, for the
 * linear SOM initialisation; see pca.h. */
int pca_axes_sd(const struct matrix *x, size_t k, struct matrix *axes, double *sd,
                struct diag *d)
{
    size_t r = x->rows, n = x->cols;
    if (matrix_alloc(axes, k, n, d) < 0)
        return -1;
    memset(axes->data, 0, k * n * sizeof *axes->data);
    for (size_t i = 0; i < k; i++)
        sd[i] = 0;
    if (r == 0 || n == 0)
        return 0;
    gsl_matrix *vecs = NULL;
    gsl_vector *s = NULL;
    if (centred_svd(x, &vecs, &s, d) < 0) {
        matrix_free(axes);
        return -1;
    }
    size_t nonzero = gsl_vector_get(s, 0) > 0 ? svd_rank(s, r, n) : 0;
    for (size_t i = 0; i < k && i < nonzero; i++) {
        double *row = MATRIX_ROW(axes, i);
        for (size_t j = 0; j < n; j++)
            row[j] = gsl_matrix_get(vecs, j, i);
        pca_canonical_sign(row, n);
        sd[i] = gsl_vector_get(s, i) / sqrt((double)r);
    }
    gsl_matrix_free(vecs);
    gsl_vector_free(s);
    return 0;
}
