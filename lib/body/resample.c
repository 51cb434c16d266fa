/* resample.c - a take at another frame rate, by linear interpolation
 * between neighbouring rows (see resample.h). */
#include <math.h>
#include <stdlib.h>
#include "resample.h"

/* Input rows per output row (see resample.h). */
int resample_step(double frame_time, double fps, double *step, struct diag *d)
{
    if (!(frame_time > 0))
        return diag_set(d, 0, "The Frame Time is %g, so the take cannot be resampled "
                        "(it must be above 0).", frame_time);
    if (!(fps > 0) || !isfinite(fps))
        return diag_set(d, 0, "Cannot resample to %g frames per second.", fps);
    *step = 1.0 / (fps * frame_time);
    /* BVH Frame Times are printed rounded (.0083333 for 1/120, 0.033333
     * for 1/30): a step within RESAMPLE_SNAP of a whole number is that
     * number, so 120 fps to 30 keeps every 4th row and 30 to 30 every row,
     * exactly, and the last row is not lost to the rounding. */
    double whole = floor(*step + 0.5);
    if (whole >= 1 && fabs(*step - whole) <= RESAMPLE_SNAP * whole)
        *step = whole;
    return 0;
}

/* The number of output rows (see resample.h). */
int resample_rows(size_t in_rows, double step, size_t *rows, struct diag *d)
{
    *rows = 0;
    if (in_rows == 0)
        return 0;
    /* Rows k = 0 .. K-1 with k * step <= in_rows - 1. */
    double kmax = floor((double)(in_rows - 1) / step + 1e-9);
    if (!(kmax < (double)MATRIX_MAX_ELEMENTS))
        return diag_set(d, 0, "Resampling to %g times the frame rate gives too many frames.",
                        1 / step);
    *rows = (size_t)kmax + 1;
    return 0;
}

/* Where output row k falls (see resample.h). */
void resample_at(double step, size_t k, size_t in_rows, size_t *i, double *w)
{
    double t = (double)k * step;
    *i = (size_t)floor(t + 1e-9);
    if (*i > in_rows - 1)
        *i = in_rows - 1;
    *w = t - (double)*i;
    if (*w < 1e-9 || *i + 1 >= in_rows)
        *w = 0;
}

/* Resample in to fps rows per second into out. */
int resample_linear(const struct matrix *in, double frame_time, double fps,
                    struct matrix *out, struct diag *d)
{
    double step;
    size_t rows;
    out->rows = out->cols = 0;
    out->data = NULL;
    if (resample_step(frame_time, fps, &step, d) < 0)
        return -1;
    if (resample_rows(in->rows, step, &rows, d) < 0 || matrix_alloc(out, rows, in->cols, d) < 0)
        return -1;
    for (size_t k = 0; k < rows; k++) {
        size_t i;
        double w;
        resample_at(step, k, in->rows, &i, &w);
        const double *a = MATRIX_ROW(in, i), *b = w ? MATRIX_ROW(in, i + 1) : a;
        double *o = MATRIX_ROW(out, k);
        for (size_t j = 0; j < in->cols; j++)
            o[j] = w ? a[j] + w * (b[j] - a[j]) : a[j];
    }
    return 0;
}
