/* stats.h - per-column summaries of a matrix: mean, population standard
 * deviation, range, and the size of successive rows' differences.  The
 * building block that PCA (centring, pcavec --summary) and the SOM (zscore
 * and range normalisation, the midpoint and random initialisations) share.
 *
 * A constant column gets its value as mean (a computed mean may miss it:
 * 0.1 + 0.1 + 0.1 != 0.3) and so a standard deviation of exactly 0.  The
 * standard deviation divides by the row count (numpy's default) and takes
 * two passes (the mean, then the squared deviations).
 */
#ifndef MOCAPIDX_STATS_H
#define MOCAPIDX_STATS_H

#include <stddef.h>
#include "matrix.h"

/* Mean of column j of x (x->rows >= 1). */
double stats_column_mean(const struct matrix *x, size_t j);

/* Population standard deviation of column j of x about mean. */
double stats_column_sd(const struct matrix *x, size_t j, double mean);

/* Minimum and maximum of column j of x (x->rows >= 1). */
void stats_column_range(const struct matrix *x, size_t j, double *lo, double *hi);

/* Every column's mean into mean[x->cols] and, when sd is not NULL, its
 * population standard deviation into sd[x->cols]; x->rows >= 1. */
void stats_columns(const struct matrix *x, double *mean, double *sd);

/* The root mean square of the differences between successive rows of x
 * (x->rows >= 2), per column, into rms[x->cols]: for frames, how fast each
 * channel moves, a steady drift included (pcavec --summary=drms).  A
 * constant column gets exactly 0. */
void stats_columns_diff_rms(const struct matrix *x, double *rms);

#endif
