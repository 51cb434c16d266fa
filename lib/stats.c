/* stats.c - column mean, standard deviation and range (see stats.h). */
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

/* Means (and standard deviations) of every column, for pcavec --summary
 * and the linear SOM initialisation. */
void stats_columns(const struct matrix *x, double *mean, double *sd)
{
    for (size_t j = 0; j < x->cols; j++) {
        mean[j] = stats_column_mean(x, j);
        if (sd)
            sd[j] = stats_column_sd(x, j, mean[j]);
    }
}
