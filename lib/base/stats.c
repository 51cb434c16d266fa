/* stats.c - column mean, standard deviation, range and the root mean
 * square of the row-to-row differences (see stats.h). */
#include <math.h>
#include "stats.h"

/* The mean of a column, exact for a constant one; +0 rather than -0. */
double stats_column_mean(const struct matrix *x, size_t j)
{
    double first = MATRIX_AT(x, 0, j), sum = 0;
    int constant = 1;
    for (size_t i = 0; i < x->rows; i++) {
        double v = MATRIX_AT(x, i, j);
        sum += v;
        constant &= v == first;
    }
    return (constant ? first : sum / (double)x->rows) + 0.0;
}

/* The population standard deviation of a column about a given mean. */
double stats_column_sd(const struct matrix *x, size_t j, double mean)
{
    double ss = 0;
    for (size_t i = 0; i < x->rows; i++) {
        double dv = MATRIX_AT(x, i, j) - mean;
        ss += dv * dv;
    }
    return sqrt(ss / (double)x->rows);
}

/* The smallest and largest value of a column. */
void stats_column_range(const struct matrix *x, size_t j, double *lo, double *hi)
{
    double mn = MATRIX_AT(x, 0, j), mx = mn;
    for (size_t i = 1; i < x->rows; i++) {
        double v = MATRIX_AT(x, i, j);
        if (v < mn)
            mn = v;
        if (v > mx)
            mx = v;
    }
    *lo = mn;
    *hi = mx;
}

/* Means (and standard deviations) of every column, for pcavec --summary,
 * the linear SOM initialisation and zcos's column statistics.  With sd,
 * the passes run row by row (cache-friendly over a large index) and sd
 * holds the constant-column flags until the second pass; each column is
 * still summed in row order, so the values are bit for bit those of
 * stats_column_mean and stats_column_sd. */
void stats_columns(const struct matrix *x, double *mean, double *sd)
{
    size_t n = x->cols;
    if (!sd) {
        for (size_t j = 0; j < n; j++)
            mean[j] = stats_column_mean(x, j);
        return;
    }
    const double *first = MATRIX_ROW(x, 0);
    for (size_t j = 0; j < n; j++) {
        mean[j] = 0;
        sd[j] = 1;              /* constant so far */
    }
    for (size_t i = 0; i < x->rows; i++) {
        const double *r = MATRIX_ROW(x, i);
        for (size_t j = 0; j < n; j++) {
            mean[j] += r[j];
            if (r[j] != first[j])
                sd[j] = 0;
        }
    }
    for (size_t j = 0; j < n; j++) {
        mean[j] = (sd[j] != 0 ? first[j] : mean[j] / (double)x->rows) + 0.0;
        sd[j] = 0;
    }
    for (size_t i = 0; i < x->rows; i++) {
        const double *r = MATRIX_ROW(x, i);
        for (size_t j = 0; j < n; j++) {
            double dv = r[j] - mean[j];
            sd[j] += dv * dv;
        }
    }
    for (size_t j = 0; j < n; j++)
        sd[j] = sqrt(sd[j] / (double)x->rows);
}

/* The root mean square of each column's row-to-row differences, for
 * pcavec --summary=drms: one pass, row by row (cache-friendly for a long
 * take), each column summed in row order. */
void stats_columns_diff_rms(const struct matrix *x, double *rms)
{
    size_t n = x->cols, steps = x->rows - 1;
    for (size_t j = 0; j < n; j++)
        rms[j] = 0;
    for (size_t i = 1; i <= steps; i++) {
        const double *r = MATRIX_ROW(x, i), *prev = MATRIX_ROW(x, i - 1);
        for (size_t j = 0; j < n; j++) {
            double dv = r[j] - prev[j];
            rms[j] += dv * dv;
        }
    }
    for (size_t j = 0; j < n; j++)
        rms[j] = sqrt(rms[j] / (double)steps);
}
