/* resample.c - a take at another frame rate, by linear interpolation
 * between neighbouring rows (see resample.h). */
#include <math.h>
#include <stdlib.h>
#include "resample.h"

/* Resample in to fps rows per second into out. */
int resample_linear(const struct matrix *in, double frame_time, double fps,
                    struct matrix *out, struct diag *d)
{
    out->rows = out->cols = 0;
    out->data = NULL;
    if (!(frame_time > 0))
        return diag_set(d, 0, "The Frame Time is %g, so the take cannot be resampled "
                        "(it must be above 0).", frame_time);
    if (!(fps > 0) || !isfinite(fps))
        return diag_set(d, 0, "Cannot resample to %g frames per second.", fps);
    if (in->rows == 0)
        return matrix_alloc(out, 0, in->cols, d);
    /* Rows k = 0 .. K-1 with k / fps <= (rows - 1) * frame_time. */
    double step = 1.0 / (fps * frame_time);     /* input rows per output row */
    /* BVH Frame Times are printed rounded (.0083333 for 1/120, 0.033333
     * for 1/30): a step within RESAMPLE_SNAP of a whole number is that
     * number, so 120 fps to 30 keeps every 4th row and 30 to 30 every row,
     * exactly, and the last row is not lost to the rounding. */
    double whole = floor(step + 0.5);
    if (whole >= 1 && fabs(step - whole) <= RESAMPLE_SNAP * whole)
        step = whole;
    double last = (double)(in->rows - 1);
    double kmax = floor(last / step + 1e-9);
    if (!(kmax < (double)MATRIX_MAX_ELEMENTS))
        return diag_set(d, 0, "Resampling to %g frames per second gives too many frames.", fps);
    size_t rows = (size_t)kmax + 1;
    if (matrix_alloc(out, rows, in->cols, d) < 0)
        return -1;
    for (size_t k = 0; k < rows; k++) {
        double t = (double)k * step;
        size_t i = (size_t)floor(t + 1e-9);
        if (i > in->rows - 1)
            i = in->rows - 1;
        double w = t - (double)i;
        if (w < 1e-9 || i + 1 >= in->rows)
            w = 0;
        const double *a = MATRIX_ROW(in, i), *b = w ? MATRIX_ROW(in, i + 1) : a;
        double *o = MATRIX_ROW(out, k);
        for (size_t j = 0; j < in->cols; j++)
            o[j] = w ? a[j] + w * (b[j] - a[j]) : a[j];
    }
    return 0;
}
